#pragma once
// The one description of a settings struct: for each member, its key, unit, allowed range
// and meaning (its default is the member's initialiser). Validation, the Python binding,
// memnav.config's sections, the YAML defaults and the `memnav config` table all read it, so
// a new key is one entry here (and its docs).
//
//   const Settings<GpdfConfig>& GpdfConfig::settings() {
//     static const auto table = Settings<GpdfConfig>("fields", "GpdfConfig")
//         .real(&GpdfConfig::length_scale, "length_scale", "m", Range().gt(0.0).le(100.0), "kernel length scale L");
//     return table;
//   }
//   void GpdfConfig::validate() const { settings().check(*this); }

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

/// `&Config::member, "member"`: a settings entry's member and its name, written once.
#define MEMNAV_MEMBER(Config, member) &Config::member, #member

namespace memnav {

/// Allowed values of a number: an interval whose ends are each open, closed or absent.
/// NaN and infinities are never allowed.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = false;
  bool hi_closed = false;

  Range gt(double v) const { return with_lo(v, false); }
  Range ge(double v) const { return with_lo(v, true); }
  Range lt(double v) const { return with_hi(v, false); }
  Range le(double v) const { return with_hi(v, true); }

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above = lo_closed ? v >= lo : v > lo;
    const bool below = hi_closed ? v <= hi : v < hi;
    return above && below;
  }
  /// "(0, 1] m", "[0, inf)", "(-inf, inf) rad".
  std::string text(const std::string& unit) const {
    std::ostringstream out;
    out << (lo_closed ? "[" : "(");
    if (std::isfinite(lo)) out << lo; else out << "-inf";
    out << ", ";
    if (std::isfinite(hi)) out << hi; else out << "inf";
    out << (hi_closed ? "]" : ")");
    if (!unit.empty()) out << " " << unit;
    return out.str();
  }

 private:
  Range with_lo(double v, bool closed) const { Range r = *this; r.lo = v; r.lo_closed = closed; return r; }
  Range with_hi(double v, bool closed) const { Range r = *this; r.hi = v; r.hi_closed = closed; return r; }
};

/// A setting's default or current value, as Python and YAML see it.
using SettingValue = std::variant<bool, std::int64_t, double, std::string>;

/// What a setting is, without the struct it lives in: for Python, YAML and the docs.
struct SettingInfo {
  std::string section;      ///< the config section, e.g. "grid"
  std::string key;          ///< the key in that section, e.g. "resolution"
  std::string owner;        ///< the C++ struct holding it, e.g. "GridConfig"
  std::string member;       ///< the member's name in that struct (and its Python attribute)
  std::string type;         ///< "float", "int", "bool" or "choice"
  SettingValue default_value;
  std::string unit;
  Range range;              ///< numbers only
  std::vector<std::string> choices;  ///< "choice" only
  std::string doc;          ///< one line
  std::string rule;         ///< a constraint against other keys, checked by the struct's validate()
  std::string allowed() const {
    if (type == "bool") return "true | false";
    if (type == "choice") {
      std::string out;
      for (const auto& c : choices) out += (out.empty() ? "" : " | ") + c;
      return out;
    }
    return range.text(unit);
  }
  std::string name() const { return section + "." + key; }
};

/// Throws std::invalid_argument: "<section>.<key> = <value> is out of range: allowed <allowed>".
[[noreturn]] inline void throw_bad_setting(const std::string& name, double value, const std::string& allowed) {
  std::ostringstream msg;
  msg << name << " = " << value << " is out of range: allowed " << allowed;
  throw std::invalid_argument(msg.str());
}

template <class Config>
class Settings {
 public:
  /// An enumeration, read as the index of its name in the entry's choices (bindings keep
  /// the enum type itself).
  struct Choice {
    std::function<int(const Config&)> get;
  };
  using Member = std::variant<bool Config::*, int Config::*, std::uint64_t Config::*, double Config::*, Choice>;

  struct Entry {
    SettingInfo info;
    Member member;
  };

  /// Keys of this struct live in `section`, as prefix + member name unless an entry says otherwise.
  Settings(std::string section, std::string owner, std::string prefix = "")
      : section_(std::move(section)), owner_(std::move(owner)), prefix_(std::move(prefix)) {}

