// Links the installed libsalamander (built here with NDEBUG) and runs a 0.2 s trial with a
// controller written in C++.
#include <cmath>
#include <cstdio>

#include "salamander/salamander.hpp"

#ifndef NDEBUG
#error "the consumer test must build with NDEBUG (Release)"
#endif

namespace {
class Stance : public salamander::Controller {
 public:
  void Step(const salamander::Sensors&, std::vector<double>& e) override {
    const auto names = salamander::MuscleNames();
    for (size_t i = 0; i < names.size(); ++i)
      e[i] = names[i].find("duct") != std::string::npos || names[i].find("tensor") != std::string::npos ||
                     names[i].find("flexor") != std::string::npos
                 ? 0.2
                 : 0.0;
  }
  std::string name() const override { return "stance"; }
};
}  // namespace

int main() {
  const auto model = salamander::LoadModelFile(CONSUMER_CONFIG_DIR "/model/salamander.yaml");
  auto cfg = salamander::LoadTrialConfigString("trial: {environment: ground, duration_s: 0.2}\n", "<consumer>");
  Stance controller;
  const auto r = salamander::RunTrial(cfg, model, controller);
  std::printf("consumer: status %s, t = %.3f s, %zu samples, COM z = %.4f m\n", r.status.c_str(),
              r.sim_time_s, r.samples.size(), r.samples.back().com_m[2]);
  const bool ok = r.status == "ok" && std::abs(r.sim_time_s - 0.2) < 1e-9 &&
                  r.samples.back().com_m[2] > 0.003 && r.samples.back().com_m[2] < 0.03;
  return ok ? 0 : 1;
}
