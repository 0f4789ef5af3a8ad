// Numerical faults stop a trial with a diagnosis (time, what, which body), status "diverged"
// (exit 2 in salamander-sim), a trial-end record and a log that is still readable.
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>

#include "salamander/salamander.hpp"

namespace {

using salamander::ModelParams;

ModelParams Model() { return salamander::LoadModelFile(SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml"); }

// Tonic stance, with optional extra activations.
class Tonic : public salamander::Controller {
 public:
  explicit Tonic(std::vector<std::pair<std::string, double>> extra = {}) : extra_(std::move(extra)) {}
  void Step(const salamander::Sensors&, std::vector<double>& e) override {
    const auto names = salamander::MuscleNames();
    for (size_t i = 0; i < names.size(); ++i) {
      const auto& n = names[i];
      const bool stance = n.find("abductor") != std::string::npos || n.find("adductor") != std::string::npos ||
                          n.find("extensor") != std::string::npos || n.find("flexor") != std::string::npos;
      e[i] = stance ? level_ : 0.0;
      for (const auto& kv : extra_)
        if (kv.first == n) e[i] = kv.second;
    }
  }
  double level_ = 0.2;

 private:
  std::vector<std::pair<std::string, double>> extra_;
};

struct Outcome {
  salamander::TrialResult result;
  salamander::LogContents log;
};

Outcome RunFault(const ModelParams& model, salamander::Controller& c, const std::string& trial_yaml,
            const std::string& name) {
  const std::string log_path = std::string(SALAMANDER_BINARY_DIR) + "/tests/fault_" + name + ".lcmlog";
  auto cfg = salamander::LoadTrialConfigString(trial_yaml, name + ".yaml");
  salamander::TelemetryWriter writer("", log_path);
  salamander::TelemetryObserver obs(&writer);
  salamander::TrialOptions opt;
  opt.observers.push_back(&obs);
  Outcome o;
  o.result = salamander::RunTrial(cfg, model, c, opt);
  o.log = salamander::ReadLog(log_path);
  std::printf("%s: %s — %s\n", name.c_str(), o.result.status.c_str(), o.result.diagnosis.c_str());
  return o;
}

void ExpectDiverged(const Outcome& o, const std::string& pattern) {
  EXPECT_EQ(o.result.status, "diverged");
  EXPECT_TRUE(std::regex_search(o.result.diagnosis, std::regex(pattern))) << o.result.diagnosis;
  // The log is readable and ends with the trial end, at the time the trial stopped.
  EXPECT_EQ(o.log.end_status, "diverged");
  EXPECT_EQ(o.log.end_diagnosis, o.result.diagnosis);
  ASSERT_FALSE(o.log.samples.empty());
  EXPECT_DOUBLE_EQ(o.log.samples.back().time_s, o.result.sim_time_s);
  EXPECT_LT(o.result.sim_time_s, 1.0);
}

TEST(Faults, AbsurdMuscleGainRunsAwayInEnergy) {
  ModelParams m = Model();
  m.trunk.alpha = 1e3;  // N m per unit activation: ~10^4 times Table 2
  Tonic c({{"trunk2_left", 1.0}});
  // Fixed 1 ms steps (no error control to hide behind): the energy runs away.
  const Outcome o = RunFault(m, c, "trial: {duration_s: 1.0}\nsimulation: {fixed_step_s: 0.001}\n", "gain");
  ExpectDiverged(o, "^t=[0-9.]+ s: (kinetic energy .* exceeds 100 m g L .*fastest segment [a-z0-9_]+|non-finite state at segment [a-z0-9_]+)");
}

TEST(Faults, TinyMassStallsTheIntegrator) {
  ModelParams m = Model();
  m.segments[0].mass_kg = 1e-13;  // the head: a mode far beyond any step the integrator can take
  Tonic c;
  const Outcome o = RunFault(m, c, "trial: {duration_s: 0.2}\n", "tiny_mass");
  ExpectDiverged(o, "^t=[0-9.]+ s: (integrator stalled|integrator failed|non-finite state at segment|kinetic energy)");
}

TEST(Faults, HugeStepBlowsUp) {
  ModelParams m = Model();
  Tonic c({{"trunk2_left", 0.05}});
  // A 50 ms control step integrated in one fixed step: far beyond the knee's ~700 rad/s mode.
  const Outcome o = RunFault(m, c,
                        "trial: {duration_s: 1.0, control_step_s: 0.05}\n"
                        "simulation: {fixed_step_s: 0.05}\n"
                        "telemetry: {period_s: 0.05}\n",
                        "huge_step");
  ExpectDiverged(o, "^t=[0-9.]+ s: (non-finite state at segment [a-z0-9_]+|kinetic energy|contact [a-z0-9_]+ is [0-9.]+ mm deep)");
}

TEST(Faults, FoldedLegsLeaveTheBodyOnItsBelly) {
  // Every muscle off and the legs' tonic stiffness (gamma) removed: the legs fold and the trunk
  // comes down on the ground. That is contact, not a fault (DESIGN 16): the head, neck and trunk
  // rims carry the body, and the trial runs to its end.
  ModelParams m = Model();
  Tonic c;
  c.level_ = 0.0;
  for (salamander::MuscleParams* p : {&m.protractor_retractor, &m.abductor_adductor, &m.extensor_flexor}) p->gamma = 0;
  const Outcome o = RunFault(m, c, "trial: {duration_s: 1.0}\n", "belly");
  EXPECT_EQ(o.result.status, "ok") << o.result.diagnosis;
  EXPECT_EQ(o.log.end_status, "ok");
  ASSERT_FALSE(o.log.samples.empty());
  const salamander::Sample& last = o.log.samples.back();
  EXPECT_DOUBLE_EQ(last.time_s, 1.0);
  // Resting on the ground: pressed in by the contact law's compression under the body's weight
  // (a fraction of a millimetre), not sunk through it.
  EXPECT_LT(last.lowest_body_z_m, 0.0);
  EXPECT_GT(last.lowest_body_z_m, -1e-3);
  // The ground carries the body at rest: feet and body contact forces sum to its weight, and the
  // log says which segments touch and for how long.
  ASSERT_EQ(last.body_contact_force_N.size(), 15u);
  double total = 0;
  for (double f : last.body_contact_force_N) total += f;
  for (double f : last.foot_force_N) total += f;
  const double weight = o.result.foot_down_threshold_N / m.foot_down_threshold_bw;
  EXPECT_NEAR(total / weight, 1.0, 0.02) << "ground forces " << total << " N, weight " << weight << " N";
  bool trunk_touching = false;
  for (size_t i = 2; i <= 6; ++i) trunk_touching = trunk_touching || last.body_touching[i] != 0;
  EXPECT_TRUE(trunk_touching);
  ASSERT_TRUE(o.result.has_metrics);
  std::printf("belly: body contact fraction head %.3f neck %.3f trunk %.3f\n", o.result.metrics.body_contact_fraction[0],
              o.result.metrics.body_contact_fraction[1], o.result.metrics.body_contact_fraction[2]);
  // The window is the whole second; the trunk lands within its first 0.2 s and stays down.
  EXPECT_GT(o.result.metrics.body_contact_fraction[2], 0.8);
}

TEST(Faults, AbsurdGroundStiffnessDiverges) {
  // A numerical fault on the ground: a contact stiffness 100 times the model's, integrated with
  // fixed 1 ms steps (no error control), ends as "diverged" with a diagnosis naming the body.
  ModelParams m = Model();
  m.contact_stiffness *= 1e2;
  Tonic c;
  const Outcome o = RunFault(m, c, "trial: {duration_s: 1.0}\nsimulation: {fixed_step_s: 0.001}\n", "stiff_ground");
  ExpectDiverged(o, "^t=[0-9.]+ s: (contact [a-z0-9_]+ is [0-9.]+ mm deep, deeper than the ground law allows|"
                    "kinetic energy .* exceeds 100 m g L .*fastest segment [a-z0-9_]+|non-finite state at segment [a-z0-9_]+)");
}

TEST(Faults, MalformedAndUnwritableTelemetryFailAtStart) {
  EXPECT_THROW(salamander::TelemetryWriter("bogus://nowhere", ""), salamander::TelemetryError);
  try {
    salamander::TelemetryWriter w("", "/nonexistent-dir/x.lcmlog");
    FAIL() << "expected a TelemetryError";
  } catch (const salamander::TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.lcmlog"), std::string::npos) << e.what();
  }
}

}  // namespace
