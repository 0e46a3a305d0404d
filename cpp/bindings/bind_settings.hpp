#pragma once
// Binds a settings struct from its one description (memnav/core/settings.hpp): a property
// per entry, validate(), and the description itself, which memnav.config builds its
// sections from. Every bound struct is also listed by `_core.settings_schema()`.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <type_traits>
#include <variant>
#include <vector>

#include "memnav/core/settings.hpp"

namespace memnav::bindings {

namespace py = pybind11;

/// Every entry of every struct bound so far, in binding order.
std::vector<SettingInfo>& settings_registry();

/// The numbers, flags and seeds of `Config` as read-write properties. Enumerations
/// (Choice entries) keep their enum type: bind them with def_readwrite next to the call.
template <class Config>
py::class_<Config> bind_settings(py::module_& m, const char* name) {
  py::class_<Config> cls(m, name);
  cls.def(py::init<>());
  for (const auto& entry : Config::settings().entries()) {
    const char* member = entry.info.member.c_str();  // the table is static: the name outlives the binding
    std::visit(
        [&](auto pointer) {
          if constexpr (std::is_member_object_pointer_v<decltype(pointer)>) cls.def_readwrite(member, pointer);
        },
        entry.member);
  }
  cls.def("validate", &Config::validate, "Raises ValueError naming the first bad key, its value and the range.");
  cls.def_static("settings", [] { return Config::settings().describe(); }, "The description of every key.");
  auto& registry = settings_registry();
  for (auto& info : Config::settings().describe()) registry.push_back(std::move(info));
  return cls;
}

}  // namespace memnav::bindings
