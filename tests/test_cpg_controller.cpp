// Tests of the cpg controller: parameters, muscle mapping by name, activations, state, telemetry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cpg/controller.hpp"
#include "cpg/params.hpp"

using namespace salamander;
using namespace salamander::cpg;

namespace {

constexpr double kDt = 1e-3;

const std::vector<std::string>& JointNames() {  // the model's 27 joints
  static const std::vector<std::string> j = {
      "neck", "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7", "tail6", "tail5",
      "tail4", "tail3", "tail2", "tail1", "tail0", "tail_pitch",
      "lf_protraction", "lf_abduction", "lf_elbow", "rf_protraction", "rf_abduction", "rf_elbow",
      "lh_protraction", "lh_abduction", "lh_knee", "rh_protraction", "rh_abduction", "rh_knee"};
  return j;
}

std::vector<std::string> ModelMuscles() {  // the model's order (as in the brief)
  std::vector<std::string> m;
  for (const char* j : {"neck", "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7", "tail6",
                        "tail5", "tail4", "tail3", "tail2", "tail1", "tail0"}) {
    m.push_back(std::string(j) + "_left");
    m.push_back(std::string(j) + "_right");
  }
  for (const char* l : {"lf", "rf", "lh", "rh"})
    for (const char* k : {"protractor", "retractor", "abductor", "adductor", "extensor", "flexor"})
      m.push_back(std::string(l) + "_" + k);
  return m;
}

ControllerSetup MakeSetup(std::uint64_t seed = 1, std::vector<std::string> muscles = ModelMuscles()) {
  ControllerSetup s;
  s.muscle_names = std::move(muscles);
  s.joint_names = JointNames();
  s.control_step_s = kDt;
  s.seed = seed;
  return s;
}

Sensors At(double t) {
  Sensors s;
  s.time_s = t;
  s.joint_angle_rad.assign(JointNames().size(), 0.0);
  s.joint_rate_rad_s.assign(JointNames().size(), 0.0);
  return s;
}

std::unique_ptr<CpgController> Make(ParamValues& p, std::uint64_t seed = 1,
                                     std::vector<std::string> muscles = ModelMuscles()) {
  return std::make_unique<CpgController>(MakeSetup(seed, std::move(muscles)), p.Build());
}

int Index(const std::string& muscle) {
  const auto m = ModelMuscles();
  return static_cast<int>(std::find(m.begin(), m.end(), muscle) - m.begin());
}

// Steps from tick k0 to k1 (exclusive), calling f(t, activations) after each.
template <class F>
void Steps(CpgController& c, long k0, long k1, F&& f) {
  std::vector<double> act(kNumMuscles);
  for (long k = k0; k < k1; ++k) {
    const double t = k * kDt;
    c.Step(At(t), act);
    f(t, act);
  }
}

}  // namespace

