#include "bind_settings.hpp"

namespace memnav::bindings {

std::vector<SettingInfo>& settings_registry() {
  static std::vector<SettingInfo> registry;
  return registry;
}

void bind_settings_schema(py::module_& m) {
  py::class_<Range>(m, "Range")
      .def_readonly("lo", &Range::lo)
      .def_readonly("hi", &Range::hi)
      .def_readonly("lo_closed", &Range::lo_closed)
      .def_readonly("hi_closed", &Range::hi_closed)
      .def("contains", &Range::contains, py::arg("value"))
      .def("text", &Range::text, py::arg("unit") = "");

  py::class_<SettingInfo>(m, "SettingInfo")
      .def_readonly("section", &SettingInfo::section)
      .def_readonly("key", &SettingInfo::key)
      .def_readonly("owner", &SettingInfo::owner)
      .def_readonly("member", &SettingInfo::member)
      .def_readonly("type", &SettingInfo::type)
      .def_readonly("default", &SettingInfo::default_value)
      .def_readonly("unit", &SettingInfo::unit)
      .def_readonly("range", &SettingInfo::range)
      .def_readonly("choices", &SettingInfo::choices)
      .def_readonly("doc", &SettingInfo::doc)
      .def_readonly("rule", &SettingInfo::rule)
      .def("allowed", &SettingInfo::allowed)
      .def("__repr__", [](const SettingInfo& s) { return "<SettingInfo " + s.name() + " (" + s.owner + ")>"; });

  m.def("settings_schema", [] { return settings_registry(); },
        "Every key of every C++ settings struct: section, key, owner struct, type, default, unit, range, doc.");
}

}  // namespace memnav::bindings
