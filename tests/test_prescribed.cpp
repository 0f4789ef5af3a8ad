// Unit tests of the prescribed controller (plugins/prescribed) and the tonic controller
// (plugins/tonic): Eqs. 2-3, the gait phase tables, turning, bounds, state and parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "prescribed/controller.hpp"
#include "prescribed/param_store.hpp"
#include "prescribed/params.hpp"
#include "prescribed/pattern.hpp"
#include "tonic/tonic.hpp"

namespace sp = salamander::prescribed;
using salamander::ControllerSetup;
using salamander::Sensors;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> MuscleNames() {
  std::vector<std::string> m;
  for (const char* j : sp::kAxialJoints) {
    m.push_back(std::string(j) + "_left");
    m.push_back(std::string(j) + "_right");
  }
  for (const char* l : sp::kLimbs)
    for (const char* k : sp::kLimbMuscles) m.push_back(std::string(l) + "_" + k);
  return m;
}

ControllerSetup MakeSetup() {
  ControllerSetup s;
  s.muscle_names = MuscleNames();
  s.control_step_s = 1e-3;
  return s;
}

size_t Index(const std::string& muscle) {
  const auto names = MuscleNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == muscle) return i;
  ADD_FAILURE() << "no muscle " << muscle;
  return 0;
}

sp::ParamStore Store(const std::vector<std::pair<std::string, std::string>>& overrides = {}) {
  sp::ParamStore s(sp::kPrescribedParams);
  for (const auto& [k, v] : overrides) s.SetFromText(k, v);
  return s;
}

sp::PrescribedController Make(const std::vector<std::pair<std::string, std::string>>& o = {}) {
  return sp::PrescribedController(MakeSetup(), Store(o).Params());
}

double Act(const sp::PrescribedController& c, const std::string& muscle, double t) {
  std::vector<double> a;
  c.Evaluate(t, a);
  return a[Index(muscle)];
}

// The cycle phase (in [0, 1), as a fraction of f t) at which an Eq. 2 muscle peaks, found by
// scanning one cycle of the activations (not by reading the drive table).
double PeakPhase(const sp::PrescribedController& c, const std::string& muscle, double t0 = 0) {
  const double f = c.config().frequency_Hz, T = 1.0 / f;
  const int n = 20000;
  double best = -1, best_t = 0;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + T * i / n;
    const double a = Act(c, muscle, t);
    if (a > best) {
      best = a;
      best_t = t;
    }
  }
  double ph = std::fmod(f * best_t, 1.0);
  return ph < 0 ? ph + 1 : ph;
}

// Signed cycle difference b - a wrapped into (-0.5, 0.5].
double Wrap(double d) {
  d = std::fmod(d, 1.0);
  if (d > 0.5) d -= 1;
  if (d <= -0.5) d += 1;
  return d;
}

// How much later (in cycles, (-0.5, 0.5]) muscle b peaks than muscle a.
double Lag(const sp::PrescribedController& c, const std::string& a, const std::string& b) {
  return Wrap(PeakPhase(c, b) - PeakPhase(c, a));
}

constexpr double kPhaseTol = 2e-4;  // cycles: the scan resolution is 5e-5

}  // namespace

