#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/perception/hungarian.hpp"
#include "memnav/perception/people_perception.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

void bind_perception(py::module_& m) {
  bind_settings<LidarDetectorConfig>(m, "LidarDetectorConfig");

  bind_settings<CrossCheckConfig>(m, "CrossCheckConfig");

  bind_settings<TrackerConfig>(m, "TrackerConfig");

  py::class_<PinholeCamera>(m, "PinholeCamera")
      .def(py::init<const Eigen::Matrix3d&, int, int, const Eigen::Matrix4d&>(), py::arg("K"), py::arg("width"),
           py::arg("height"), py::arg("camera_to_sensor"))
      .def_property_readonly("K", &PinholeCamera::K)
      .def_property_readonly("width", &PinholeCamera::width)
      .def_property_readonly("height", &PinholeCamera::height)
      .def_property_readonly("camera_to_sensor", &PinholeCamera::camera_to_sensor)
      .def("project", py::overload_cast<const Vec3&>(&PinholeCamera::project, py::const_), py::arg("point_sensor"));

  py::class_<InstanceMask>(m, "InstanceMask")
      .def(py::init<int, InstanceMask::Pixels, int, double>(), py::arg("camera"), py::arg("pixels"),
           py::arg("class_id") = 0, py::arg("score") = 1.0)
      .def_property_readonly("camera", &InstanceMask::camera)
      .def_property_readonly("class_id", &InstanceMask::class_id)
      .def_property_readonly("score", &InstanceMask::score)
      .def_property_readonly("area", &InstanceMask::area)
      .def_property_readonly("centroid", &InstanceMask::centroid)
      .def_property_readonly("pixels", &InstanceMask::pixels);

  py::enum_<ClusterShape>(m, "ClusterShape")
      .value("CIRCLE", ClusterShape::Circle)
      .value("LINE", ClusterShape::Line)
      .value("OTHER", ClusterShape::Other);

  py::class_<LidarCluster>(m, "LidarCluster")
      .def_readonly("shape", &LidarCluster::shape)
      .def_readonly("centroid", &LidarCluster::centroid)
      .def_readonly("cells", &LidarCluster::cells)
      .def_readonly("points", &LidarCluster::points)
      .def_property_readonly("circle_center", [](const LidarCluster& c) { return c.circle.center; })
      .def_property_readonly("circle_radius", [](const LidarCluster& c) { return c.circle.radius; })
      .def_property_readonly("circle_rms", [](const LidarCluster& c) { return c.circle.rms; })
      .def_property_readonly("line_rms", [](const LidarCluster& c) { return c.line.rms; })
      .def_property_readonly("line_length", [](const LidarCluster& c) { return c.line.length; });

  py::class_<LidarDetections>(m, "LidarDetections")
      .def_readonly("band_points", &LidarDetections::band_points)
      .def_readonly("point_cluster", &LidarDetections::point_cluster)
      .def_readonly("clusters", &LidarDetections::clusters)
      .def_readonly("dropped_non_finite", &LidarDetections::dropped_non_finite)
      .def("candidates", &LidarDetections::candidates);

  py::enum_<DetectionSource>(m, "DetectionSource")
      .value("FUSED", DetectionSource::Fused)
      .value("UNVERIFIED", DetectionSource::Unverified)
      .value("RECOVERED", DetectionSource::Recovered);

  py::class_<Detection>(m, "Detection")
      .def(py::init([](const Vec2& position, double radius, DetectionSource source) {
             Detection d;
             d.position = position;
             d.radius = radius;
             d.source = source;
             return d;
           }),
           py::arg("position"), py::arg("radius") = 0.3, py::arg("source") = DetectionSource::Unverified)
      .def_readonly("position", &Detection::position)
      .def_readonly("radius", &Detection::radius)
      .def_readonly("source", &Detection::source)
      .def_readonly("mask_fraction", &Detection::mask_fraction)
      .def_readonly("cluster", &Detection::cluster);

  py::class_<MaskOutcome>(m, "MaskOutcome")
      .def_readonly("points", &MaskOutcome::points)
      .def_readonly("has_p_image", &MaskOutcome::has_p_image)
      .def_readonly("p_image", &MaskOutcome::p_image)
      .def_readonly("detection", &MaskOutcome::detection)
      .def_readonly("implausible", &MaskOutcome::implausible);

  py::class_<CrossCheckResult>(m, "CrossCheckResult")
      .def_readonly("detections", &CrossCheckResult::detections)
      .def_readonly("masks", &CrossCheckResult::masks)
      .def_readonly("suppressed", &CrossCheckResult::suppressed)
      .def_readonly("recovered", &CrossCheckResult::recovered)
      .def_readonly("implausible", &CrossCheckResult::implausible)
      .def_readonly("projected", &CrossCheckResult::projected);

  py::class_<PersonTrack>(m, "PersonTrack")
      .def_readonly("track", &PersonTrack::track)
      .def_readonly("covariance", &PersonTrack::covariance)
      .def_readonly("hits", &PersonTrack::hits)
      .def_readonly("first_seen", &PersonTrack::first_seen)
      .def_readonly("last_seen", &PersonTrack::last_seen);

  py::class_<PeopleTracker>(m, "PeopleTracker")
      .def(py::init<const TrackerConfig&>(), py::arg("config") = TrackerConfig{})
      .def("update", &PeopleTracker::update, py::arg("detections"), py::arg("stamp"))
      .def("published", &PeopleTracker::published)
      .def_property_readonly("all", &PeopleTracker::all)
      .def("reset", &PeopleTracker::reset);

  py::class_<PeoplePerceptionTiming>(m, "PeoplePerceptionTiming")
      .def_readonly("lidar_ms", &PeoplePerceptionTiming::lidar_ms)
      .def_readonly("cross_check_ms", &PeoplePerceptionTiming::cross_check_ms)
      .def_readonly("tracker_ms", &PeoplePerceptionTiming::tracker_ms)
      .def_property_readonly("total_ms", &PeoplePerceptionTiming::total_ms);

  py::class_<PeoplePerception>(m, "PeoplePerception")
      .def(py::init<const LidarDetectorConfig&, const CrossCheckConfig&, const TrackerConfig&>(),
           py::arg("lidar") = LidarDetectorConfig{}, py::arg("cross_check") = CrossCheckConfig{},
           py::arg("tracker") = TrackerConfig{})
      .def("update", &PeoplePerception::update, py::arg("points"), py::arg("sensor_to_world"), py::arg("cameras"),
           py::arg("masks"), py::arg("stamp"), py::arg("lags") = Eigen::VectorXd())
      .def_property_readonly("lidar", &PeoplePerception::lidar)
      .def_property_readonly("cross_check", &PeoplePerception::cross_check)
      .def_property_readonly("tracker", &PeoplePerception::tracker, py::return_value_policy::reference_internal)
      .def_property_readonly("timing", &PeoplePerception::timing)
      .def_property_readonly("points_at_stamp", &PeoplePerception::points_at_stamp,
                             "the points the last update with lags read, tracked people's returns moved to its stamp")
      .def("reset", &PeoplePerception::reset);

  m.def("optimal_assignment", &optimal_assignment, py::arg("cost"), py::arg("forbidden"));
}

}  // namespace memnav::bindings
