// Built with the helper; from fail_at_s on the first muscle's activation is 1.5 (outside [0, 1]).
#include "helper_base.hpp"

class StepRange : public broken_helper::Base {
 public:
  using Base::Base;

 protected:
  void Break(std::vector<double>& act) override { act.at(0) = 1.5; }
};

SALAMANDER_PLUGIN(StepRange, "step_range", "0.0.1", "returns activation 1.5 (tests)",
                  broken_helper::kParams)