// ---------------------------------------------------------------- Eqs. 2-3
TEST(PrescribedPattern, EquationsAtKnownPhases) {
  const double A = 0.37;
  EXPECT_NEAR(sp::PatternEp(A, kPi / 2), A, 1e-15);
  EXPECT_NEAR(sp::PatternEr(A, kPi / 2), 0.0, 1e-15);
  EXPECT_NEAR(sp::PatternEp(A, 3 * kPi / 2), 0.0, 1e-15);  // half-wave: negative lobe cut
  EXPECT_NEAR(sp::PatternEr(A, 3 * kPi / 2), A, 1e-15);
  EXPECT_NEAR(sp::PatternEp(A, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(sp::PatternEr(A, 0.0), A, 1e-15);
  // sin^3 at pi/6 is 1/8.
  EXPECT_NEAR(sp::PatternEp(A, kPi / 6), A / 8, 1e-15);
  EXPECT_NEAR(sp::PatternEr(A, kPi / 6), A * 7 / 8, 1e-15);
  // 'abs' mode: |sin^3|.
  EXPECT_NEAR(sp::PatternEp(A, 3 * kPi / 2, sp::Rectify::kAbs), A, 1e-15);
  EXPECT_NEAR(sp::PatternEr(A, 3 * kPi / 2, sp::Rectify::kAbs), 0.0, 1e-15);
  EXPECT_NEAR(sp::PatternEp(A, kPi / 2, sp::Rectify::kAbs), A, 1e-15);
  EXPECT_NEAR(sp::PatternEp(A, 7 * kPi / 6, sp::Rectify::kAbs), A / 8, 1e-14);
  EXPECT_EQ(sp::ParseRectify("half"), sp::Rectify::kHalf);
  EXPECT_EQ(sp::ParseRectify("abs"), sp::Rectify::kAbs);
  EXPECT_THROW(sp::ParseRectify("full"), std::invalid_argument);
}

TEST(PrescribedPattern, ProtractorDominantWindowIs20_8PercentOfTheCycle) {
  // E_p > E_r  <=>  sin^3 > 1/2: theta in (asin(2^-1/3), pi - asin(2^-1/3)).
  const int n = 1000000;
  int dominant = 0;
  for (int i = 0; i < n; ++i) {
    const double theta = 2 * kPi * (i + 0.5) / n;
    if (sp::PatternEp(1.0, theta) > sp::PatternEr(1.0, theta)) ++dominant;
  }
  const double share = static_cast<double>(dominant) / n;
  EXPECT_NEAR(share, 0.208, 0.002);
  const double exact = (kPi - 2 * std::asin(std::pow(0.5, 1.0 / 3.0))) / (2 * kPi);
  EXPECT_NEAR(share, exact, 1e-5);
}

TEST(PrescribedPattern, PairsAreComplementaryAndBounded) {
  for (int i = 0; i < 1000; ++i) {
    const double theta = 2 * kPi * i / 1000.0;
    for (auto mode : {sp::Rectify::kHalf, sp::Rectify::kAbs}) {
      const double ep = sp::PatternEp(0.8, theta, mode), er = sp::PatternEr(0.8, theta, mode);
      EXPECT_NEAR(ep + er, 0.8, 1e-14);
      EXPECT_GE(ep, 0.0);
      EXPECT_LE(ep, 0.8);
    }
  }
}

// ---------------------------------------------------------------- parameters
TEST(PrescribedParams, EveryDeclarationIsComplete) {
  std::set<std::string> names;
  for (const auto& d : sp::kPrescribedParams) {
    ASSERT_NE(d.name, nullptr);
    EXPECT_TRUE(names.insert(d.name).second) << "duplicate " << d.name;
    ASSERT_NE(d.unit, nullptr) << d.name;
    ASSERT_NE(d.default_value, nullptr) << d.name;
    ASSERT_NE(d.doc, nullptr) << d.name;
    EXPECT_GT(std::string(d.doc).size(), 10u) << d.name;
    if (d.type != SALAMANDER_PARAM_STRING) {
      EXPECT_LE(d.min, d.max) << d.name;
    }
  }
  for (const char* required :
       {"gait", "frequency_Hz", "rectify", "abductor_lead", "knee_tonic", "turn_direction",
        "turn_start_s", "turn_duration_s", "turn_strategy", "bend_increment", "sidestep_amplitude"})
    EXPECT_TRUE(names.count(required)) << required;
  // Every default parses and passes its own range (ParamStore checks both).
  EXPECT_NO_THROW(Store());
  const sp::PrescribedConfig c = sp::ParseConfig(Store().Params());
  EXPECT_EQ(c.gait, sp::Gait::kWalking);
  EXPECT_DOUBLE_EQ(c.frequency_Hz, 2.0);
  EXPECT_EQ(c.rectify, sp::Rectify::kHalf);
  EXPECT_DOUBLE_EQ(c.abductor_lead, 0.09);
  EXPECT_GE(c.knee_tonic, 0.2);
  EXPECT_LE(c.knee_tonic, 0.3);
  EXPECT_DOUBLE_EQ(c.turn_start_s, 1.0);
  EXPECT_DOUBLE_EQ(c.turn_duration_s, 3.0);
  EXPECT_EQ(c.turn_strategy, sp::TurnStrategy::kNone);
  EXPECT_EQ(c.turn_direction, 1);
  EXPECT_DOUBLE_EQ(c.sidestep_lead, 0.08);
}

TEST(PrescribedParams, BadValuesAreRejectedByName) {
  auto expect_error = [](std::vector<std::pair<std::string, std::string>> o, const std::string& word) {
    try {
      Make(o);
      ADD_FAILURE() << "no error for " << o[0].first << "=" << o[0].second;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_error({{"gait", "galloping"}}, "gait");
  expect_error({{"rectify", "full"}}, "rectify");
  expect_error({{"turn_strategy", "spin"}}, "turn_strategy");
  expect_error({{"bend_joints", "legs"}}, "bend_joints");
  expect_error({{"turn_direction", "0"}}, "turn_direction");
  expect_error({{"limb_phases", "[0, 0.5]"}}, "limb_phases");
  expect_error({{"axial_phases", "[0, 0.5, 1]"}}, "axial_phases");
  expect_error({{"axial_amplitudes", "[0.1]"}}, "axial_amplitudes");
  expect_error({{"gait", "swimming"}, {"turn_strategy", "sidestep"}}, "swimming");
  // The store (host side) rejects out-of-range numbers before the controller sees them.
  EXPECT_THROW(Store({{"axial_amplitude", "1.5"}}), std::invalid_argument);
  EXPECT_THROW(Store({{"frequency_Hz", "0"}}), std::invalid_argument);
  EXPECT_THROW(Store({{"turn_direction", "0.5"}}), std::invalid_argument);
  EXPECT_THROW(Store({{"no_such_param", "1"}}), std::invalid_argument);
}

TEST(PrescribedController, MissingMuscleIsNamed) {
  for (const std::string missing : {"lh_abductor", "tail3_right", "neck_left", "rf_flexor"}) {
    ControllerSetup s = MakeSetup();
    s.muscle_names.erase(std::find(s.muscle_names.begin(), s.muscle_names.end(), missing));
    try {
      sp::PrescribedController c(s, Store().Params());
      ADD_FAILURE() << "no error without " << missing;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + missing + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(PrescribedController, MapsMusclesByNameNotPosition) {
  ControllerSetup s = MakeSetup();
  std::vector<std::string> reversed(s.muscle_names.rbegin(), s.muscle_names.rend());
  ControllerSetup r = s;
  r.muscle_names = reversed;
  r.muscle_names.push_back("extra_muscle");  // unknown muscles are held at 0
  auto p = Store({{"gait", "trotting"}});
  sp::PrescribedController a(s, p.Params()), b(r, p.Params());
  for (double t : {0.0, 0.13, 0.377, 1.9}) {
    std::vector<double> x, y;
    a.Evaluate(t, x);
    b.Evaluate(t, y);
    ASSERT_EQ(y.size(), x.size() + 1);
    for (size_t i = 0; i < x.size(); ++i) EXPECT_DOUBLE_EQ(x[i], y[x.size() - 1 - i]) << i;
    EXPECT_EQ(y.back(), 0.0);
  }
}

// ---------------------------------------------------------------- equations per muscle
TEST(PrescribedController, MuscleToEquationAssignment) {
  // Zero offsets, equal pair amplitudes: Eq. 2 + Eq. 3 of a pair sum to A at every instant, the
  // Eq. 2 muscle is 0 at least half of the cycle (half-wave), the Eq. 3 one is then at A.
  auto c = Make({{"gait", "trotting"}, {"protractor_amplitude", "0.3"}, {"retractor_amplitude", "0.3"},
                 {"abductor_amplitude", "0.2"}, {"adductor_amplitude", "0.2"}});
  for (const char* l : sp::kLimbs) {
    const std::string n = std::string(l) + "_";
    int pro_zero = 0;
    for (int i = 0; i < 500; ++i) {
      const double t = i * 0.001;
      EXPECT_NEAR(Act(c, n + "protractor", t) + Act(c, n + "retractor", t), 0.3, 1e-12);
      EXPECT_NEAR(Act(c, n + "abductor", t) + Act(c, n + "adductor", t), 0.2, 1e-12);
      EXPECT_DOUBLE_EQ(Act(c, n + "extensor", t), c.config().knee_tonic);
      EXPECT_DOUBLE_EQ(Act(c, n + "flexor", t), c.config().knee_tonic);
      if (Act(c, n + "protractor", t) == 0.0) ++pro_zero;
    }
    EXPECT_GE(pro_zero, 249) << l;
    // The protractor's maximum is A (Eq. 2 at theta = pi/2).
    double mx = 0;
    for (int i = 0; i < 5000; ++i) mx = std::max(mx, Act(c, n + "protractor", i * 1e-4));
    EXPECT_NEAR(mx, 0.3, 1e-6);
  }
  // Axial: both sides on Eq. 2, the right half a cycle after the left.
  for (const char* j : sp::kAxialJoints) {
    const std::string n = j;
    EXPECT_NEAR(Lag(c, n + "_left", n + "_right"), 0.5, kPhaseTol) << j;
    double mn = 1;
    for (int i = 0; i < 500; ++i) mn = std::min(mn, Act(c, n + "_left", i * 0.001));
    EXPECT_EQ(mn, 0.0) << j;
  }
}

TEST(PrescribedController, OffsetsAndSeparateAmplitudes) {
  auto c = Make({{"protractor_amplitude", "0.1"}, {"retractor_amplitude", "0.2"},
                 {"abductor_offset", "0.05"}, {"axial_offset", "0.03"}, {"knee_tonic", "0.27"}});
  for (int i = 0; i < 500; ++i) {
    const double t = i * 0.001;
    EXPECT_GE(Act(c, "lf_abductor", t), 0.05);
    EXPECT_GE(Act(c, "trunk2_left", t), 0.03);
    EXPECT_DOUBLE_EQ(Act(c, "rh_flexor", t), 0.27);
  }
  // Protractor peak = 0.1; retractor then 0, and 0.2 while the protractor is off.
  const double ph = PeakPhase(c, "lf_protractor");
  EXPECT_NEAR(Act(c, "lf_protractor", ph / 2.0), 0.1, 1e-6);
  EXPECT_NEAR(Act(c, "lf_retractor", ph / 2.0), 0.0, 1e-6);
  EXPECT_NEAR(Act(c, "lf_retractor", (ph + 0.5) / 2.0), 0.2, 1e-12);
}

TEST(PrescribedController, FrequencyAndPhaseConvention) {
  // Phase = delay: a unit with lag phi peaks at f t = 0.25 + phi (theta = 2 pi (f t - phi)).
  auto c = Make({{"gait", "trotting"}, {"frequency_Hz", "3.0"},
                 {"limb_phases", "[0.1, 0.6, 0.6, 0.1]"}});
  EXPECT_NEAR(PeakPhase(c, "lf_protractor"), 0.35, kPhaseTol);
  EXPECT_NEAR(PeakPhase(c, "rf_protractor"), 0.85, kPhaseTol);
  // Period 1/f.
  for (double t : {0.01, 0.2, 0.31})
    EXPECT_NEAR(Act(c, "lf_protractor", t), Act(c, "lf_protractor", t + 1.0 / 3.0), 1e-12);
}

// ---------------------------------------------------------------- gaits
TEST(PrescribedGaits, TrottingPhaseRelations) {
  auto c = Make({{"gait", "trotting"}});
  // Diagonal limbs in phase, adjacent (ipsi- and contralateral) half a cycle apart.
  EXPECT_NEAR(Lag(c, "lf_protractor", "rh_protractor"), 0.0, kPhaseTol);
  EXPECT_NEAR(Lag(c, "rf_protractor", "lh_protractor"), 0.0, kPhaseTol);
  EXPECT_NEAR(std::fabs(Lag(c, "lf_protractor", "rf_protractor")), 0.5, kPhaseTol);
  EXPECT_NEAR(std::fabs(Lag(c, "lf_protractor", "lh_protractor")), 0.5, kPhaseTol);
  EXPECT_NEAR(std::fabs(Lag(c, "rh_protractor", "rf_protractor")), 0.5, kPhaseTol);
  EXPECT_NEAR(std::fabs(Lag(c, "rh_protractor", "lh_protractor")), 0.5, kPhaseTol);
  // Trunk joints in phase; tail joints 180 deg from them; neck out of phase with the trunk.
  for (const char* j : {"trunk3", "trunk2", "trunk1", "trunk0"})
    EXPECT_NEAR(Lag(c, "trunk4_left", std::string(j) + "_left"), 0.0, kPhaseTol) << j;
  for (const char* j : {"tail7", "tail6", "tail5", "tail4", "tail3", "tail2", "tail1", "tail0"})
    EXPECT_NEAR(std::fabs(Lag(c, "trunk2_left", std::string(j) + "_left")), 0.5, kPhaseTol) << j;
  EXPECT_NEAR(std::fabs(Lag(c, "trunk4_left", "neck_left")), 0.5, kPhaseTol);
}

TEST(PrescribedGaits, WalkingPhaseRelations) {
  auto c = Make({{"gait", "walking"}});
  // Limb phases (cycle fractions of delay): LF 0, RF 0.5, LH 0.64, RH 0.14.
  EXPECT_NEAR(Lag(c, "lf_protractor", "rf_protractor"), 0.5, kPhaseTol);
  EXPECT_NEAR(Lag(c, "rf_protractor", "lh_protractor"), 0.14, kPhaseTol);
  EXPECT_NEAR(Lag(c, "lf_protractor", "rh_protractor"), 0.14, kPhaseTol);
  EXPECT_NEAR(Wrap(PeakPhase(c, "lh_protractor") - PeakPhase(c, "lf_protractor")), Wrap(0.64),
              kPhaseTol);
  // A travelling wave between the girdles: trunk4 .. trunk0 lag evenly to walk_hind_lag.
  const char* trunk[] = {"trunk4", "trunk3", "trunk2", "trunk1", "trunk0"};
  for (int i = 1; i < 5; ++i)
    EXPECT_NEAR(Lag(c, std::string(trunk[i - 1]) + "_left", std::string(trunk[i]) + "_left"),
                0.035, kPhaseTol)
        << trunk[i];
  EXPECT_NEAR(Lag(c, "trunk4_left", "trunk0_left"), 0.14, kPhaseTol);
  // The tail half a cycle from the hind trunk, the neck in phase with the tail.
  EXPECT_NEAR(std::fabs(Lag(c, "trunk0_left", "tail7_left")), 0.5, kPhaseTol);
  EXPECT_NEAR(Lag(c, "tail7_left", "neck_left"), 0.0, kPhaseTol);
  EXPECT_NEAR(Lag(c, "tail7_left", "tail0_left"), 0.0, kPhaseTol);
  // The hind-limb lag is a parameter.
  auto d = Make({{"gait", "walking"}, {"walk_hind_lag", "0.2"}});
  EXPECT_NEAR(Lag(d, "lf_protractor", "rh_protractor"), 0.2, kPhaseTol);
}

TEST(PrescribedGaits, SwimmingIsOneTravellingWave) {
  auto c = Make({{"gait", "swimming"}});
  // Constant lag between consecutive joints, head leading; neck -> tail0 sums to one cycle.
  double total = 0;
  for (size_t j = 1; j < sp::kNumAxial; ++j) {
    const double lag = Lag(c, std::string(sp::kAxialJoints[j - 1]) + "_left",
                           std::string(sp::kAxialJoints[j]) + "_left");
    EXPECT_NEAR(lag, 1.0 / 13.0, kPhaseTol) << sp::kAxialJoints[j];
    EXPECT_GT(lag, 0.0) << "the tail must lag (head leading)";
    total += lag;
  }
  EXPECT_NEAR(total, 1.0, 13 * kPhaseTol);
  // The right side half a cycle after the left everywhere.
  for (const char* j : sp::kAxialJoints)
    EXPECT_NEAR(std::fabs(Lag(c, std::string(j) + "_left", std::string(j) + "_right")), 0.5,
                kPhaseTol);
  // Limbs held back: retractors constant, protractors off.
  for (const char* l : sp::kLimbs)
    for (int i = 0; i < 100; ++i) {
      EXPECT_EQ(Act(c, std::string(l) + "_protractor", i * 0.005), 0.0);
      EXPECT_DOUBLE_EQ(Act(c, std::string(l) + "_retractor", i * 0.005), c.config().swim_retractor);
    }
}

TEST(PrescribedGaits, PhaseOverridesAndAxialOffset) {
  std::string phases = "[0";
  for (int i = 1; i < 14; ++i) phases += ", " + std::to_string(0.01 * i);
  phases += "]";
  auto c = Make({{"gait", "trotting"}, {"axial_phases", phases}, {"axial_phase_offset", "0.2"}});
  EXPECT_NEAR(Lag(c, "neck_left", "tail0_left"), 0.13, kPhaseTol);
  EXPECT_NEAR(Lag(c, "lf_protractor", "neck_left"), 0.2, kPhaseTol);
}

TEST(PrescribedGaits, AbductorLeadsProtractor) {
  for (const std::string gait : {"walking", "trotting"})
    for (const std::string lead : {"0.09", "0.05", "0.15"}) {
      auto c = Make({{"gait", gait}, {"abductor_lead", lead}});
      for (const char* l : sp::kLimbs)
        EXPECT_NEAR(Lag(c, std::string(l) + "_abductor", std::string(l) + "_protractor"),
                    std::stod(lead), kPhaseTol)
            << gait << " " << l << " lead " << lead;
    }
}

// ---------------------------------------------------------------- turning
TEST(PrescribedTurning, BendIncrementOnlyOnTurningSideTrunkInsideWindow) {
  for (const int dir : {1, -1}) {
    auto base = Make({{"gait", "walking"}});
    auto turn = Make({{"gait", "walking"}, {"turn_strategy", "bend"},
                      {"turn_direction", std::to_string(dir)}, {"bend_increment", "0.05"},
                      {"turn_start_s", "1.0"}, {"turn_duration_s", "3.0"}});
    const std::string side = dir > 0 ? "_left" : "_right";
    for (int i = 0; i <= 600; ++i) {
      const double t = i * 0.01 + 0.0003;
      std::vector<double> a, b;
      base.Evaluate(t, a);
      turn.Evaluate(t, b);
      const bool inside = t >= 1.0 && t < 4.0;
      EXPECT_EQ(turn.Turning(t), inside);
      for (size_t k = 0; k < a.size(); ++k) {
        const std::string m = MuscleNames()[k];
        const bool trunk = m.rfind("trunk", 0) == 0 && m.size() > side.size() &&
                           m.compare(m.size() - side.size(), side.size(), side) == 0;
        const double expect = inside && trunk ? std::min(1.0, a[k] + 0.05) : a[k];
        EXPECT_NEAR(b[k], expect, 1e-12) << m << " t=" << t;
      }
    }
    // Window edges: on at start, off at start + duration.
    EXPECT_TRUE(turn.Turning(1.0));
    EXPECT_FALSE(turn.Turning(4.0));
    EXPECT_FALSE(turn.Turning(0.999));
    EXPECT_TRUE(turn.Turning(3.999));
  }
}

TEST(PrescribedTurning, SwimmingBendsEveryAxialMuscleOfThatSide) {
  auto base = Make({{"gait", "swimming"}});
  auto turn = Make({{"gait", "swimming"}, {"turn_strategy", "bend"}, {"bend_increment", "0.1"}});
  std::vector<double> a, b;
  base.Evaluate(2.0123, a);
  turn.Evaluate(2.0123, b);
  for (const char* j : sp::kAxialJoints) {
    EXPECT_NEAR(b[Index(std::string(j) + "_left")], std::min(1.0, a[Index(std::string(j) + "_left")] + 0.1), 1e-12) << j;
    EXPECT_EQ(b[Index(std::string(j) + "_right")], a[Index(std::string(j) + "_right")]) << j;
  }
  // bend_joints = trunk restricts it on request.
  auto trunk = Make({{"gait", "swimming"}, {"turn_strategy", "bend"}, {"bend_increment", "0.1"},
                     {"bend_joints", "trunk"}});
  trunk.Evaluate(2.0123, b);
  EXPECT_EQ(b[Index("tail3_left")], a[Index("tail3_left")]);
  EXPECT_EQ(b[Index("neck_left")], a[Index("neck_left")]);
  EXPECT_NEAR(b[Index("trunk2_left")], a[Index("trunk2_left")] + 0.1, 1e-12);
}

TEST(PrescribedTurning, BendIsClampedToOne) {
  auto c = Make({{"gait", "trotting"}, {"axial_amplitude", "0.9"}, {"axial_offset", "0.5"},
                 {"turn_strategy", "bend"}, {"bend_increment", "1.0"}});
  for (int i = 0; i < 1000; ++i) {
    std::vector<double> a;
    c.Evaluate(1.0 + i * 0.001, a);
    for (double x : a) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
    EXPECT_EQ(a[Index("trunk2_left")], 1.0);
  }
}

TEST(PrescribedTurning, SidestepSwapsElbowEquationsWithAdvance) {
  for (const std::string gait : {"walking", "trotting"})
    for (const int dir : {1, -1}) {
      auto c = Make({{"gait", gait}, {"turn_strategy", "sidestep"},
                     {"turn_direction", std::to_string(dir)}, {"sidestep_amplitude", "0.4"}});
      const std::string in = dir > 0 ? "lf" : "rf", out = dir > 0 ? "rf" : "lf";
      const double t0 = 2.0;  // inside the window; PeakPhase scans one cycle from t0
      auto peak = [&](const std::string& m) { return PeakPhase(c, m, t0); };
      // Turning side: extensor on Eq. 2 (peaks in swing) 0.08 cycle before the protractor,
      // flexor on Eq. 3 (its complement).
      EXPECT_NEAR(Wrap(peak(in + "_protractor") - peak(in + "_extensor")), 0.08, kPhaseTol);
      // Other side: the reverse (flexor on Eq. 2 with the same advance).
      EXPECT_NEAR(Wrap(peak(out + "_protractor") - peak(out + "_flexor")), 0.08, kPhaseTol);
      for (int i = 0; i < 250; ++i) {
        const double t = t0 + i * 0.002;
        // The patterns ride on knee_tonic: each pair sums to A + 2 knee_tonic.
        const double k = c.config().knee_tonic;
        EXPECT_NEAR(Act(c, in + "_extensor", t) + Act(c, in + "_flexor", t), 0.4 + 2 * k, 1e-12);
        EXPECT_NEAR(Act(c, out + "_extensor", t) + Act(c, out + "_flexor", t), 0.4 + 2 * k, 1e-12);
        // The turning-side extensor is exactly Eq. 2 with lag (limb phase - 0.08).
        const double phi = sp::GaitLimbPhases(c.config().gait, c.config().walk_hind_lag)[dir > 0 ? 0 : 1];
        const double theta_in = 2 * kPi * (c.config().frequency_Hz * t - (phi - 0.08));
        EXPECT_NEAR(Act(c, in + "_extensor", t), k + sp::PatternEp(0.4, theta_in), 1e-9);
        EXPECT_NEAR(Act(c, in + "_flexor", t), k + sp::PatternEr(0.4, theta_in), 1e-9);
        // Knees stay tonic; no axial change.
        EXPECT_DOUBLE_EQ(Act(c, "lh_extensor", t), c.config().knee_tonic);
        EXPECT_DOUBLE_EQ(Act(c, "rh_flexor", t), c.config().knee_tonic);
      }
      // Outside the window all elbows are tonic.
      for (double t : {0.5, 0.9, 4.0, 4.7}) {
        EXPECT_DOUBLE_EQ(Act(c, "lf_extensor", t), c.config().knee_tonic);
        EXPECT_DOUBLE_EQ(Act(c, "rf_flexor", t), c.config().knee_tonic);
      }
    }
}

TEST(PrescribedTurning, BothCombinesBendAndSidestep) {
  auto both = Make({{"gait", "trotting"}, {"turn_strategy", "both"}, {"bend_increment", "0.03"}});
  auto bend = Make({{"gait", "trotting"}, {"turn_strategy", "bend"}, {"bend_increment", "0.03"}});
  auto step = Make({{"gait", "trotting"}, {"turn_strategy", "sidestep"}});
  std::vector<double> a, b, s;
  for (double t : {1.1, 2.345, 3.9}) {
    both.Evaluate(t, a);
    bend.Evaluate(t, b);
    step.Evaluate(t, s);
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string m = MuscleNames()[k];
      const bool elbow = m == "lf_extensor" || m == "lf_flexor" || m == "rf_extensor" || m == "rf_flexor";
      EXPECT_DOUBLE_EQ(a[k], elbow ? s[k] : b[k]) << m;
    }
  }
}

// ---------------------------------------------------------------- bounds, state, telemetry
TEST(PrescribedController, ActivationsWithinUnitIntervalForAllConfigs) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const char* gaits[] = {"walking", "trotting", "swimming"};
  const char* rect[] = {"half", "abs"};
  const char* turns[] = {"none", "bend", "sidestep", "both"};
  int configs = 0;
  for (const char* g : gaits)
    for (const char* r : rect)
      for (const char* tr : turns) {
        if (std::string(g) == "swimming" && (std::string(tr) == "sidestep" || std::string(tr) == "both"))
          continue;
        for (int trial = 0; trial < 6; ++trial) {
          std::vector<std::pair<std::string, std::string>> o = {
              {"gait", g}, {"rectify", r}, {"turn_strategy", tr}, {"turn_start_s", "0.2"},
              {"turn_duration_s", "0.5"}};
          // trial 0: everything at its maximum; 1: minimum; then random.
          for (const char* p : {"axial_amplitude", "tail_amplitude", "axial_offset", "protractor_amplitude",
                                "retractor_amplitude", "abductor_amplitude", "adductor_amplitude",
                                "protractor_offset", "retractor_offset", "abductor_offset",
                                "adductor_offset", "knee_tonic", "swim_retractor", "swim_limb_tonic",
                                "bend_increment", "sidestep_amplitude"}) {
            const double v = trial == 0 ? 1.0 : trial == 1 ? 0.0 : u(rng);
            o.push_back({p, std::to_string(v)});
          }
          o.push_back({"fore_amplitude_scale", trial == 0 ? "10" : std::to_string(3 * u(rng))});
          o.push_back({"hind_amplitude_scale", trial == 0 ? "10" : std::to_string(3 * u(rng))});
          o.push_back({"frequency_Hz", std::to_string(0.5 + 6 * u(rng))});
          o.push_back({"abductor_lead", std::to_string(0.5 * u(rng))});
          auto c = Make(o);
          ++configs;
          Sensors s;
          std::vector<double> a;
          for (int i = 0; i < 1500; ++i) {
            s.time_s = i * 1e-3;
            c.Step(s, a);
            ASSERT_EQ(a.size(), 52u);
            for (double x : a) {
              ASSERT_TRUE(std::isfinite(x));
              ASSERT_GE(x, 0.0);
              ASSERT_LE(x, 1.0);
            }
          }
        }
      }
  EXPECT_EQ(configs, 6 * (4 + 4 + 4 + 4 + 2 + 2));
}

TEST(PrescribedController, SaveRestoreAndTelemetry) {
  auto c = Make({{"gait", "trotting"}, {"frequency_Hz", "2.5"}, {"turn_strategy", "bend"}});
  Sensors s;
  std::vector<double> a;
  EXPECT_EQ(c.name(), "prescribed");
  s.time_s = 1.234;
  c.Step(s, a);
  auto tel = c.Telemetry();
  ASSERT_EQ(tel.size(), 3u);
  EXPECT_EQ(tel[0].first, "phase");
  EXPECT_NEAR(tel[0].second, std::fmod(2.5 * 1.234, 1.0), 1e-12);
  EXPECT_EQ(tel[1].first, "frequency_Hz");
  EXPECT_DOUBLE_EQ(tel[1].second, 2.5);
  EXPECT_EQ(tel[2].first, "turning");
  EXPECT_EQ(tel[2].second, 1.0);

  const std::vector<uint8_t> state = c.SaveState();
  EXPECT_EQ(state.size(), 16u);
  s.time_s = 4.5;  // outside the turn
  c.Step(s, a);
  EXPECT_EQ(c.Telemetry()[2].second, 0.0);
  c.RestoreState(state);
  EXPECT_NEAR(c.Telemetry()[0].second, std::fmod(2.5 * 1.234, 1.0), 1e-12);
  EXPECT_EQ(c.Telemetry()[2].second, 1.0);
  // Into a fresh instance: identical telemetry; activations depend only on the time.
  auto d = Make({{"gait", "trotting"}, {"frequency_Hz", "2.5"}, {"turn_strategy", "bend"}});
  d.RestoreState(state);
  EXPECT_EQ(d.Telemetry(), c.Telemetry());
  std::vector<double> x, y;
  s.time_s = 1.77;
  c.Step(s, x);
  d.Step(s, y);
  EXPECT_EQ(x, y);
  EXPECT_EQ(c.SaveState(), d.SaveState());
  // Reset returns to t = 0.
  d.Reset();
  EXPECT_EQ(d.Telemetry()[0].second, 0.0);
  // Malformed state.
  EXPECT_THROW(c.RestoreState({}), std::invalid_argument);
  EXPECT_THROW(c.RestoreState(std::vector<uint8_t>(16, 0)), std::invalid_argument);
  auto bad = state;
  bad.pop_back();
  EXPECT_THROW(c.RestoreState(bad), std::invalid_argument);
  // Phase telemetry is in [0, 1).
  for (int i = 0; i < 2000; ++i) {
    s.time_s = i * 0.0013;
    c.Step(s, a);
    const double ph = c.Telemetry()[0].second;
    EXPECT_GE(ph, 0.0);
    EXPECT_LT(ph, 1.0);
  }
  s.time_s = std::nan("");
  EXPECT_THROW(c.Step(s, a), std::invalid_argument);
}

// ---------------------------------------------------------------- tonic
TEST(Tonic, ConstantActivationPerKind) {
  sp::ParamStore p(salamander::tonic::kTonicParams);
  p.SetFromText("axial", "0.1");
  p.SetFromText("retractor", "0.3");
  salamander::tonic::TonicController c(MakeSetup(), p.Params());
  EXPECT_EQ(c.name(), "tonic");
  Sensors s;
  std::vector<double> a;
  for (double t : {0.0, 0.5, 3.0}) {
    s.time_s = t;
    c.Step(s, a);
    ASSERT_EQ(a.size(), 52u);
    for (size_t k = 0; k < a.size(); ++k) {
      const std::string m = MuscleNames()[k];
      double expect = 0.2;  // abductor, adductor, extensor, flexor defaults
      if (m.find("_left") != std::string::npos || m.find("_right") != std::string::npos) expect = 0.1;
      else if (m.find("protractor") != std::string::npos) expect = 0.0;
      else if (m.find("retractor") != std::string::npos) expect = 0.3;
      EXPECT_DOUBLE_EQ(a[k], expect) << m;
    }
  }
}

TEST(Tonic, DefaultsAndErrors) {
  sp::ParamStore p(salamander::tonic::kTonicParams);
  for (const char* k : {"axial", "protractor", "retractor"}) EXPECT_EQ(p.DeclOf(k).default_value, std::string("0.0"));
  for (const char* k : {"abductor", "adductor", "extensor", "flexor"})
    EXPECT_EQ(p.DeclOf(k).default_value, std::string("0.2"));
  for (const auto& d : salamander::tonic::kTonicParams) {
    EXPECT_EQ(d.type, SALAMANDER_PARAM_DOUBLE);
    EXPECT_EQ(std::string(d.unit), "1");
    EXPECT_EQ(d.min, 0.0);
    EXPECT_EQ(d.max, 1.0);
  }
  ControllerSetup s = MakeSetup();
  s.muscle_names.erase(std::find(s.muscle_names.begin(), s.muscle_names.end(), "rh_extensor"));
  try {
    salamander::tonic::TonicController c(s, p.Params());
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'rh_extensor'"), std::string::npos);
  }
  EXPECT_THROW(p.SetFromText("flexor", "1.2"), std::invalid_argument);
}

TEST(PrescribedController, OnsetGrowsTheGaitOutOfTheStancePosture) {
  auto plain = Make({{"gait", "trotting"}, {"axial_offset", "0.01"}});
  auto onset = Make({{"gait", "trotting"}, {"axial_offset", "0.01"}, {"onset_s", "0.8"}});
  std::vector<double> a, b;
  // t = 0: Eq. 2 muscles at their offset, Eq. 3 muscles at A + offset.
  onset.Evaluate(0.0, b);
  const auto& drives = onset.base_drives();
  for (size_t k = 0; k < b.size(); ++k) {
    const auto& d = drives[k];
    const double expect = d.offset + (d.eq == sp::Drive::Eq::kEr ? d.amplitude : 0.0);
    EXPECT_NEAR(b[k], expect, 1e-12) << MuscleNames()[k];
  }
  // Halfway the oscillating part is halved; from onset_s on the patterns are identical.
  for (double t : {0.1, 0.4, 0.55}) {
    plain.Evaluate(t, a);
    onset.Evaluate(t, b);
    const double w = t / 0.8;
    for (size_t k = 0; k < b.size(); ++k) {
      const auto& d = drives[k];
      if (d.eq == sp::Drive::Eq::kConst) {
        EXPECT_EQ(a[k], b[k]);
      } else if (d.eq == sp::Drive::Eq::kEp) {
        EXPECT_NEAR(b[k] - d.offset, w * (a[k] - d.offset), 1e-12) << MuscleNames()[k];
      } else {
        EXPECT_NEAR(d.amplitude + d.offset - b[k], w * (d.amplitude + d.offset - a[k]), 1e-12)
            << MuscleNames()[k];
      }
    }
  }
  for (double t : {0.8, 1.3, 4.2}) {
    plain.Evaluate(t, a);
    onset.Evaluate(t, b);
    EXPECT_EQ(a, b) << t;
  }
}

TEST(PrescribedTurning, TurnRampScalesBendAndSidestep) {
  const std::vector<std::pair<std::string, std::string>> common = {
      {"gait", "walking"}, {"turn_strategy", "both"}, {"bend_increment", "0.01"},
      {"sidestep_amplitude", "0.2"}, {"turn_start_s", "1.0"}, {"turn_duration_s", "3.0"}};
  auto step = Make(common);
  auto o = common;
  o.push_back({"turn_ramp_s", "0.5"});
  auto ramp = Make(o);
  auto base = Make({{"gait", "walking"}});
  const double k = base.config().knee_tonic;
  // (t, strength): rising over [1, 1.5), full, falling over (3.5, 4].
  for (auto [t, s] : std::vector<std::pair<double, double>>{
           {1.1, 0.2}, {1.25, 0.5}, {2.0, 1.0}, {3.6, 0.8}, {3.9, 0.2}}) {
    std::vector<double> a, b, c;
    base.Evaluate(t, a);
    ramp.Evaluate(t, b);
    step.Evaluate(t, c);
    EXPECT_NEAR(b[Index("trunk2_left")] - a[Index("trunk2_left")], 0.01 * s, 1e-12) << t;
    EXPECT_NEAR(c[Index("trunk2_left")] - a[Index("trunk2_left")], 0.01, 1e-12) << t;
    for (const char* m : {"lf_extensor", "lf_flexor", "rf_extensor", "rf_flexor"})
      EXPECT_NEAR(b[Index(m)] - k, s * (c[Index(m)] - k), 1e-12) << m << " " << t;
  }
}