TEST(CpgParams, DeclarationsAreConsistentWithTheDefaults) {
  std::set<std::string> names;
  for (const auto& d : kCpgParams) {
    EXPECT_TRUE(names.insert(d.name).second) << "duplicate " << d.name;
    ASSERT_NE(d.default_value, nullptr);
    ASSERT_NE(d.doc, nullptr);
    EXPECT_GT(std::strlen(d.doc), 10u) << d.name;
    if (d.type == SALAMANDER_PARAM_DOUBLE || d.type == SALAMANDER_PARAM_INT) {
      const double v = std::strtod(d.default_value, nullptr);
      EXPECT_GE(v, d.min) << d.name;
      EXPECT_LE(v, d.max) << d.name;
    }
  }
  for (const char* required : {"drive_left", "drive_right", "drive_ramp_start_s", "drive_ramp_end_s",
                               "drive_ramp_to", "gain_axial", "abductor_lead", "feedback_gain",
                               "feedback_kind", "integrator", "rtol", "atol", "restart_each_tick"})
    EXPECT_TRUE(names.count(required)) << required;

  ParamValues p;
  const CpgOptions o = ParseOptions(p.Build());
  const CpgOptions def;
  const NetworkOptions &n = o.network, &m = def.network;
  EXPECT_EQ(n.drive_left, m.drive_left);
  EXPECT_EQ(n.drive_right, m.drive_right);
  EXPECT_EQ(n.ramp_start_s, m.ramp_start_s);
  EXPECT_EQ(n.ramp_end_s, m.ramp_end_s);
  EXPECT_EQ(n.ramp_to, m.ramp_to);
  for (auto pr : {std::make_pair(n.body, m.body), std::make_pair(n.limb, m.limb)}) {
    EXPECT_EQ(pr.first.c_nu1, pr.second.c_nu1);
    EXPECT_EQ(pr.first.c_nu0, pr.second.c_nu0);
    EXPECT_EQ(pr.first.c_R1, pr.second.c_R1);
    EXPECT_EQ(pr.first.c_R0, pr.second.c_R0);
    EXPECT_EQ(pr.first.d_low, pr.second.d_low);
    EXPECT_EQ(pr.first.d_high, pr.second.d_high);
  }
  EXPECT_EQ(n.amplitude_rate, m.amplitude_rate);
  EXPECT_EQ(n.w_body, m.w_body);
  EXPECT_EQ(n.w_contra, m.w_contra);
  EXPECT_EQ(n.w_limb, m.w_limb);
  EXPECT_EQ(n.w_limb_body, m.w_limb_body);
  EXPECT_EQ(n.w_body_far, m.w_body_far);
  EXPECT_NEAR(n.body_phase_lag, m.body_phase_lag, 1e-15);
  EXPECT_NEAR(n.limb_body_phase_bias, m.limb_body_phase_bias, 1e-15);
  EXPECT_EQ(n.feedback, m.feedback);
  EXPECT_EQ(n.feedback_gain, m.feedback_gain);
  EXPECT_EQ(n.integrator, m.integrator);
  EXPECT_EQ(n.rtol, m.rtol);
  EXPECT_EQ(n.atol, m.atol);
  EXPECT_EQ(n.max_steps, m.max_steps);
  EXPECT_EQ(n.restart_each_tick, m.restart_each_tick);
  EXPECT_EQ(o.output.gain_axial, def.output.gain_axial);
  EXPECT_EQ(o.output.gain_limb, def.output.gain_limb);
  EXPECT_EQ(o.output.abductor_lead, def.output.abductor_lead);
  EXPECT_EQ(o.output.extensor_tonic, def.output.extensor_tonic);
  EXPECT_EQ(o.output.flexor_tonic, def.output.flexor_tonic);
  EXPECT_EQ(o.output.fold_retractor, def.output.fold_retractor);
  EXPECT_EQ(o.output.abductor_tonic, def.output.abductor_tonic);
  EXPECT_EQ(o.output.adductor_tonic, def.output.adductor_tonic);
  EXPECT_EQ(o.output.limb_burst, def.output.limb_burst);
  EXPECT_EQ(o.output.gain_tail, def.output.gain_tail);
  EXPECT_EQ(o.output.gain_abductor, def.output.gain_abductor);
  EXPECT_EQ(o.output.gain_adductor, def.output.gain_adductor);
  EXPECT_EQ(o.output.fore_limb_scale, def.output.fore_limb_scale);
  EXPECT_EQ(o.output.hind_limb_scale, def.output.hind_limb_scale);
  EXPECT_EQ(o.output.gain_sidestep, def.output.gain_sidestep);
  EXPECT_EQ(o.output.sidestep_lead, def.output.sidestep_lead);
  EXPECT_EQ(o.output.swim_abductor, def.output.swim_abductor);
  EXPECT_EQ(o.output.swim_adductor, def.output.swim_adductor);

  ParamValues bad;
  bad.Set("integrator", "rk4");
  try {
    ParseOptions(bad.Build());
    ADD_FAILURE() << "accepted integrator rk4";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rk4"), std::string::npos);
  }
  ParamValues bad2;
  bad2.Set("feedback_kind", "vision");
  EXPECT_THROW(ParseOptions(bad2.Build()), std::invalid_argument);
}

