// salamander::Trial, the trial as a library object: Step() by Step() is RunTrial() bit for bit,
// a step with activations given directly, the end of a trial, and its errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "salamander/salamander.hpp"

namespace {

using salamander::Sample;

salamander::ModelParams Model() {
  return salamander::LoadModelFile(SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml");
}

// A deterministic pattern that moves every muscle and has its own state (a tick counter), so
// that stepping the controller or not shows in the trajectory.
class Pattern : public salamander::Controller {
 public:
  void Step(const salamander::Sensors& s, std::vector<double>& e) override {
    for (size_t i = 0; i < e.size(); ++i)
      e[i] = 0.2 + 0.1 * std::sin(12.0 * s.time_s + 0.3 * static_cast<double>(i) + 0.01 * static_cast<double>(ticks_));
    ++ticks_;
  }
  int ticks_ = 0;
};

salamander::TrialConfig Config(double duration_s) {
  return salamander::LoadTrialConfigString("trial: {duration_s: " + std::to_string(duration_s) + "}\n", "api.yaml");
}

void ExpectSameSamples(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].utime, b[i].utime) << i;
    for (size_t k = 0; k < a[i].segments.size(); ++k)
      ASSERT_EQ(std::memcmp(a[i].segments[k].position_m.data(), b[i].segments[k].position_m.data(), 3 * sizeof(double)), 0)
          << "sample " << i << " segment " << k;
    ASSERT_EQ(a[i].joint_angle_rad, b[i].joint_angle_rad) << i;
    ASSERT_EQ(a[i].activation, b[i].activation) << i;
    ASSERT_EQ(a[i].body_contact_force_N, b[i].body_contact_force_N) << i;
  }
}

TEST(TrialApi, StepByStepIsRunTrialBitForBit) {
  const auto model = Model();
  const auto config = Config(0.3);
  Pattern a;
  const salamander::TrialResult whole = salamander::RunTrial(config, model, a);
  Pattern b;
  salamander::Trial trial(config, model, b);
  EXPECT_EQ(trial.num_ticks(), 300);
  ASSERT_EQ(trial.samples().size(), 1u);  // the start
  int ticks = 0;
  while (trial.Step()) ++ticks;
  EXPECT_EQ(ticks + 1, 300);  // the last tick returns false: the trial has reached its duration
  EXPECT_TRUE(trial.done());
  EXPECT_FALSE(trial.Step());  // after the end: nothing
  EXPECT_EQ(trial.simulation().tick(), 300);
  const salamander::TrialResult& r = trial.Finish();
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(whole.status, "ok");
  ExpectSameSamples(r.samples, whole.samples);
  EXPECT_EQ(r.metrics.distance_m, whole.metrics.distance_m);
  EXPECT_EQ(&trial.Finish(), &r);  // idempotent
  EXPECT_EQ(b.ticks_, 300);
}

TEST(TrialApi, ActivationsGivenDirectlyBypassTheController) {
  const auto model = Model();
  const auto config = Config(0.05);
  // The controller's own activations, given back through Step(activations): the same
  // trajectory as Step(), with the controller stepped on its own copy.
  Pattern a, b, shadow;
  salamander::Trial by_controller(config, model, a);
  salamander::Trial given(config, model, b);
  std::vector<double> e(by_controller.simulation().num_muscles());
  while (true) {
    shadow.Step(given.simulation().CurrentSensors(), e);
    const bool more = given.Step(e);
    EXPECT_EQ(by_controller.Step(), more);
    if (!more) break;
  }
  EXPECT_EQ(b.ticks_, 0);  // never stepped
  ExpectSameSamples(given.Finish().samples, by_controller.Finish().samples);
}

