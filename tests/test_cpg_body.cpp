// The cpg plugin with the body (issue 5, "With the body"): the trial configs
// config/trials/cpg-{walking,swimming,transition}.yaml run through the plugin as salamander-sim
// runs them (PluginController: dlopen RTLD_LOCAL of cpg.so into a process that links Simbody).
// A recording wrapper keeps the controller telemetry and the activation range of every tick.
// Slow: label "cpg;slow" (~2 min on one core).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "salamander/salamander.hpp"

namespace {

// Forwards to the plugin and records what the trial's controller did.
class Recording : public salamander::Controller {
 public:
  explicit Recording(salamander::Controller& inner) : inner_(inner) {}
  void Step(const salamander::Sensors& s, std::vector<double>& act) override {
    inner_.Step(s, act);
    for (double v : act) {
      min_act = std::min(min_act, v);
      max_act = std::max(max_act, v);
      if (!std::isfinite(v)) finite = false;
    }
    ++ticks;
    time.push_back(s.time_s);
    const auto tel = inner_.Telemetry();
    std::map<std::string, double> m(tel.begin(), tel.end());
    drive_left.push_back(m["drive_left"]);
    double amp = 0;
    for (const char* l : {"amp.lf", "amp.rf", "amp.lh", "amp.rh"}) amp = std::max(amp, std::fabs(m[l]));
    limb_amp.push_back(amp);
    if (s.time_s >= 3.0) {  // lf - lh lag, circular mean from 3 s on
      const double d = m["phase.lf"] - m["phase.lh"];
      lag_c += std::cos(d);
      lag_s += std::sin(d);
    }
  }
  double ForeHindLag() const { return std::atan2(lag_s, lag_c); }
  void Reset() override { inner_.Reset(); }
  std::vector<uint8_t> SaveState() const override { return inner_.SaveState(); }
  void RestoreState(const std::vector<uint8_t>& s) override { inner_.RestoreState(s); }
  std::vector<std::pair<std::string, double>> Telemetry() const override { return inner_.Telemetry(); }
  std::string name() const override { return inner_.name(); }

  double min_act = 1e9, max_act = -1e9;
  bool finite = true;
  long ticks = 0;
  std::vector<double> time, drive_left, limb_amp;
  double lag_c = 0, lag_s = 0;