TEST(CpgController, MusclesAreMappedByName) {
  ParamValues p;
  for (const std::string gone : {"lf_flexor", "neck_left", "tail0_right", "rh_abductor"}) {
    auto m = ModelMuscles();
    m.erase(std::find(m.begin(), m.end(), gone));
    try {
      Make(p, 1, m);
      ADD_FAILURE() << "accepted a model without " << gone;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + gone + "'"), std::string::npos) << e.what();
    }
  }
  auto extra = ModelMuscles();
  extra.push_back("jaw_closer");
  try {
    Make(p, 1, extra);
    ADD_FAILURE() << "accepted an unknown muscle";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'jaw_closer'"), std::string::npos) << e.what();
  }
  auto dup = ModelMuscles();
  dup.back() = dup.front();
  EXPECT_THROW(Make(p, 1, dup), std::invalid_argument);

  // Any order: a shuffled model gets the same activations per name.
  auto shuffled = ModelMuscles();
  std::mt19937 g(5);
  std::shuffle(shuffled.begin(), shuffled.end(), g);
  auto a = Make(p, 3), b = Make(p, 3, shuffled);
  std::vector<double> ea(kNumMuscles), eb(kNumMuscles);
  for (long k = 0; k < 1500; ++k) {
    a->Step(At(k * kDt), ea);
    b->Step(At(k * kDt), eb);
  }
  const auto names = ModelMuscles();
  for (int i = 0; i < kNumMuscles; ++i) {
    const int j = static_cast<int>(std::find(shuffled.begin(), shuffled.end(), names[i]) - shuffled.begin());
    EXPECT_EQ(ea[i], eb[j]) << names[i];
  }
}

TEST(CpgController, ActivationsStayInUnitIntervalOverDrive0To6) {
  long count = 0;
  double max_seen = 0;
  for (double gain : {0.08, 0.95}) {
    for (double d = 0.0; d <= 6.0 + 1e-9; d += 0.25) {
      ParamValues p;
      p.Set("drive_left", d).Set("drive_right", std::min(6.0, d + 0.5)).Set("gain_axial", gain)
          .Set("gain_limb", gain).Set("fold_retractor", 1.0)
          .Set("adductor_tonic", gain > 0.5 ? 1.0 : 0.3);
      auto c = Make(p, static_cast<std::uint64_t>(d * 4) + 1);
      Steps(*c, 0, 3000, [&](double, const std::vector<double>& e) {
        for (double v : e) {
          ASSERT_TRUE(std::isfinite(v));
          ASSERT_GE(v, 0.0);
          ASSERT_LE(v, 1.0);
          max_seen = std::max(max_seen, v);
          ++count;
        }
      });
    }
  }
  // The burst pattern with the side-step and large gains, left and right drives apart.
  for (double d = 0.0; d <= 6.0 + 1e-9; d += 0.5) {
    ParamValues p;
    p.Set("drive_left", d).Set("drive_right", std::max(0.0, d - 0.75)).Set("limb_pattern", "burst")
        .Set("gain_limb", 0.95).Set("gain_abductor", 0.95).Set("gain_adductor", 0.95)
        .Set("fore_limb_scale", 2.0).Set("gain_sidestep", 2.0).Set("gain_tail", 0.95)
        .Set("swim_abductor", 1.0).Set("swim_adductor", 1.0).Set("fold_retractor", 1.0);
    auto c = Make(p, static_cast<std::uint64_t>(d * 2) + 3);
    Steps(*c, 0, 2000, [&](double, const std::vector<double>& e) {
      for (double v : e) {
        ASSERT_TRUE(std::isfinite(v) && v >= 0.0 && v <= 1.0);
        ++count;
      }
    });
  }
  // A full sweep 0 -> 6 in 12 s through every regime boundary.
  ParamValues p;
  p.Set("drive_left", 0.0).Set("drive_right", 0.0).Set("drive_ramp_start_s", 0.0)
      .Set("drive_ramp_end_s", 12.0).Set("drive_ramp_to", 6.0);
  auto c = Make(p, 9);
  Steps(*c, 0, 12500, [&](double, const std::vector<double>& e) {
    for (double v : e) {
      ASSERT_TRUE(std::isfinite(v) && v >= 0.0 && v <= 1.0);
      ++count;
    }
  });
  std::printf("  %ld activations checked, all in [0, 1]\n", count);
}

