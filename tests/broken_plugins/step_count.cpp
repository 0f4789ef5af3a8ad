// Built with the helper; from fail_at_s on Step shrinks the activation vector by one.
#include "helper_base.hpp"

class StepCount : public broken_helper::Base {
 public:
  using Base::Base;

 protected:
  void Break(std::vector<double>& act) override { act.resize(num_muscles_ - 1); }
};

SALAMANDER_PLUGIN(StepCount, "step_count", "0.0.1", "returns one activation too few (tests)",
                  broken_helper::kParams)
