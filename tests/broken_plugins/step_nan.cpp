// Built with the helper; from fail_at_s on the activation of muscle 3 is NaN.
#include <cmath>

#include "helper_base.hpp"

class StepNan : public broken_helper::Base {
 public:
  using Base::Base;

 protected:
  void Break(std::vector<double>& act) override { act.at(3) = std::nan(""); }
};

SALAMANDER_PLUGIN(StepNan, "step_nan", "0.0.1", "returns NaN (tests)", broken_helper::kParams)
