// An example controller plugin: built with salamander_add_plugin (examples/plugin.cmake) from
// the plugin SDK headers only, loaded by salamander-sim --controller <path-to>/alternating_gait.so.
//
// The diagonal limb pairs (lf, rh) and (rf, lh) protract and retract in antiphase at
// frequency_Hz; abductors, adductors, extensors and flexors co-contract at `posture`.
// Parameters are set in a trial file's controller.alternating_gait section or with
//   --set controller.alternating_gait.frequency_Hz=1.5
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "salamander/plugin.hpp"

namespace {

const salamander_param_decl kParams[] = {
    {"frequency_Hz", SALAMANDER_PARAM_DOUBLE, "Hz", "1.0", 0.1, 5.0, "stepping frequency"},
    {"swing", SALAMANDER_PARAM_DOUBLE, "1", "0.3", 0.0, 1.0,
     "peak activation of the protractors and retractors"},
    {"posture", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0,
     "co-contraction of abductors, adductors, extensors and flexors"},
};

class AlternatingGait : public salamander::Controller {
 public:
  AlternatingGait(const salamander::ControllerSetup& setup, const salamander::PluginParams& p)
      : frequency_Hz_(p.Number("frequency_Hz")), swing_(p.Number("swing")), posture_(p.Number("posture")) {
    for (const std::string& m : setup.muscle_names) {
      const std::string limb = m.substr(0, 2), kind = m.size() > 3 ? m.substr(3) : "";
      const bool is_limb = limb == "lf" || limb == "rf" || limb == "lh" || limb == "rh";
      const double pair = (limb == "lf" || limb == "rh") ? 0.0 : M_PI;
      if (is_limb && kind == "protractor") kind_.push_back({1, pair});
      else if (is_limb && kind == "retractor") kind_.push_back({1, pair + M_PI});
      else if (is_limb) kind_.push_back({2, 0.0});
      else kind_.push_back({0, 0.0});  // axial muscles (and any the plugin does not know) off
    }
  }

  void Step(const salamander::Sensors& s, std::vector<double>& act) override {
    phase_ = 2 * M_PI * frequency_Hz_ * s.time_s;
    for (size_t i = 0; i < kind_.size(); ++i) {
      switch (kind_[i].first) {
        case 1: act[i] = swing_ * 0.5 * (1 + std::sin(phase_ + kind_[i].second)); break;
        case 2: act[i] = posture_; break;
        default: act[i] = 0.0;
      }
    }
  }
  // Stateless: the pattern is a function of time, so there is nothing to save.
  std::vector<std::pair<std::string, double>> Telemetry() const override {
    return {{"frequency_Hz", frequency_Hz_}, {"phase_rad", std::fmod(phase_, 2 * M_PI)}};
  }
  std::string name() const override { return "alternating_gait"; }

 private:
  std::vector<std::pair<int, double>> kind_;  // 0 off, 1 oscillating (phase offset), 2 posture
  double frequency_Hz_, swing_, posture_, phase_ = 0;
};

}  // namespace

SALAMANDER_PLUGIN(AlternatingGait, "alternating_gait", "1.0.0",
                  "Example: diagonal limb pairs alternating, posture muscles co-contracting",
                  kParams)