TEST(CpgController, ActivationAmplitudesAreSmall) {
  // Axial amplitude (max - min) / 2 = gain_axial R: 0.08 * 0.391 = 0.031 at d = 3.
  ParamValues p;
  p.Set("drive_left", 3.0).Set("drive_right", 3.0);
  auto c = Make(p, 2);
  double amax = 0, amin = 1, pmax = 0, pmin = 1;
  Steps(*c, 0, 8000, [&](double t, const std::vector<double>& e) {
    if (t < 5.0) return;
    amax = std::max(amax, e[Index("trunk2_left")]);
    amin = std::min(amin, e[Index("trunk2_left")]);
  });
  const double axial_amp = (amax - amin) / 2;
  ParamValues q;  // limbs at d = 2: gain_limb R_limb = 0.4 * 0.393 = 0.157
  auto s = Make(q, 2);
  Steps(*s, 0, 8000, [&](double t, const std::vector<double>& e) {
    if (t < 5.0) return;
    pmax = std::max(pmax, e[Index("lf_protractor")]);
    pmin = std::min(pmin, e[Index("lf_protractor")]);
  });
  const double limb_amp = (pmax - pmin) / 2;
  std::printf("  activation amplitude: axial %.4f at d=3 (peak %.4f), limb protractor %.4f at d=2 (peak %.4f)\n",
              axial_amp, amax, limb_amp, pmax);
  EXPECT_GE(axial_amp, 0.02);
  EXPECT_LE(axial_amp, 0.05);
  EXPECT_NEAR(axial_amp, 0.08 * (0.065 * 3 + 0.196), 1e-3);
  EXPECT_GE(limb_amp, 0.1);
  EXPECT_LE(limb_amp, 0.3);
}

TEST(CpgController, LimbMuscleMapping) {
  ParamValues p;  // d = 2: stepping
  auto c = Make(p, 4);
  const double lead = kTwoPi * 0.09;
  Steps(*c, 0, 6000, [&](double, const std::vector<double>&) {});
  std::vector<double> e(kNumMuscles);
  const auto y = c->network().state();
  c->Step(At(6.0), e);
  const int i = LimbOscillator(0);
  const double r = y[kNumOscillators + i], th = y[i];
  EXPECT_NEAR(e[Index("lf_protractor")], 0.4 * r * (1 + std::cos(th)), 1e-12);
  EXPECT_NEAR(e[Index("lf_retractor")], 0.4 * r * (1 - std::cos(th)), 1e-12);
  EXPECT_NEAR(e[Index("lf_abductor")], 0.2 + 0.4 * r * (1 + std::cos(th + lead)), 1e-12);
  EXPECT_NEAR(e[Index("lf_adductor")], 0.3 + 0.4 * r * (1 - std::cos(th + lead)), 1e-12);
  EXPECT_EQ(e[Index("lf_extensor")], 0.3);
  EXPECT_EQ(e[Index("lf_flexor")], 0.3);
  EXPECT_NEAR(e[Index("trunk2_left")], 0.08 * y[kNumOscillators + 3] * (1 + std::cos(y[3])), 1e-12);

  // Swimming: limb rhythm off, limbs folded back by the retractors.
  ParamValues s;
  s.Set("drive_left", 4.0).Set("drive_right", 4.0);
  auto w = Make(s, 4);
  std::vector<double> last;
  Steps(*w, 0, 3000, [&](double, const std::vector<double>& a) { last = a; });
  for (const char* l : {"lf", "rf", "lh", "rh"}) {
    const std::string L = l;
    EXPECT_EQ(last[Index(L + "_retractor")], 0.6);
    EXPECT_EQ(last[Index(L + "_protractor")], 0.0);
    EXPECT_EQ(last[Index(L + "_abductor")], 0.2);  // tonic only
    EXPECT_EQ(last[Index(L + "_adductor")], 0.3);
    EXPECT_EQ(last[Index(L + "_extensor")], 0.3);
  }
  // Off: every activation zero.
  ParamValues off;
  off.Set("drive_left", 0.5).Set("drive_right", 5.5);
  auto o = Make(off, 4);
  Steps(*o, 0, 2000, [&](double, const std::vector<double>& a) {
    for (double v : a) ASSERT_EQ(v, 0.0);
  });
}

