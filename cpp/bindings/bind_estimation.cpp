// Bindings for the state estimation: the pose EKF and its settings.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bind_settings.hpp"
#include "memnav/estimation/pose_ekf.hpp"

namespace memnav::bindings {

void bind_estimation(py::module_& m) {
  bind_settings<PoseEkfConfig>(m, "PoseEkfConfig");

  py::class_<PoseEstimate>(m, "PoseEstimate")
      .def_readonly("mean", &PoseEstimate::mean, "(x [m], y [m], theta [rad], v [m/s], omega [rad/s])")
      .def_readonly("covariance", &PoseEstimate::covariance, "5 x 5, of the mean")
      .def_readonly("stamp", &PoseEstimate::stamp, "[s]")
      .def_property_readonly("pose", &PoseEstimate::pose);

  py::class_<PoseEkf>(m, "PoseEkf", "The planar pose EKF (memnav/estimation/pose_ekf.hpp).")
      .def(py::init<const PoseEkfConfig&>(), py::arg("config") = PoseEkfConfig{})
      .def("reset", &PoseEkf::reset, py::arg("pose"), py::arg("pose_cov"), py::arg("velocity_cov"), py::arg("stamp"))
      .def("update_wheels", &PoseEkf::update_wheels, py::arg("v_left"), py::arg("v_right"), py::arg("stamp"))
      .def("update_lio_pose", &PoseEkf::update_lio_pose, py::arg("pose"), py::arg("covariance"), py::arg("stamp"),
           "False, and the state only predicted, when the Mahalanobis gate refuses the pose.")
      .def("at", &PoseEkf::at, py::arg("stamp"), "The estimate predicted to `stamp`, the filter unchanged.")
      .def_property_readonly("estimate", &PoseEkf::estimate)
      .def_property_readonly("last_lio_distance", &PoseEkf::last_lio_distance);
}

}  // namespace memnav::bindings