 private:
  salamander::Controller& inner_;
};

struct BodyRun {
  salamander::TrialResult r;
  salamander::Metrics m;
  double dx = 0;  // COM forward (x) displacement over the trial, m
  Recording* rec = nullptr;
};

BodyRun RunCpgTrial(const std::string& name, const std::vector<std::string>& sets,
             std::unique_ptr<Recording>* keep = nullptr) {
  const std::string path = std::string(SALAMANDER_SOURCE_DIR) + "/config/trials/" + name + ".yaml";
  const auto cfg = salamander::LoadTrialConfig(path, sets);
  const auto model = salamander::LoadModelFile(SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml");
  salamander::ControllerSetup setup{salamander::MuscleNames(), salamander::JointNames(),
                                    cfg.sim.control_step_s, cfg.sim.seed};
  salamander::PluginController plugin(salamander::ResolveTrialPlugin(cfg),
                                      cfg.has_controller_section ? &cfg.controller_section : nullptr,
                                      setup);
  auto rec = std::make_unique<Recording>(plugin);
  BodyRun out;
  out.r = salamander::RunTrial(cfg, model, *rec);
  out.m = out.r.metrics;
  if (!out.r.samples.empty()) out.dx = out.r.samples.back().com_m[0] - out.r.samples.front().com_m[0];
  std::string s;
  for (const auto& x : sets) s += " " + x;
  std::printf("  %s%s: status %s, %.2f s, forward x %.3f m, speed %.3f BL/s, heading %.1f deg, upright %d, forward %d, activations [%.3g, %.3g]\n",
              name.c_str(), s.c_str(), out.r.status.c_str(), out.r.sim_time_s, out.dx, out.m.speed_bl_s,
              out.m.heading_change_deg, out.m.upright, out.m.forward, rec->min_act, rec->max_act);
  out.rec = rec.get();
  if (keep) *keep = std::move(rec);
  return out;
}

void ExpectActivationsInUnitInterval(const Recording& rec) {
  EXPECT_TRUE(rec.finite);
  EXPECT_GE(rec.min_act, 0.0);
  EXPECT_LE(rec.max_act, 1.0);
}

// The direction of COM travel over the last 0.5 s (one 2 Hz cycle), degrees: a check of the
// metric's heading, which unwraps cycle directions from the start of the trial (a start-up with
// almost no displacement can add whole turns to it).
double LastCycleDirectionDeg(const salamander::TrialResult& r, double period_s) {
  const auto& s = r.samples;
  const double t_end = s.back().time_s;
  std::size_t i = s.size() - 1;
  while (i > 0 && s[i].time_s > t_end - period_s + 1e-9) --i;
  return std::atan2(s.back().com_m[1] - s[i].com_m[1], s.back().com_m[0] - s[i].com_m[0]) * 180.0 / M_PI;
}

}  // namespace

TEST(CpgBody, Drive2WalksForwardUprightOnGround) {
  std::unique_ptr<Recording> rec;
  const BodyRun w = RunCpgTrial("cpg-walking", {}, &rec);
  ASSERT_EQ(w.r.status, "ok") << w.r.diagnosis;
  EXPECT_DOUBLE_EQ(w.r.sim_time_s, 10.0);
  EXPECT_TRUE(w.m.upright);
  EXPECT_TRUE(w.m.forward);     // >= 0.1 BL/s over the cycle window (measured 0.28)
  EXPECT_GT(w.dx, 0.25);        // measured 0.55 m over 10 s
  ExpectActivationsInUnitInterval(*rec);
}

TEST(CpgBody, Drive4SwimsForwardUprightInWater) {
  std::unique_ptr<Recording> rec;
  const BodyRun s = RunCpgTrial("cpg-swimming", {}, &rec);
  ASSERT_EQ(s.r.status, "ok") << s.r.diagnosis;
  EXPECT_DOUBLE_EQ(s.r.sim_time_s, 10.0);
  EXPECT_TRUE(s.m.upright);
  EXPECT_TRUE(s.m.forward);     // measured 0.46 BL/s
  EXPECT_GT(s.dx, 0.45);        // measured 0.93 m over 10 s
  ExpectActivationsInUnitInterval(*rec);
}

TEST(CpgBody, LeftDriveAboveRightTurnsLeftInWater) {
  const BodyRun s = RunCpgTrial("cpg-swimming", {"trial.duration_s=5", "controller.cpg.drive_left=4.9",
                                          "controller.cpg.drive_right=3.1"});
  ASSERT_EQ(s.r.status, "ok") << s.r.diagnosis;
  EXPECT_GE(s.m.heading_change_deg, 10.0);  // measured +25.8 (straight: -3.7 over 10 s)
  const double dir = LastCycleDirectionDeg(s.r, 1.0);
  std::printf("  last-second COM direction %.1f deg\n", dir);
  EXPECT_GE(dir, 10.0);
  EXPECT_LE(dir, 170.0);
  EXPECT_TRUE(s.m.upright);
  EXPECT_TRUE(s.m.forward);
}

TEST(CpgBody, LeftDriveAboveRightTurnsLeftOnGround) {
  // d_left - d_right = 0.5: the fore-limb elbows side-step (gain_sidestep, docs/cpg.md).
  // Measured seeds 1, 2, 3: +37, +49, +52 deg in 5 s (straight: -7 deg at 5 s, seed 1).
  const BodyRun w = RunCpgTrial("cpg-walking", {"trial.duration_s=5", "controller.cpg.drive_left=2.25",
                                                "controller.cpg.drive_right=1.75"});
  ASSERT_EQ(w.r.status, "ok") << w.r.diagnosis;
  const double dir = LastCycleDirectionDeg(w.r, 0.5);
  std::printf("  last-cycle COM direction %.1f deg\n", dir);
  EXPECT_GE(w.m.heading_change_deg, 10.0);
  EXPECT_GE(dir, 10.0);
  EXPECT_LE(dir, 170.0);
  EXPECT_TRUE(w.m.upright);
  EXPECT_TRUE(w.m.forward);
}

TEST(CpgBody, ContactFeedbackShiftsTheLimbPhaseLagOnGround) {
  // Contact feedback (k = 10 rad/s; 2 pi nu = 12.6 rad/s) brakes a limb whose foot is still loaded
  // as its swing starts: the lf - lh lag (pi without feedback) moves. Measured 0.167 rad.
  std::unique_ptr<Recording> off, on;
  const BodyRun a = RunCpgTrial("cpg-walking", {"trial.duration_s=5"}, &off);
  const BodyRun b = RunCpgTrial("cpg-walking", {"trial.duration_s=5", "controller.cpg.feedback_kind=contact",
                                                "controller.cpg.feedback_gain=10"},
                                &on);
  ASSERT_EQ(a.r.status, "ok") << a.r.diagnosis;
  ASSERT_EQ(b.r.status, "ok") << b.r.diagnosis;
  const double lag_off = off->ForeHindLag(), lag_on = on->ForeHindLag();
  const double diff = std::fabs(std::remainder(lag_on - lag_off, 2 * M_PI));
  std::printf("  lf - lh lag over [3 s, 5 s]: feedback off %.3f rad, contact k = 10 %.3f rad, difference %.3f rad\n",
              lag_off, lag_on, diff);
  EXPECT_NEAR(std::fabs(lag_off), M_PI, 0.02);
  EXPECT_GE(diff, 0.1);
  EXPECT_TRUE(b.m.upright);
}

TEST(CpgBody, TransitionLimbAmplitudesFallWithin2sAfterDrivePasses3) {
  std::unique_ptr<Recording> rec;
  const BodyRun t = RunCpgTrial("cpg-transition", {}, &rec);
  ASSERT_EQ(t.r.status, "ok") << t.r.diagnosis;
  ASSERT_FALSE(rec->time.empty());
  double t3 = -1;
  for (std::size_t k = 0; k < rec->time.size(); ++k)
    if (rec->drive_left[k] > 3.0) {
      t3 = rec->time[k];
      break;
    }
  ASSERT_GT(t3, 0.0) << "the drive never passed 3";
  double before = 0, after = 0, below_at = -1;
  for (std::size_t k = 0; k < rec->time.size(); ++k) {
    if (rec->time[k] < t3) before = std::max(before, rec->limb_amp[k]);
    if (rec->time[k] >= t3 + 2.0) after = std::max(after, rec->limb_amp[k]);
    if (rec->time[k] >= t3 && below_at < 0 && rec->limb_amp[k] < 0.01) below_at = rec->time[k];
  }
  std::printf("  drive passes 3 at %.3f s; limb amplitude before %.3f, below 0.01 from %.3f s (+%.3f s), max from +2 s on %.3g\n",
              t3, before, below_at, below_at - t3, after);
  EXPECT_NEAR(t3, 4.0, 0.01);
  EXPECT_GT(before, 0.4);
  EXPECT_LT(after, 0.01);
  EXPECT_GE(below_at, t3);
  EXPECT_LT(below_at - t3, 2.0);
  ExpectActivationsInUnitInterval(*rec);
}

TEST(CpgBody, DriveSweep05To55KeepsActivationsInUnitInterval) {
  // Both sides ramp 0.5 -> 5.5 over 10 s in water (off, stepping, swimming, off), with the
  // swimming gains, and once more with the walking gains (10 s of ground are slow; the same
  // controller runs on ground in the walking test).
  std::unique_ptr<Recording> rec;
  const BodyRun s = RunCpgTrial("cpg-swimming", {"controller.cpg.drive_left=0.5", "controller.cpg.drive_right=0.5",
                                          "controller.cpg.drive_ramp_start_s=0", "controller.cpg.drive_ramp_end_s=10",
                                          "controller.cpg.drive_ramp_to=5.5"},
                         &rec);
  EXPECT_EQ(s.r.status, "ok") << s.r.diagnosis;
  EXPECT_GT(rec->ticks, 9990);
  ExpectActivationsInUnitInterval(*rec);
  std::unique_ptr<Recording> rec2;
  const BodyRun w = RunCpgTrial("cpg-walking", {"trial.environment=water", "controller.cpg.drive_left=0.5",
                                         "controller.cpg.drive_right=0.5", "controller.cpg.drive_ramp_start_s=0",
                                         "controller.cpg.drive_ramp_end_s=10", "controller.cpg.drive_ramp_to=5.5"},
                         &rec2);
  EXPECT_EQ(w.r.status, "ok") << w.r.diagnosis;
  EXPECT_GT(rec2->ticks, 9990);
  ExpectActivationsInUnitInterval(*rec2);
}

TEST(CpgBody, CpgTrialOnSimbodysCPodesIntegrator) {
  // CPodes is SimTKmath's SUNDIALS-2.x-era integrator: its N_V* symbols are loaded in this
  // process (the test links Simbody) while cpg.so uses its own SUNDIALS 6 copy (docs/cpg.md).
  std::unique_ptr<Recording> rec;
  const BodyRun c = RunCpgTrial("cpg-swimming", {"trial.duration_s=2", "simulation.integrator=cpodes"}, &rec);
  ASSERT_EQ(c.r.status, "ok") << c.r.diagnosis;
  EXPECT_DOUBLE_EQ(c.r.sim_time_s, 2.0);
  EXPECT_NE(c.r.sim_description.find("cpodes"), std::string::npos) << c.r.sim_description;
  EXPECT_GT(rec->ticks, 1990);
  EXPECT_GT(c.dx, 0.05);  // it swims (default integrator: ~0.18 m in 2 s)
  ExpectActivationsInUnitInterval(*rec);
}

TEST(CpgBody, CvodeFailureStopsTheTrialNamingTheFlagAndTime) {
  // max_steps 1 at the default tolerances: CVODE's start-up steps are far below 1 ms, so the first
  // tick fails; the host stops the trial (status controller_failed, exit 2 in salamander-sim) with
  // the plugin's message.
  const BodyRun c = RunCpgTrial("cpg-swimming", {"trial.duration_s=1", "controller.cpg.max_steps=1"});
  EXPECT_EQ(c.r.status, "controller_failed");
  std::printf("  diagnosis: %s\n", c.r.diagnosis.c_str());
  EXPECT_NE(c.r.diagnosis.find("CV_TOO_MUCH_WORK"), std::string::npos) << c.r.diagnosis;
  EXPECT_NE(c.r.diagnosis.find("t = "), std::string::npos) << c.r.diagnosis;
}