TEST(CpgController, BurstPatternSideStepAndSwimmingLimbs) {
  // limb_pattern burst (the walking trial's mapping): b = max(cos, 0)^3, Eq. 2 muscle g r b, Eq. 3
  // muscle g (R - r b); fore/hind scales; gain_tail on tail7..tail0; the elbow side-step from the
  // drive difference.
  ParamValues p;
  p.Set("drive_left", 2.25).Set("drive_right", 1.75).Set("limb_pattern", "burst")
      .Set("gain_limb", 0.178).Set("gain_abductor", 0.305).Set("gain_adductor", 0.204)
      .Set("abductor_tonic", 0.0).Set("adductor_tonic", 0.05).Set("extensor_tonic", 0.25)
      .Set("flexor_tonic", 0.25).Set("fore_limb_scale", 1.15).Set("hind_limb_scale", 0.85)
      .Set("gain_axial", 0.02).Set("gain_tail", 0.3).Set("gain_sidestep", 0.15);
  auto c = Make(p, 4);
  Steps(*c, 0, 6000, [&](double, const std::vector<double>&) {});
  const auto y = c->network().state();
  std::vector<double> e(kNumMuscles);
  c->Step(At(6.0), e);
  const NetworkOptions def;
  auto b = [](double th) { return std::pow(std::max(0.0, std::cos(th)), 3); };
  const double lead = kTwoPi * 0.09, slead = kTwoPi * 0.08, s = 0.15 * (2.25 - 1.75);
  for (int l = 0; l < kNumLimbs; ++l) {
    const std::string L = kLimbs[l];
    const int i = LimbOscillator(l);
    const double r = y[kNumOscillators + i], th = y[i];
    const double R = def.limb.R(IsLeftLimb(l) ? 2.25 : 1.75);
    const double k = IsForeLimb(l) ? 1.15 : 0.85;
    EXPECT_NEAR(e[Index(L + "_protractor")], k * 0.178 * r * b(th), 1e-12) << L;
    EXPECT_NEAR(e[Index(L + "_retractor")], k * 0.178 * (R - r * b(th)), 1e-12) << L;
    EXPECT_NEAR(e[Index(L + "_abductor")], k * 0.305 * r * b(th + lead), 1e-12) << L;
    EXPECT_NEAR(e[Index(L + "_adductor")], 0.05 + k * 0.204 * (R - r * b(th + lead)), 1e-12) << L;
    double ext = 0.25, flx = 0.25;
    if (IsForeLimb(l)) {
      const double eq2 = s * r * b(th + slead), eq3 = s * (R - r * b(th + slead));
      ext += IsLeftLimb(l) ? eq2 : eq3;  // d_left > d_right: the left elbow extends in swing
      flx += IsLeftLimb(l) ? eq3 : eq2;
    }
    EXPECT_NEAR(e[Index(L + "_extensor")], ext, 1e-12) << L;
    EXPECT_NEAR(e[Index(L + "_flexor")], flx, 1e-12) << L;
  }
  EXPECT_NEAR(e[Index("trunk2_left")], 0.02 * y[kNumOscillators + 3] * (1 + std::cos(y[3])), 1e-12);
  EXPECT_NEAR(e[Index("tail4_right")],
              0.3 * y[kNumOscillators + BodyRight(9)] * (1 + std::cos(y[BodyRight(9)])), 1e-12);
  // At lock (r = R, equal drives: uniform phase speed) the burst pattern is Eqs. 2-3: the
  // protractor dominates (swing) during 20.8 % of the cycle.
  ParamValues eq = p;
  eq.Set("drive_left", 2.0).Set("drive_right", 2.0);
  auto ce = Make(eq, 4);
  Steps(*ce, 0, 6000, [&](double, const std::vector<double>&) {});
  int swing = 0, n = 0;
  Steps(*ce, 6000, 8500, [&](double, const std::vector<double>& a) {
    swing += a[Index("lf_protractor")] > a[Index("lf_retractor")];
    ++n;
  });
  std::printf("  burst pattern: lf protractor dominant %.3f of the time\n", double(swing) / n);
  EXPECT_NEAR(double(swing) / n, 0.208, 0.01);

  // Swimming: swim_abductor / swim_adductor replace the tonic levels; the rhythm is off.
  ParamValues w;
  w.Set("drive_left", 4.0).Set("drive_right", 4.0).Set("limb_pattern", "burst")
      .Set("fold_retractor", 0.5).Set("swim_abductor", 0.15).Set("swim_adductor", 0.25)
      .Set("gain_sidestep", 0.5);
  auto sw = Make(w, 4);
  std::vector<double> last;
  Steps(*sw, 0, 3000, [&](double, const std::vector<double>& a) { last = a; });
  for (const char* l : {"lf", "rf", "lh", "rh"}) {
    const std::string L = l;
    EXPECT_NEAR(last[Index(L + "_retractor")], 0.5, 1e-9) << L;
    EXPECT_NEAR(last[Index(L + "_protractor")], 0.0, 1e-9) << L;
    EXPECT_NEAR(last[Index(L + "_abductor")], 0.15, 1e-9) << L;
    EXPECT_NEAR(last[Index(L + "_adductor")], 0.25, 1e-9) << L;
    EXPECT_EQ(last[Index(L + "_extensor")], 0.3) << L;  // no side-step while swimming
  }
  ParamValues bad;
  bad.Set("limb_pattern", "square");
  EXPECT_THROW(ParseOptions(bad.Build()), std::invalid_argument);
}

