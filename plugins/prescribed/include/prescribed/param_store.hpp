#pragma once
/// @file param_store.hpp  Builds salamander::PluginParams from a declaration table, the way a
/// host does: every declared parameter present, defaults parsed from their YAML text, then
/// overrides (type- and range-checked). For tests, tools and direct C++ users of the plugins.
#include <cmath>
#include <cstdlib>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include "salamander/plugin.hpp"
#include "salamander/plugin_api.h"

namespace salamander::prescribed {

class ParamStore {
 public:
  template <size_t N>
  explicit ParamStore(const salamander_param_decl (&decls)[N]) : ParamStore(decls, N) {}
  ParamStore(const salamander_param_decl* decls, size_t n) : decls_(decls, decls + n) {
    for (const auto& d : decls_) {
      Entry e;
      e.decl = d;
      entries_.push_back(e);
      SetFromText(d.name, d.default_value ? d.default_value : "");
    }
  }

  /// Sets a DOUBLE/INT/BOOL parameter. @throws std::invalid_argument (unknown, type, range).
  void SetNumber(const std::string& name, double v) {
    Entry& e = Find(name);
    if (e.decl.type == SALAMANDER_PARAM_STRING || e.decl.type == SALAMANDER_PARAM_LIST)
      throw std::invalid_argument("parameter '" + name + "' is not a number");
    if (!std::isfinite(v)) throw std::invalid_argument("parameter '" + name + "' is not finite");
    if (e.decl.type == SALAMANDER_PARAM_INT && v != std::floor(v))
      throw std::invalid_argument("parameter '" + name + "' must be an integer");
    if (e.decl.type == SALAMANDER_PARAM_BOOL && v != 0 && v != 1)
      throw std::invalid_argument("parameter '" + name + "' must be true or false");
    if (e.decl.type != SALAMANDER_PARAM_BOOL) CheckRange(e, v);
    e.number = v;
  }
  void SetText(const std::string& name, const std::string& v) {
    Entry& e = Find(name);
    if (e.decl.type != SALAMANDER_PARAM_STRING)
      throw std::invalid_argument("parameter '" + name + "' is not a string");
    e.text = v;
  }
  void SetList(const std::string& name, const std::vector<double>& v) {
    Entry& e = Find(name);
    if (e.decl.type != SALAMANDER_PARAM_LIST)
      throw std::invalid_argument("parameter '" + name + "' is not a list");
    for (double x : v) {
      if (!std::isfinite(x)) throw std::invalid_argument("parameter '" + name + "': not finite");
      CheckRange(e, x);
    }
    e.list = v;
  }
  /// Sets any parameter from YAML-like text: numbers, true/false, "[a, b, ...]", strings.
  void SetFromText(const std::string& name, const std::string& text) {
    Entry& e = Find(name);
    switch (e.decl.type) {
      case SALAMANDER_PARAM_STRING: SetText(name, text); break;
      case SALAMANDER_PARAM_LIST: SetList(name, ParseList(name, text)); break;
      case SALAMANDER_PARAM_BOOL:
        if (text == "true") SetNumber(name, 1);
        else if (text == "false") SetNumber(name, 0);
        else throw std::invalid_argument("parameter '" + name + "': expected true/false");
        break;
      default: SetNumber(name, ParseNumber(name, text)); break;
    }
  }
  bool Has(const std::string& name) const {
    for (const auto& e : entries_)
      if (name == e.decl.name) return true;
    return false;
  }
  const salamander_param_decl& DeclOf(const std::string& name) const {
    for (const auto& e : entries_)
      if (name == e.decl.name) return e.decl;
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }

  /// The values as a host hands them to create().
  std::vector<salamander_param_value> Values() const {
    std::vector<salamander_param_value> v;
    for (const auto& e : entries_) {
      salamander_param_value x{};
      x.name = e.decl.name;
      x.type = e.decl.type;
      x.number = e.number;
      x.text = e.text.c_str();
      x.list = e.list.empty() ? nullptr : e.list.data();
      x.list_size = e.list.size();
      v.push_back(x);
    }
    return v;
  }
  PluginParams Params() const {
    auto v = Values();
    return PluginParams(v.data(), v.size());
  }

 private:
  struct Entry {
    salamander_param_decl decl{};
    double number = 0;
    std::string text;
    std::vector<double> list;
  };
  Entry& Find(const std::string& name) {
    for (auto& e : entries_)
      if (name == e.decl.name) return e;
    throw std::invalid_argument("unknown parameter '" + name + "'");
  }
  static void CheckRange(const Entry& e, double v) {
    if (v < e.decl.min || v > e.decl.max)
      throw std::invalid_argument("parameter '" + std::string(e.decl.name) + "' = " +
                                  std::to_string(v) + " outside [" + std::to_string(e.decl.min) +
                                  ", " + std::to_string(e.decl.max) + "]");
  }
  static double ParseNumber(const std::string& name, const std::string& t) {
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end == t.c_str() || *end != '\0')
      throw std::invalid_argument("parameter '" + name + "': '" + t + "' is not a number");
    return v;
  }
  static std::vector<double> ParseList(const std::string& name, const std::string& t) {
    const auto a = t.find('['), b = t.rfind(']');
    if (a == std::string::npos || b == std::string::npos || b < a)
      throw std::invalid_argument("parameter '" + name + "': expected [a, b, ...]");
    std::vector<double> out;
    std::string body = t.substr(a + 1, b - a - 1), item;
    size_t pos = 0;
    while (pos <= body.size()) {
      size_t comma = body.find(',', pos);
      if (comma == std::string::npos) comma = body.size();
      item = body.substr(pos, comma - pos);
      const auto f = item.find_first_not_of(" \t"), l = item.find_last_not_of(" \t");
      if (f != std::string::npos) out.push_back(ParseNumber(name, item.substr(f, l - f + 1)));
      pos = comma + 1;
    }
    return out;
  }

  std::vector<salamander_param_decl> decls_;
  std::deque<Entry> entries_;  // stable addresses for the text/list pointers
};

}  // namespace salamander::prescribed
