// Built with the helper; stands until fail_at_s, then crashes in Step the way `how` says:
// segv (a write through a null pointer), abort, fpe (an integer division by zero), ill (a trap
// instruction), overflow (unbounded recursion), exit (exit(0) from inside the call). The host's
// plugin guard must name the plugin and the call and exit 2 (issue 13).
#include <cstdlib>
#include <string>
#include <vector>

#include "helper_base.hpp"

namespace {

const salamander_param_decl kCrashParams[] = {
    {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s", "0", 0.0, 1e6, "time of the crashing step"},
    {"how", SALAMANDER_PARAM_STRING, "", "segv", 0.0, 0.0, "segv, abort, fpe, ill, overflow or exit"}};

volatile int g_zero = 0, g_seven = 7;  // 7 / 0: GCC turns 1 / x into a comparison

__attribute__((noinline)) int Recurse(int depth) {
  volatile char pad[4096];
  pad[0] = static_cast<char>(depth);
  if (depth == -1) return 0;  // never: keeps the recursion unbounded without a compiler warning
  return Recurse(depth + 1) + pad[0];
}

// The crashes themselves, not instrumented: under the sanitizer build UBSan would otherwise
// report the null store and the division itself and exit 1 before the signal is raised.
__attribute__((noinline, no_sanitize_undefined, no_sanitize_address)) void Crash(const std::string& how,
                                                                                std::vector<double>& act) {
  if (how == "segv") {
    volatile int* p = nullptr;
    *p = 1;
  } else if (how == "abort") {
    std::abort();
  } else if (how == "fpe") {
    act[0] = g_seven / g_zero;
  } else if (how == "ill") {
    __builtin_trap();
  } else if (how == "overflow") {
    act[0] = Recurse(0);
  } else if (how == "exit") {
    std::exit(0);
  }
}

}  // namespace

class StepCrash : public salamander::Controller {
 public:
  StepCrash(const salamander::ControllerSetup& setup, const salamander::PluginParams& p)
      : n_(setup.muscle_names.size()), fail_at_s_(p.Number("fail_at_s")), how_(p.Text("how")) {}
  void Step(const salamander::Sensors& s, std::vector<double>& act) override {
    act.assign(n_, 0.0);
    if (s.time_s < fail_at_s_ - 1e-9) return;
    Crash(how_, act);
  }

 private:
  size_t n_;
  double fail_at_s_;
  std::string how_;
};

SALAMANDER_PLUGIN(StepCrash, "step_crash", "0.0.1", "crashes in Step (tests)", kCrashParams)