TEST(CpgController, OutputAtTickStartThenIntegrate) {
  ParamValues p;
  auto c = Make(p, 6);
  std::vector<double> e(kNumMuscles);
  for (long k = 0; k < 500; ++k) {
    const double t = 0.5 + k * kDt;  // a host that starts at 0.5 s
    const auto y = c->network().state();
    const bool first = k == 0;
    c->Step(At(t), e);
    EXPECT_EQ(c->network().time(), t + kDt);
    const auto expect = c->Activations(y, t);
    for (int i = 0; i < kNumMuscles; ++i) ASSERT_EQ(e[Index(MuscleNames()[i])], expect[i]);
    if (first) {
      for (int i = 0; i < 2 * kNumAxial; ++i) EXPECT_EQ(e[i], 0.0) << "r = 0 at the first tick";
    }
  }
  // Time may not run backwards.
  EXPECT_THROW(c->Step(At(0.1), e), std::runtime_error);
}

TEST(CpgController, SaveRestoreAndReset) {
  for (bool restart : {false, true}) {
    ParamValues p;
    p.Set("restart_each_tick", restart ? 1.0 : 0.0);
    auto a = Make(p, 8), b = Make(p, 99);
    std::vector<double> ea(kNumMuscles), eb(kNumMuscles);
    Steps(*a, 0, 1000, [](double, const std::vector<double>&) {});
    const auto snap = a->SaveState();
    b->RestoreState(snap);
    double diff = 0;
    for (long k = 1000; k < 3000; ++k) {
      a->Step(At(k * kDt), ea);
      b->Step(At(k * kDt), eb);
      for (int i = 0; i < kNumMuscles; ++i) diff = std::max(diff, std::fabs(ea[i] - eb[i]));
    }
    std::printf("  controller save/restore (restart_each_tick=%d): max activation difference %.3g over 2 s\n",
                restart, diff);
    if (restart) {
      EXPECT_EQ(diff, 0.0);
    } else {
      EXPECT_LT(diff, 1e-5);
    }
  }
  // Reset replays the run exactly.
  ParamValues p;
  auto c = Make(p, 8);
  std::vector<std::vector<double>> first, second;
  Steps(*c, 0, 800, [&](double, const std::vector<double>& e) { first.push_back(e); });
  c->Reset();
  Steps(*c, 0, 800, [&](double, const std::vector<double>& e) { second.push_back(e); });
  EXPECT_EQ(first, second);
  EXPECT_THROW(c->RestoreState(std::vector<uint8_t>(3, 0)), std::invalid_argument);
}

