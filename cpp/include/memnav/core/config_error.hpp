#pragma once
// The one wording of a bad configuration value, shared by every config struct's validate().

#include <sstream>
#include <stdexcept>

namespace memnav {

/// Throws std::invalid_argument: "<section>.<key> = <value> is out of range: allowed <allowed>".
[[noreturn]] inline void throw_bad_config(const char* section, const char* key, double value, const char* allowed) {
  std::ostringstream msg;
  msg << section << "." << key << " = " << value << " is out of range: allowed " << allowed;
  throw std::invalid_argument(msg.str());
}

}  // namespace memnav
