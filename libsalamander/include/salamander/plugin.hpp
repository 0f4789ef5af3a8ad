#pragma once
/// @file plugin.hpp  Helper for plugin authors: wraps a salamander::Controller subclass into the
/// C table of plugin_api.h, turning every C++ exception into an error code and message.
///
///     class MyController : public salamander::Controller {
///      public:
///       MyController(const salamander::ControllerSetup& setup, const salamander::PluginParams& p);
///       void Step(const salamander::Sensors& s, std::vector<double>& act) override;
///     };
///     static const salamander_param_decl kParams[] = {
///         {"gain", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "activation amplitude"}};
///     SALAMANDER_PLUGIN(MyController, "mine", "1.0.0", "what it does", kParams)
///
/// Header-only and independent of libsalamander's binary: a plugin needs only these headers.
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/plugin_api.h"

namespace salamander {

/// The validated parameters handed to a plugin's constructor, by name.
class PluginParams {
 public:
  PluginParams(const salamander_param_value* values, size_t n) {
    for (size_t i = 0; i < n; ++i) values_[values[i].name] = values[i];
  }
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  double Number(const std::string& name) const { return Get(name).number; }
  bool Bool(const std::string& name) const { return Get(name).number != 0.0; }
  std::string Text(const std::string& name) const {
    const auto& v = Get(name);
    return v.text ? v.text : "";
  }
  std::vector<double> List(const std::string& name) const {
    const auto& v = Get(name);
    return std::vector<double>(v.list, v.list + v.list_size);
  }

 private:
  const salamander_param_value& Get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw std::invalid_argument("no parameter '" + name + "'");
    return it->second;
  }
  std::map<std::string, salamander_param_value> values_;
};

namespace plugin_detail {

inline int Fail(char* err, size_t err_size, const char* what) {
  if (err && err_size) std::snprintf(err, err_size, "%s", what);
  return SALAMANDER_ERROR;
}

template <class F>
int Guard(char* err, size_t err_size, F&& f) {
  try {
    f();
    return SALAMANDER_OK;
  } catch (const std::exception& e) {
    return Fail(err, err_size, e.what());
  } catch (...) {
    return Fail(err, err_size, "unknown exception");
  }
}

struct Instance {
  std::unique_ptr<Controller> controller;
  Sensors sensors;
  std::vector<double> activations;
  std::vector<std::pair<std::string, double>> telemetry;
  // Every telemetry name ever reported, so the pointers handed out stay valid until destroy().
  std::deque<std::string> names;
  std::map<std::string, const char*> name_ptr;
  const char* Intern(const std::string& n) {
    auto it = name_ptr.find(n);
    if (it != name_ptr.end()) return it->second;
    names.push_back(n);
    return name_ptr[n] = names.back().c_str();
  }
};

template <class T>
struct Table {
  static int Create(const salamander_create_args* a, void** out, char* err, size_t n) {
    return Guard(err, n, [&] {
      ControllerSetup setup;
      for (size_t i = 0; i < a->num_muscles; ++i) setup.muscle_names.emplace_back(a->muscle_names[i]);
      for (size_t i = 0; i < a->num_joints; ++i) setup.joint_names.emplace_back(a->joint_names[i]);
      setup.control_step_s = a->control_step_s;
      setup.seed = a->seed;
      auto inst = std::make_unique<Instance>();
      inst->controller = std::make_unique<T>(setup, PluginParams(a->params, a->num_params));
      inst->activations.assign(a->num_muscles, 0.0);
      *out = inst.release();
    });
  }
  static void Destroy(void* p) { delete static_cast<Instance*>(p); }
  static int Reset(void* p, char* err, size_t n) {
    return Guard(err, n, [&] { static_cast<Instance*>(p)->controller->Reset(); });
  }
  static int Step(void* p, const salamander_sensors* s, double* act, size_t m, char* err,
                  size_t n) {
    return Guard(err, n, [&] {
      auto* inst = static_cast<Instance*>(p);
      Sensors& x = inst->sensors;
      x.time_s = s->time_s;
      x.joint_angle_rad.assign(s->joint_angle_rad, s->joint_angle_rad + s->num_joints);
      x.joint_rate_rad_s.assign(s->joint_rate_rad_s, s->joint_rate_rad_s + s->num_joints);
      for (int k = 0; k < 3; ++k) {
        x.com_m[k] = s->com_m[k];
        x.com_velocity_m_s[k] = s->com_velocity_m_s[k];
      }
      x.heading_rad = s->heading_rad;
      for (int k = 0; k < 4; ++k) {
        x.foot_force_N[k] = s->foot_force_N[k];
        x.foot_down[k] = s->foot_down[k];
      }
      inst->activations.assign(m, 0.0);
      inst->controller->Step(x, inst->activations);
      if (inst->activations.size() != m)
        throw std::length_error("controller wrote " + std::to_string(inst->activations.size()) +
                                " activations, expected " + std::to_string(m));
      std::memcpy(act, inst->activations.data(), m * sizeof(double));
    });
  }
  static int StateSize(void* p, size_t* size, char* err, size_t n) {
    return Guard(err, n, [&] { *size = static_cast<Instance*>(p)->controller->SaveState().size(); });
  }
  static int SaveState(void* p, uint8_t* buf, size_t size, char* err, size_t n) {
    return Guard(err, n, [&] {
      auto bytes = static_cast<Instance*>(p)->controller->SaveState();
      if (bytes.size() != size) throw std::length_error("state buffer has the wrong size");
      if (size) std::memcpy(buf, bytes.data(), size);
    });
  }
  static int RestoreState(void* p, const uint8_t* buf, size_t size, char* err, size_t n) {
    return Guard(err, n, [&] {
      static_cast<Instance*>(p)->controller->RestoreState(std::vector<uint8_t>(buf, buf + size));
    });
  }
  static int Gait(void* p, salamander_gait* out, char* err, size_t n) {
    return Guard(err, n, [&] {
      const ControllerGait g = static_cast<Instance*>(p)->controller->Gait();
      out->period_s = g.period_s;
      out->drive = g.drive;
      out->drive_threshold = g.drive_threshold;
    });
  }
  static size_t Telemetry(void* p, const char** names, double* values, size_t cap) {
    auto* inst = static_cast<Instance*>(p);
    try {
      inst->telemetry = inst->controller->Telemetry();
    } catch (...) {
      inst->telemetry.clear();
    }
    for (size_t i = 0; names && values && i < inst->telemetry.size() && i < cap; ++i) {
      names[i] = inst->Intern(inst->telemetry[i].first);
      values[i] = inst->telemetry[i].second;
    }
    return inst->telemetry.size();
  }
};

}  // namespace plugin_detail
}  // namespace salamander

#define SALAMANDER_PLUGIN(ControllerClass, NAME, VERSION, DESCRIPTION, PARAMS)                 \
  extern "C" __attribute__((visibility("default"))) const salamander_plugin*                \
  salamander_plugin_entry(void) {                                                            \
    using Tbl = ::salamander::plugin_detail::Table<ControllerClass>;                         \
    static const salamander_plugin table = {                                                 \
        SALAMANDER_PLUGIN_ABI_VERSION, (uint32_t)sizeof(salamander_plugin), NAME, VERSION,   \
        DESCRIPTION, sizeof(PARAMS) / sizeof(PARAMS[0]), PARAMS, &Tbl::Create, &Tbl::Destroy, \
        &Tbl::Reset, &Tbl::Step, &Tbl::StateSize, &Tbl::SaveState, &Tbl::RestoreState,       \
        &Tbl::Telemetry, &Tbl::Gait};                                                        \
    return &table;                                                                           \
  }