TEST(CpgController, DeterminismAcrossInstances) {
  ParamValues p;
  auto a = Make(p, 21), b = Make(p, 21), c = Make(p, 22);
  std::vector<double> ea(kNumMuscles), eb(kNumMuscles), ec(kNumMuscles);
  bool differs = false;
  for (long k = 0; k < 2000; ++k) {
    a->Step(At(k * kDt), ea);
    b->Step(At(k * kDt), eb);
    c->Step(At(k * kDt), ec);
    ASSERT_EQ(ea, eb);
    differs = differs || ea != ec;
  }
  EXPECT_TRUE(differs);
}

TEST(CpgController, Telemetry) {
  ParamValues p;
  p.Set("drive_ramp_start_s", 1.0).Set("drive_ramp_end_s", 3.0).Set("drive_ramp_to", 4.0);
  auto c = Make(p, 1);
  std::vector<double> e(kNumMuscles);
  auto value = [&](const std::string& name) {
    for (const auto& kv : c->Telemetry())
      if (kv.first == name) return kv.second;
    ADD_FAILURE() << "no telemetry " << name;
    return std::nan("");
  };
  for (long k = 0; k <= 500; ++k) c->Step(At(k * kDt), e);
  EXPECT_DOUBLE_EQ(value("drive_left"), 2.0);
  EXPECT_DOUBLE_EQ(value("frequency_Hz"), 0.4);  // limb nu(2)
  for (long k = 501; k <= 2000; ++k) c->Step(At(k * kDt), e);
  EXPECT_NEAR(value("drive_right"), 3.0, 1e-12);
  EXPECT_NEAR(value("frequency_Hz"), 0.6, 1e-12);
  for (long k = 2001; k <= 4000; ++k) c->Step(At(k * kDt), e);
  EXPECT_NEAR(value("frequency_Hz"), 1.1, 1e-12);  // body nu(4)
  const double ph = value("phase.trunk2_left");
  EXPECT_GE(ph, 0.0);
  EXPECT_LT(ph, kTwoPi);
  EXPECT_NEAR(value("amp.trunk2_left"), 0.065 * 4 + 0.196, 1e-3);
  EXPECT_LT(std::fabs(value("amp.lf")), 1e-3);
  EXPECT_EQ(c->Telemetry().size(), 3u + 2u * kNumOscillators);
}

TEST(CpgController, StretchFeedbackNeedsItsJoints) {
  ParamValues p;
  p.Set("feedback_kind", "stretch").Set("feedback_gain", 2.0);
  ControllerSetup s = MakeSetup();
  s.joint_names.erase(std::find(s.joint_names.begin(), s.joint_names.end(), "rh_protraction"));
  try {
    CpgController c(s, p.Build());
    ADD_FAILURE() << "accepted a model without rh_protraction";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'rh_protraction'"), std::string::npos) << e.what();
  }
  auto c = Make(p, 1);
  std::vector<double> e(kNumMuscles);
  for (long k = 0; k < 2000; ++k) {
    Sensors x = At(k * kDt);
    for (std::size_t j = 0; j < x.joint_angle_rad.size(); ++j)
      x.joint_angle_rad[j] = 0.2 * std::sin(k * kDt * 5 + j);
    c->Step(x, e);
    for (double v : e) ASSERT_TRUE(std::isfinite(v) && v >= 0 && v <= 1);
  }
}