TEST(TrialApi, BadActivationsAreTheCallersErrorAndTheTrialGoesOn) {
  const auto model = Model();
  Pattern c;
  salamander::Trial trial(Config(0.05), model, c);
  const size_t n = trial.simulation().num_muscles();
  try {
    trial.Step(std::vector<double>(n - 1, 0.1));
    FAIL() << "expected a ControllerError";
  } catch (const salamander::ControllerError& e) {
    EXPECT_NE(std::string(e.what()).find("returned " + std::to_string(n - 1) + " activations, expected " +
                                         std::to_string(n)),
              std::string::npos)
        << e.what();
  }
  std::vector<double> bad(n, 0.1);
  bad[3] = 1.5;
  try {
    trial.Step(bad);
    FAIL() << "expected a ControllerError";
  } catch (const salamander::ControllerError& e) {
    EXPECT_NE(std::string(e.what()).find("activation 1.5 for muscle '" + trial.simulation().muscle_names()[3] + "'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(trial.simulation().tick(), 0);
  EXPECT_TRUE(trial.Step(std::vector<double>(n, 0.1)));
  EXPECT_EQ(trial.simulation().tick(), 1);
  EXPECT_EQ(trial.status(), "ok");
}

TEST(TrialApi, FinishEarlyEndsTheTrialWhereItIs) {
  const auto model = Model();
  Pattern c;
  salamander::Trial trial(Config(1.0), model, c);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(trial.Step());
  const salamander::TrialResult& r = trial.Finish();
  EXPECT_EQ(r.status, "ok");
  EXPECT_DOUBLE_EQ(r.sim_time_s, 0.1);
  EXPECT_DOUBLE_EQ(r.samples.back().time_s, 0.1);
  EXPECT_TRUE(trial.done());
  EXPECT_FALSE(trial.Step());
}

TEST(TrialApi, BadSettingsThrowAtConstruction) {
  const auto model = Model();
  Pattern c;
  salamander::TrialOptions o;
  o.snapshot_at_s = 0.5;  // no snapshot file
  EXPECT_THROW(salamander::Trial(Config(1.0), model, c, o), std::invalid_argument);
  salamander::TrialOptions r;
  r.resume_path = "/nonexistent/snapshot.bin";
  try {
    salamander::Trial t(Config(1.0), model, c, r);
    FAIL() << "expected a runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/snapshot.bin"), std::string::npos) << e.what();
  }
}

// The manifest carries the model document only while it still gives the model's values: a
// model changed in code is labelled by its hash, and its text is left out (issue 14).
TEST(TrialApi, ManifestCarriesTheModelTextOnlyWhenItIsTrue) {
  const salamander::ModelParams model = Model();
  Pattern c;
  const salamander::TrialConfig cfg = Config(0.01);
  const salamander::TrialManifest m = salamander::MakeTrialManifest(cfg, model, c);
  ASSERT_FALSE(m.model_yaml.empty());
  const salamander::ModelParams back =
      salamander::LoadModel(salamander::ConfigNode::LoadString(m.model_yaml, "manifest"));
  EXPECT_EQ(salamander::ModelText(back), salamander::ModelText(model));
  EXPECT_EQ(m.model_hash, salamander::ModelHash(model));
  EXPECT_EQ(m.model_file, "salamander.yaml");
  EXPECT_EQ(m.controller_kind, "library");
  EXPECT_EQ(m.controller_name, "custom");
  EXPECT_EQ(m.trial_hash, salamander::HashText(cfg.root.Dump()));

  salamander::ModelParams changed = model;
  changed.foot_friction *= 0.5;
  const salamander::TrialManifest n = salamander::MakeTrialManifest(cfg, changed, c);
  EXPECT_TRUE(n.model_yaml.empty());
  EXPECT_EQ(n.model_hash, salamander::ModelHash(changed));
  EXPECT_NE(n.model_hash, m.model_hash);
  // The record's summary names the file and the values, never a folder.
  const salamander::TrialRecord r = salamander::MakeTrialRecord(cfg, changed, c);
  EXPECT_EQ(r.model_summary.find('/'), std::string::npos) << r.model_summary;
  EXPECT_NE(r.model_summary.find(n.model_hash), std::string::npos) << r.model_summary;
}

// A callback is a controller too (FunctionController): stepped like any other, its declared
// period reaching the samples.
TEST(TrialApi, FunctionControllerIsSteppedAndDeclaresItsPeriod) {
  int calls = 0;
  salamander::FunctionController c(
      "callback",
      [&](const salamander::Sensors& s, std::vector<double>& e) {
        ++calls;
        e.assign(e.size(), s.time_s < 1 ? 0.1 : 0.0);
      },
      0.4);
  const salamander::TrialResult r = salamander::RunTrial(Config(0.02), Model(), c);
  EXPECT_EQ(r.status, "ok");
  EXPECT_EQ(calls, 20);
  EXPECT_EQ(r.samples.back().gait_period_s, 0.4);
  EXPECT_EQ(r.samples.back().activation[0], 0.1);
  const salamander::ControllerSetup setup = salamander::ControllerSetupFor(Config(0.02));
  EXPECT_EQ(setup.muscle_names.size(), 52u);
  EXPECT_EQ(setup.joint_names.size(), 27u);
  EXPECT_EQ(setup.control_step_s, 1e-3);
}

}  // namespace
