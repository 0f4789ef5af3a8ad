#pragma once
/// @file tonic.hpp  The tonic controller: every muscle of a kind held at one constant activation
/// (e.g. standing). See docs/prescribed.md.
#include <string>
#include <utility>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/plugin.hpp"
#include "salamander/plugin_api.h"

namespace salamander::tonic {

inline constexpr salamander_param_decl kTonicParams[] = {
    {"axial", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "activation of every axial muscle (neck, trunk, tail; left and right)"},
    {"protractor", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0, "activation of the protractors"},
    {"retractor", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0, "activation of the retractors"},
    {"abductor", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0, "activation of the abductors"},
    {"adductor", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0, "activation of the adductors"},
    {"extensor", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0,
     "activation of the elbow/knee extensors"},
    {"flexor", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0, "activation of the elbow/knee flexors"},
};

class TonicController : public Controller {
 public:
  /// @throws std::invalid_argument on a bad parameter or a muscle missing from setup (named).
  TonicController(const ControllerSetup& setup, const PluginParams& params);
  void Step(const Sensors& sensors, std::vector<double>& activations) override;
  std::string name() const override { return "tonic"; }
  std::vector<std::pair<std::string, double>> Telemetry() const override { return {}; }
  /// The constant activations, in setup order.
  const std::vector<double>& activations() const { return act_; }

 private:
  std::vector<double> act_;
};

}  // namespace salamander::tonic
