// A program that links libsalamander and brings its own controller: a salamander::Controller
// subclass stepped by RunTrial, no plugin involved. Runs a 1 s trial on the ground and prints
// the summary as JSON (MetricsToJson). Exit code: 0 if the trial ran to its end, 2 if it
// stopped early (status not ok), 1 on bad input.
//
//   salamander_example_linked_controller [duration_s]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/metrics.hpp"
#include "salamander/model.hpp"
#include "salamander/trial.hpp"
#include "salamander/trial_spec.hpp"

namespace {

// Alternating limb pattern: the diagonal pairs (lf, rh) and (rf, lh) protract and retract in
// antiphase at frequency_Hz, while abductors, adductors, extensors and flexors co-contract at
// `posture` to carry the body. Axial muscles stay off.
class AlternatingLimbs : public salamander::Controller {
 public:
  AlternatingLimbs(const salamander::ControllerSetup& setup, double frequency_Hz, double swing,
                   double posture)
      : frequency_Hz_(frequency_Hz), swing_(swing) {
    for (size_t i = 0; i < setup.muscle_names.size(); ++i) {
      const std::string& m = setup.muscle_names[i];
      const std::string limb = m.substr(0, 2), kind = m.size() > 3 ? m.substr(3) : "";
      const bool is_limb = limb == "lf" || limb == "rf" || limb == "lh" || limb == "rh";
      Role r{i, 0, 0.0, 0.0};
      if (is_limb && (kind == "protractor" || kind == "retractor")) {
        // Pair A (lf, rh) in phase, pair B (rf, lh) half a cycle later; the retractor is the
        // protractor's antagonist.
        const double pair = (limb == "lf" || limb == "rh") ? 0.0 : M_PI;
        r.kind = 1;
        r.phase = pair + (kind == "retractor" ? M_PI : 0.0);
      } else if (is_limb) {
        r.kind = 2;
        r.level = posture;
      }
      roles_.push_back(r);
    }
  }

  void Step(const salamander::Sensors& s, std::vector<double>& act) override {
    act.assign(roles_.size(), 0.0);
    phase_ = 2 * M_PI * frequency_Hz_ * s.time_s;
    for (const Role& r : roles_) {
      if (r.kind == 1) act[r.index] = swing_ * 0.5 * (1 + std::sin(phase_ + r.phase));
      if (r.kind == 2) act[r.index] = r.level;
    }
    ++steps_;
  }
  void Reset() override {
    steps_ = 0;
    phase_ = 0;
  }
  // The gait period gives the metrics their cycle (stance and swing are cut by it).
  salamander::ControllerGait Gait() const override {
    salamander::ControllerGait g;
    g.period_s = 1.0 / frequency_Hz_;
    return g;
  }
  std::vector<std::pair<std::string, double>> Telemetry() const override {
    return {{"frequency_Hz", frequency_Hz_}, {"phase_rad", std::fmod(phase_, 2 * M_PI)}};
  }
  std::string name() const override { return "alternating_limbs"; }
  long steps() const { return steps_; }

 private:
  struct Role {
    size_t index;
    int kind;      // 0 off, 1 protractor/retractor oscillating, 2 posture
    double phase;  // kind 1: phase offset, rad
    double level;  // kind 2: activation
  };
  std::vector<Role> roles_;
  double frequency_Hz_, swing_, phase_ = 0;
  long steps_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    const double duration_s = argc > 1 ? std::atof(argv[1]) : 1.0;
    // Trial settings only (DESIGN 10b); the model comes from its own file.
    const salamander::TrialConfig cfg = salamander::LoadTrialConfigString(
        "trial: {environment: ground, duration_s: " + std::to_string(duration_s) + ", seed: 1}\n",
        "linked_controller example");
    const salamander::ModelParams model =
        salamander::LoadModelFile(salamander::FindConfigFile("model/salamander"));

    AlternatingLimbs controller(salamander::ControllerSetupFor(cfg), /*frequency_Hz=*/1.0, /*swing=*/0.3,
                                /*posture=*/0.2);

    const salamander::TrialResult r = salamander::RunTrial(cfg, model, controller);
    std::printf("controller '%s' stepped %ld times; status %s%s%s\n", controller.name().c_str(),
                controller.steps(), r.status.c_str(), r.diagnosis.empty() ? "" : ": ",
                r.diagnosis.c_str());
    std::printf("%s\n", salamander::MetricsToJson(r.metrics, r.sim_time_s, r.status,
                                                  r.real_time_factor).c_str());
    return r.status == "ok" ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "linked_controller: %s\n", e.what());
    return 1;
  }
}
