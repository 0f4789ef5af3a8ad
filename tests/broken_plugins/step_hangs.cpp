// Built with the helper; Step never returns from fail_at_s on (it sleeps forever), as a plugin
// stuck in a dead lock or an endless loop would. Only a timeout that kills the process ends the
// trial: salamander-experiment's --trial-timeout (tests/experiment/test_experiment.py timeout).
#include <chrono>
#include <thread>

#include "helper_base.hpp"

class StepHangs : public broken_helper::Base {
 public:
  using Base::Base;

 protected:
  void Break(std::vector<double>&) override {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  }
};

SALAMANDER_PLUGIN(StepHangs, "step_hangs", "0.0.1", "never returns from Step (tests)",
                  broken_helper::kParams)