  Settings&& real(double Config::*m, const char* name, const char* unit, Range range, const char* doc,
                  const char* rule = "") && {
    return std::move(*this).add(m, name, "float", unit, range, doc, rule);
  }
  Settings&& integer(int Config::*m, const char* name, const char* unit, Range range, const char* doc,
                     const char* rule = "") && {
    return std::move(*this).add(m, name, "int", unit, range, doc, rule);
  }
  Settings&& integer(std::uint64_t Config::*m, const char* name, const char* unit, Range range, const char* doc) && {
    return std::move(*this).add(m, name, "int", unit, range, doc, "");
  }
  Settings&& flag(bool Config::*m, const char* name, const char* doc) && {
    return std::move(*this).add(m, name, "bool", "", Range(), doc, "");
  }
  template <class Enum>
  Settings&& choice(Enum Config::*m, const char* name, std::vector<std::string> names, const char* doc) && {
    Choice access{[m](const Config& c) { return static_cast<int>(c.*m); }};
    std::move(*this).add(Member(access), name, "choice", "", Range(), doc, "");
    entries_.back().info.choices = std::move(names);
    entries_.back().info.default_value = entries_.back().info.choices.at(access.get(Config{}));
    return std::move(*this);
  }
  /// The last entry's key is `key` in `section`, not the struct's prefix + member name.
  Settings&& as(const char* section, const char* key) && {
    entries_.back().info.section = section;
    entries_.back().info.key = key;
    return std::move(*this);
  }

  const std::vector<Entry>& entries() const { return entries_; }

  std::vector<SettingInfo> describe() const {
    std::vector<SettingInfo> out;
    out.reserve(entries_.size());
    for (const auto& e : entries_) out.push_back(e.info);
    return out;
  }

  /// Throws std::invalid_argument naming the first value outside its range.
  void check(const Config& c) const {
    for (const auto& e : entries_) {
      const auto* info = &e.info;
      std::visit([&](auto m) { check_one(*info, c, m); }, e.member);
    }
  }

  /// Throws for the constraint between keys that `m`'s entry states as its rule, naming
  /// its key and that rule as the table has them.
  template <class T>
  [[noreturn]] void fail(T Config::*m, const Config& c) const {
    const SettingInfo& info = entry(m).info;
    if (info.rule.empty()) throw std::logic_error(info.name() + ": a failed rule that its entry does not state");
    throw_bad_setting(info.name(), static_cast<double>(c.*m), info.rule);
  }
  /// The key of member `m`: "grid.l_min".
  template <class T>
  std::string name(T Config::*m) const {
    return entry(m).info.name();
  }

 private:
  Settings&& add(Member m, const char* name, const char* type, const char* unit, Range range, const char* doc,
                 const char* rule) && {
    SettingInfo info;
    info.section = section_;
    info.key = prefix_ + name;
    info.owner = owner_;
    info.member = name;
    info.type = type;
    info.unit = unit;
    info.range = range;
    info.doc = doc;
    info.rule = rule;
    const Config defaults{};
    std::visit([&](auto p) { info.default_value = default_of(defaults, p); }, m);
    entries_.push_back({std::move(info), std::move(m)});
    return std::move(*this);
  }

  static SettingValue default_of(const Config& c, bool Config::*m) { return c.*m; }
  static SettingValue default_of(const Config& c, int Config::*m) { return static_cast<std::int64_t>(c.*m); }
  static SettingValue default_of(const Config& c, std::uint64_t Config::*m) {
    return static_cast<std::int64_t>(c.*m);
  }
  static SettingValue default_of(const Config& c, double Config::*m) { return c.*m; }
  static SettingValue default_of(const Config&, const Choice&) { return std::string(); }  // set by choice()

  static void check_one(const SettingInfo&, const Config&, bool Config::*) {}
  static void check_one(const SettingInfo& info, const Config& c, const Choice& m) {
    const int i = m.get(c);
    if (i < 0 || i >= static_cast<int>(info.choices.size())) throw_bad_setting(info.name(), i, info.allowed());
  }
  template <class T>
  static void check_one(const SettingInfo& info, const Config& c, T Config::*m) {
    const double v = static_cast<double>(c.*m);
    if (!info.range.contains(v)) throw_bad_setting(info.name(), v, info.allowed());
  }

  template <class T>
  const Entry& entry(T Config::*m) const {
    for (const auto& e : entries_) {
      if (const auto* p = std::get_if<T Config::*>(&e.member); p != nullptr && *p == m) return e;
    }
    throw std::logic_error(owner_ + ": a member without a settings entry");
  }

  std::string section_;
  std::string owner_;
  std::string prefix_;
  std::vector<Entry> entries_;
};

}  // namespace memnav
