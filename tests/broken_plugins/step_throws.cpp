// Built with the helper; Step throws a C++ exception from fail_at_s on. The helper turns it into
// an error code and passes the message through.
#include <stdexcept>

#include "helper_base.hpp"

class StepThrows : public broken_helper::Base {
 public:
  using Base::Base;

 protected:
  void Break(std::vector<double>&) override {
    throw std::runtime_error("step_throws: lost track of the gait phase");
  }
};

SALAMANDER_PLUGIN(StepThrows, "step_throws", "0.0.1", "throws from Step (tests)",
                  broken_helper::kParams)
