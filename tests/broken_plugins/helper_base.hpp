#pragma once
// Shared by the broken plugins built with the salamander/plugin.hpp helper: a controller that
// stands (limb abductors, adductors, extensors and flexors at 0.2, everything else off, as the
// tonic plugin's defaults) until fail_at_s, then calls Break() (each plugin's own misbehaviour).
#include <string>
#include <vector>

#include "salamander/plugin.hpp"

namespace broken_helper {

inline const salamander_param_decl kParams[] = {
    {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s", "0", 0.0, 1e6, "time of the first failing step"}};

class Base : public salamander::Controller {
 public:
  Base(const salamander::ControllerSetup& setup, const salamander::PluginParams& p)
      : num_muscles_(setup.muscle_names.size()), fail_at_s_(p.Number("fail_at_s")) {
    for (const std::string& m : setup.muscle_names) {
      double e = 0.0;
      for (const char* kind : {"_abductor", "_adductor", "_extensor", "_flexor"}) {
        const std::string k = kind;
        if (m.size() > k.size() && m.compare(m.size() - k.size(), k.size(), k) == 0) e = 0.2;
      }
      standing_.push_back(e);
    }
  }
  void Step(const salamander::Sensors& s, std::vector<double>& act) override {
    act = standing_;
    if (s.time_s >= fail_at_s_ - 1e-9) Break(act);
  }

 protected:
  virtual void Break(std::vector<double>& act) = 0;
  size_t num_muscles_;
  double fail_at_s_;
  std::vector<double> standing_;
};

}  // namespace broken_helper
