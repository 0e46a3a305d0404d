#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "memnav/field/field_set.hpp"
#include "memnav/field/safety_gp.hpp"
#include "bind_settings.hpp"

namespace py = pybind11;

namespace memnav::bindings {

namespace {

using Hessians = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

// Batch queries for any field: (distance (m,), gradient (m, 2)) and with Hessians (m, 2, 2).
template <class Class>
void def_field_queries(Class& cls) {
  using Field = typename Class::type;
  cls.def("evaluate", &Field::evaluate, py::arg("q"))
      .def("distance", &Field::distance, py::arg("q"))
      .def("normal", &Field::normal, py::arg("q"))
      .def("clearance", &Field::clearance, py::arg("q"))
      .def(
          "distance_gradient_batch",
          [](const Field& f, const Eigen::Ref<const PointsXY>& q) {
            Eigen::VectorXd d;
            PointsXY g;
            {
              py::gil_scoped_release release;
              f.distance_gradient(q, d, g);
            }
            return py::make_tuple(d, g);
          },
          py::arg("queries"))
      .def(
          "evaluate_batch",
          [](const Field& f, const Eigen::Ref<const PointsXY>& q) {
            Eigen::VectorXd d;
            PointsXY g;
            Hessians h;
            {
              py::gil_scoped_release release;
              f.evaluate_batch(q, d, g, h);
            }
            py::array_t<double> hess({static_cast<py::ssize_t>(q.rows()), py::ssize_t{2}, py::ssize_t{2}});
            std::copy(h.data(), h.data() + h.size(), hess.mutable_data());
            return py::make_tuple(d, g, hess);
          },
          py::arg("queries"));
}

}  // namespace

void bind_field(py::module_& m) {
  py::class_<FieldValue>(m, "FieldValue")
      .def_readonly("distance", &FieldValue::distance)
      .def_readonly("gradient", &FieldValue::gradient)
      .def_readonly("hessian", &FieldValue::hessian);

  bind_settings<GpdfConfig>(m, "GpdfConfig");

  py::class_<GpdfFitReport>(m, "GpdfFitReport")
      .def_readonly("points_in", &GpdfFitReport::points_in)
      .def_readonly("points_used", &GpdfFitReport::points_used)
      .def_readonly("attempts", &GpdfFitReport::attempts)
      .def_readonly("jitter", &GpdfFitReport::jitter);

  bind_settings<SafetyGpConfig>(m, "SafetyGpConfig");

  py::class_<SafetyValue>(m, "SafetyValue")
      .def_readonly("value", &SafetyValue::value)
      .def_readonly("gradient", &SafetyValue::gradient);

  py::class_<SafetyGp>(m, "SafetyGp", "The CE-CBF's per-scan GP safety function (safety_gp.hpp).")
      .def(py::init<const SafetyGpConfig&>(), py::arg("config") = SafetyGpConfig{})
      .def(py::init<const Eigen::Ref<const PointsXY>&, const SafetyGpConfig&>(), py::arg("returns"),
           py::arg("config"))
      .def("evaluate", &SafetyGp::evaluate, py::arg("q"))
      .def_property_readonly("points", &SafetyGp::points)
      .def_property_readonly("weights", &SafetyGp::weights)
      .def_property_readonly("config", &SafetyGp::config)
      .def("__len__", &SafetyGp::size);
  m.def("thin_in_order", &thin_in_order, py::arg("points"), py::arg("spacing"));

  py::class_<DistanceField, std::shared_ptr<DistanceField>>(m, "DistanceField");

  py::class_<Gpdf, DistanceField, std::shared_ptr<Gpdf>> gpdf(m, "Gpdf");
  gpdf.def(py::init([](const Eigen::Ref<const PointsXY>& points, const GpdfConfig& config) {
             py::gil_scoped_release release;
             return std::make_shared<Gpdf>(points, config);
           }),
           py::arg("points"), py::arg("config"))
      .def_property_readonly("config", &Gpdf::config)
      .def_property_readonly("report", &Gpdf::report)
      .def_property_readonly("points", &Gpdf::points)
      .def_property_readonly("weights", &Gpdf::weights)
      .def_property_readonly("largest_gap", &Gpdf::largest_gap)
      .def("__len__", &Gpdf::size);
  def_field_queries(gpdf);

  py::class_<CircleField, DistanceField, std::shared_ptr<CircleField>> circle(m, "CircleField");
  circle.def(py::init<const Vec2&, double>(), py::arg("center"), py::arg("radius"))
      .def_property_readonly("center", &CircleField::center)
      .def_property_readonly("radius", &CircleField::radius);
  def_field_queries(circle);

  py::enum_<FieldKind>(m, "FieldKind").value("ENVIRONMENT", FieldKind::Environment).value("DYNAMIC", FieldKind::Dynamic);

  bind_settings<FieldSetConfig>(m, "FieldSetConfig").def_readwrite("gpdf", &FieldSetConfig::gpdf);

  py::class_<FieldEntry>(m, "FieldEntry")
      .def_readonly("kind", &FieldEntry::kind)
      .def_readonly("id", &FieldEntry::id)
      .def_readonly("velocity", &FieldEntry::velocity)
      .def_property_readonly("field", [](const FieldEntry& e) { return std::const_pointer_cast<DistanceField>(e.field); })
      .def_readonly("is_circle", &FieldEntry::is_circle)
      .def_readonly("points", &FieldEntry::points)
      .def_readonly("center", &FieldEntry::center)
      .def_readonly("radius", &FieldEntry::radius)
      .def_readonly("boundary_length", &FieldEntry::boundary_length)
      .def_readonly("boundary_hash", &FieldEntry::boundary_hash);

  py::class_<FieldSetStats>(m, "FieldSetStats")
      .def_readonly("fitted", &FieldSetStats::fitted)
      .def_readonly("reused", &FieldSetStats::reused)
      .def_readonly("circles", &FieldSetStats::circles);

  py::class_<FieldSet>(m, "FieldSet")
      .def(py::init<>())
      .def(py::init<const FieldSet&>(), py::arg("other"), "A copy sharing the fitted fields.")
      .def_static(
          "from_scene",
          [](const Scene& scene, const Tracks& tracks, const FieldSetConfig& config, const FieldSet* previous) {
            py::gil_scoped_release release;
            return FieldSet::from_scene(scene, tracks, config, previous);
          },
          py::arg("scene"), py::arg("tracks"), py::arg("config"), py::arg("previous") = nullptr)
      .def("add_gpdf", &FieldSet::add_gpdf, py::arg("kind"), py::arg("id"), py::arg("points"),
           py::arg("boundary_length"), py::arg("velocity"), py::arg("config"))
      .def("add_circle", &FieldSet::add_circle, py::arg("track"))
      .def("advanced", &FieldSet::advanced, py::arg("dt"))
      .def_property_readonly("entries", py::overload_cast<>(&FieldSet::entries, py::const_))
      .def_property_readonly("stats", &FieldSet::stats)
      .def("__len__", &FieldSet::size);
}

}  // namespace memnav::bindings
