// Physics of the body (libsalamander/src/sim/simulation.cpp): numbers from the built Simbody
// system checked against values computed independently here from Table 1 / Table 2 of
// Harischandra, Cabelguen & Ekeberg (2010) and config/model/salamander.yaml, in SI units.
//
// Margins are printed (std::cout and RecordProperty) so that a regression shows how close it was.
// Simulated time of the whole file: about 9.5 s of model time.
#include "salamander/model.hpp"
#include "salamander/sample.hpp"
#include "salamander/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numeric>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

using salamander::Environment;
using salamander::LoadModelFile;
using salamander::ModelParams;
using salamander::MuscleParams;
using salamander::Sample;
using salamander::Simulation;
using salamander::SimulationSettings;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;
const std::string kModelPath = SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml";
const std::array<std::string, 4> kLimbs = {"lf", "rf", "lh", "rh"};

// Table 2 rows in SI, written out here (not read from the model): N mm -> 1e-3 N m,
// N mm ms -> 1e-6 N m s.
struct Row {
  double alpha, beta, gamma, delta;
};
constexpr Row kTrunkRow = {75.0e-3, 15.0e-3, 4.4e-3, 0.300e-6};
constexpr Row kProtractorRow = {15.0e-3, 2.0e-3, 2.4e-3, 0.700e-6};
constexpr Row kAbductorRow = {80.0e-3, 10.0e-3, 10.0e-3, 1.800e-6};
constexpr Row kExtensorRow = {80.0e-3, 12.0e-3, 12.2e-3, 2.000e-6};
constexpr Row kTail7Row = {6.5e-3, 12.0e-3, 4.0e-3, 0.288e-6};
constexpr Row kTail0Row = {3.0e-3, 5.0e-3, 1.5e-3, 0.036e-6};

// Eq. 1 of the paper (DESIGN 5): tau = alpha (Ea - Eb) - (beta (Ea + Eb) + gamma) dphi - delta dphidot.
double PairTorque(const Row& r, double ea, double eb, double dphi, double dphidot) {
  return r.alpha * (ea - eb) - (r.beta * (ea + eb) + r.gamma) * dphi - r.delta * dphidot;
}

const ModelParams& Model() {
  static const ModelParams model = LoadModelFile(kModelPath);
  return model;
}

SimulationSettings Settings(Environment env, bool perturb) {
  SimulationSettings s;
  s.environment = env;
  s.perturb = perturb;
  return s;
}

// A body floating in still water with gravity off: nothing touches anything.
std::unique_ptr<Simulation> Floating(const ModelParams& model) {
  auto sim = std::make_unique<Simulation>(model, Settings(Environment::kWater, false));
  sim->SetGravityEnabled(false);
  return sim;
}

void Margin(const std::string& key, double value) {
  std::cout << "[margin] " << key << " = " << value << "\n";
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

double Yaw(const salamander::SegmentPose& p) {
  const auto& q = p.quaternion;  // (w, x, y, z)
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

double Norm(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

size_t SegmentIndex(const Simulation& sim, const std::string& name) {
  const auto& names = sim.segment_names();
  return static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

std::string KneeName(const std::string& limb) { return limb + (limb[1] == 'f' ? "_elbow" : "_knee"); }

void SetTonicStance(Simulation& sim, double E, bool with_protractors) {
  for (const auto& l : kLimbs) {
    for (const char* m : {"abductor", "adductor", "extensor", "flexor"}) sim.SetActivation(l + "_" + m, E);
    if (with_protractors)
      for (const char* m : {"protractor", "retractor"}) sim.SetActivation(l + "_" + m, E);
  }
}

// ---------------------------------------------------------------------------------------------
// 1. Facts of the built system.

TEST(BodyFacts, MassLengthsDofsMusclesJoints) {
  Simulation sim(Model(), Settings(Environment::kGround, false));
  // Table 1: 33.54 g of axial segments + 2 x (0.70 + 0.60 + 0.55 + 0.45) g of legs.
  EXPECT_NEAR(sim.total_mass_kg(), 38.14e-3, 38.14e-3 * 1e-9);
  Margin("mass_error_relative", std::abs(sim.total_mass_kg() / 38.14e-3 - 1));
  EXPECT_NEAR(sim.body_length_m(), 0.216, 1e-12);        // 11 + 10 + 13 x 15 mm
  EXPECT_NEAR(sim.snout_vent_length_m(), 0.096, 1e-12);  // head + neck + trunk
  EXPECT_EQ(sim.num_dofs(), 33);                         // 6 free + 27 joints
  EXPECT_EQ(sim.num_muscles(), 52u);
  const std::vector<std::string> joints = {
      "neck",  "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7",
      "tail6", "tail5",  "tail4",  "tail3",  "tail2",  "tail1",  "tail0",
      "tail_pitch",
      "lf_protraction", "lf_abduction", "lf_elbow",
      "rf_protraction", "rf_abduction", "rf_elbow",
      "lh_protraction", "lh_abduction", "lh_knee",
      "rh_protraction", "rh_abduction", "rh_knee"};
  EXPECT_EQ(sim.joint_names(), joints);
  EXPECT_EQ(sim.joint_names().size(), 27u);
  std::vector<std::string> muscles;
  for (size_t i = 0; i < 14; ++i) {
    muscles.push_back(joints[i] + "_left");
    muscles.push_back(joints[i] + "_right");
  }
  for (const auto& l : kLimbs)
    for (const char* m : {"protractor", "retractor", "abductor", "adductor", "extensor", "flexor"})
      muscles.push_back(l + "_" + m);
  EXPECT_EQ(sim.muscle_names(), muscles);
  EXPECT_EQ(sim.segment_names().size(), 23u);
  Sample s = sim.CurrentSample();
  EXPECT_EQ(s.segments.size(), 23u);
  EXPECT_EQ(s.joint_angle_rad.size(), 27u);
  // Ranges of the limited joints (radians), from the model file's degrees.
  for (const auto& l : kLimbs) {
    auto p = sim.JointRange(l + "_protraction");
    EXPECT_NEAR(p[0], -55 * kDeg, 1e-12);
    EXPECT_NEAR(p[1], 55 * kDeg, 1e-12);
    auto a = sim.JointRange(l + "_abduction");
    EXPECT_NEAR(a[0], -30 * kDeg, 1e-12);
    EXPECT_NEAR(a[1], 45 * kDeg, 1e-12);
    auto k = sim.JointRange(KneeName(l));
    EXPECT_NEAR(k[0], 80 * kDeg, 1e-12);
    EXPECT_NEAR(k[1], 125 * kDeg, 1e-12);
    EXPECT_NEAR(sim.JointRestAngle(KneeName(l)), 106 * kDeg, 1e-12);
  }
  auto tp = sim.JointRange("tail_pitch");
  EXPECT_NEAR(tp[0], 5 * kDeg, 1e-12);
  EXPECT_NEAR(tp[1], 10 * kDeg, 1e-12);
  EXPECT_TRUE(std::isinf(sim.JointRange("trunk2")[1]));
  // Yaw inertia of an elliptic cylinder about its centre: m (L^2/12 + (w/2)^2/4).
  const double m = 5.53e-3, L = 15e-3, a = 27.2e-3 / 2;
  EXPECT_NEAR(sim.SegmentYawInertia("trunk2"), m * (L * L / 12 + a * a / 4), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// 2. The pair torque, Table 2 values in, N m out.

TEST(MuscleTorque, Table2FormulaInSI) {
  auto sim = Floating(Model());
  struct Case {
    std::string joint, agonist, antagonist;
    Row row;
    double ea, eb, dphi, rate;
  };
  const std::vector<Case> cases = {
      {"trunk2", "trunk2_left", "trunk2_right", kTrunkRow, 0.6, 0.2, 0.10, 0.5},
      {"neck", "neck_left", "neck_right", kTrunkRow, 0.0, 0.9, -0.05, -1.0},
      {"tail7", "tail7_left", "tail7_right", kTail7Row, 0.3, 0.7, 0.08, 2.0},
      {"tail0", "tail0_left", "tail0_right", kTail0Row, 1.0, 0.0, -0.2, 0.3},
      {"lf_protraction", "lf_protractor", "lf_retractor", kProtractorRow, 0.5, 0.1, 0.3, -0.7},
      {"rh_abduction", "rh_abductor", "rh_adductor", kAbductorRow, 0.2, 0.8, -0.2, 1.5},
      {"lh_knee", "lh_extensor", "lh_flexor", kExtensorRow, 0.7, 0.1, 0.15, 0.9},
      {"rf_elbow", "rf_extensor", "rf_flexor", kExtensorRow, 0.0, 0.4, -0.25, -2.0},
  };
  for (const Case& c : cases) {
    sim->SetJointAngle(c.joint, sim->JointRestAngle(c.joint) + c.dphi);
    sim->SetJointRate(c.joint, c.rate);
    sim->SetActivation(c.agonist, c.ea);
    sim->SetActivation(c.antagonist, c.eb);
  }
  const std::vector<double> tau = sim->MuscleTorques();
  ASSERT_EQ(tau.size(), 27u);
  double worst = 0;
  for (const Case& c : cases) {
    const double expected = PairTorque(c.row, c.ea, c.eb, c.dphi, c.rate);
    const double got = tau[sim->JointIndex(c.joint)];
    EXPECT_NEAR(got, expected, 1e-12 + 1e-9 * std::abs(expected)) << c.joint;
    worst = std::max(worst, std::abs(got - expected));
  }
  Margin("pair_torque_worst_abs_error_Nm", worst);
  // Untouched joints at rest without activation feel nothing.
  EXPECT_EQ(tau[sim->JointIndex("trunk0")], 0.0);
  EXPECT_EQ(tau[sim->JointIndex("lh_protraction")], 0.0);
}

TEST(MuscleTorque, TrunkPassiveStiffnessAndRestoringSigns) {
  auto sim = Floating(Model());
  const size_t j = sim->JointIndex("trunk2");
  const double h = 1e-3;
  sim->SetJointAngle("trunk2", h);
  const double tp = sim->MuscleTorques()[j];
  sim->SetJointAngle("trunk2", -h);
  const double tm = sim->MuscleTorques()[j];
  const double stiffness = -(tp - tm) / (2 * h);
  EXPECT_NEAR(stiffness, 4.4e-3, 4.4e-3 * 1e-9);  // gamma = 4.4 N mm/rad
  Margin("trunk_stiffness_N_m_per_rad", stiffness);
  // Restoring: the torque opposes the displacement...
  EXPECT_LT(tp, 0);
  EXPECT_GT(tm, 0);
  // ...and the rate (delta = 0.3 N mm ms = 3e-7 N m s).
  sim->SetJointAngle("trunk2", 0);
  sim->SetJointRate("trunk2", 2.0);
  EXPECT_NEAR(sim->MuscleTorques()[j], -0.3e-6 * 2.0, 1e-15);
  sim->SetJointRate("trunk2", -2.0);
  EXPECT_NEAR(sim->MuscleTorques()[j], 0.3e-6 * 2.0, 1e-15);
  // Co-contraction stiffens: at Ea = Eb = 1 the stiffness is 2 beta + gamma.
  sim->SetJointRate("trunk2", 0);
  sim->SetActivation("trunk2_left", 1);
  sim->SetActivation("trunk2_right", 1);
  sim->SetJointAngle("trunk2", h);
  EXPECT_NEAR(sim->MuscleTorques()[j], -(2 * 15e-3 + 4.4e-3) * h, 1e-15);
}

TEST(MuscleTorque, LeftMuscleBendsLeft) {
  // A small activation: one side alone at E has its equilibrium at alpha E / (beta E + gamma),
  // 0.32 rad at E = 0.02 (at E = 0.5 it would be 3.1 rad: Table 2's alpha is large).
  const double E = 0.02;
  auto sim = Floating(Model());
  sim->SetActivation("trunk2_left", E);
  const double tau = sim->MuscleTorques()[sim->JointIndex("trunk2")];
  EXPECT_NEAR(tau, 75e-3 * E, 1e-12);
  EXPECT_GT(tau, 0);
  double lowest = 1e9;
  for (int i = 0; i < 20; ++i) {  // 20 ms
    sim->Step();
    lowest = std::min(lowest, sim->JointAngle("trunk2"));
  }
  const double angle = sim->JointAngle("trunk2");
  Margin("trunk2_angle_after_20ms_left_deg", angle / kDeg);
  EXPECT_GT(lowest, 0);
  EXPECT_GT(angle, 0);
  // Bends left: the rostral segment (trunk3) has turned left (counter-clockwise from above)
  // of the caudal one (trunk2) by the joint angle (to 1e-4 rad: the limbs' swing rolls the body a
  // little, so the segments are not exactly level).
  Sample s = sim->CurrentSample();
  const double turn = Yaw(s.segments[SegmentIndex(*sim, "trunk3")]) - Yaw(s.segments[SegmentIndex(*sim, "trunk2")]);
  EXPECT_NEAR(turn, angle, 1e-4);
  // The passive terms then oppose the displacement and the motion: with the muscle off the
  // torque is -gamma dphi - delta dphidot.
  sim->SetActivation("trunk2_left", 0);
  const double rate = sim->JointRate("trunk2");
  EXPECT_NEAR(sim->MuscleTorques()[sim->JointIndex("trunk2")], -4.4e-3 * angle - 0.3e-6 * rate, 1e-12);
  EXPECT_LT(sim->MuscleTorques()[sim->JointIndex("trunk2")], 0);
  // And the right muscle bends right.
  auto other = Floating(Model());
  other->SetActivation("trunk2_right", E);
  for (int i = 0; i < 20; ++i) other->Step();
  EXPECT_LT(other->JointAngle("trunk2"), 0);
}

// Every joint kind's sign convention, from the geometry of the built body.
TEST(MuscleTorque, JointSignConventions) {
  auto sim = Floating(Model());
  const double d = 0.1;
  const std::vector<std::string> axial = {"head", "neck", "trunk4", "trunk3", "trunk2", "trunk1", "trunk0",
                                          "tail7", "tail6", "tail5", "tail4", "tail3", "tail2", "tail1", "tail0"};
  // Axial joint X lies between segment X and the segment rostral of it; positive = bends left
  // = the rostral segment turns left of the caudal one.
  for (size_t i = 1; i < axial.size(); ++i) {
    const std::string joint = i == 1 ? "neck" : axial[i];
    sim->SetJointAngle(joint, d);
    Sample s = sim->CurrentSample();
    const double turn = std::remainder(
        Yaw(s.segments[SegmentIndex(*sim, axial[i - 1])]) - Yaw(s.segments[SegmentIndex(*sim, axial[i])]), 2 * kPi);
    // Caudal of tail7 the joint axes are tilted by the tail pitch p: a turn d about a tilted
    // axis shows from above as atan(tan d / cos p).
    const double pitch = i > 7 ? sim->JointAngle("tail_pitch") : 0.0;
    EXPECT_NEAR(turn, std::atan(std::tan(d) / std::cos(pitch)), 1e-9) << joint;
    sim->SetJointAngle(joint, 0);
  }
  // Tail pitch positive = the tail slants down: the tip goes down when it grows.
  {
    const size_t tip = SegmentIndex(*sim, "tail0");
    const double rest = sim->JointAngle("tail_pitch");
    const double z0 = sim->CurrentSample().segments[tip].position_m[2];
    sim->SetJointAngle("tail_pitch", rest + 0.05);
    EXPECT_LT(sim->CurrentSample().segments[tip].position_m[2], z0 - 1e-3);
    sim->SetJointAngle("tail_pitch", rest);
  }
  for (int l = 0; l < 4; ++l) {
    const std::string limb = kLimbs[static_cast<size_t>(l)];
    const size_t thigh = SegmentIndex(*sim, limb + "_thigh");
    Sample s0 = sim->CurrentSample();
    const auto foot0 = s0.foot_position_m[static_cast<size_t>(l)];
    // Protraction positive = the foot moves forward (+x).
    sim->SetJointAngle(limb + "_protraction", d);
    EXPECT_GT(sim->CurrentSample().foot_position_m[static_cast<size_t>(l)][0], foot0[0] + 1e-3) << limb;
    sim->SetJointAngle(limb + "_protraction", 0);
    // Abduction positive = the foot moves up (+z).
    sim->SetJointAngle(limb + "_abduction", d);
    EXPECT_GT(sim->CurrentSample().foot_position_m[static_cast<size_t>(l)][2], foot0[2] + 1e-3) << limb;
    sim->SetJointAngle(limb + "_abduction", 0);
    // Knee/elbow = angle between thigh and shank: larger = straighter = the foot farther from the hip.
    const std::string knee = KneeName(limb);
    const double rest = sim->JointRestAngle(knee);
    auto dist = [&](const Sample& s) {
      const auto& f = s.foot_position_m[static_cast<size_t>(l)];
      const auto& h = s.segments[thigh].position_m;
      return std::sqrt(std::pow(f[0] - h[0], 2) + std::pow(f[1] - h[1], 2) + std::pow(f[2] - h[2], 2));
    };
    const double d0 = dist(s0);
    sim->SetJointAngle(knee, rest + d);
    EXPECT_GT(dist(sim->CurrentSample()), d0 + 1e-4) << knee;
    // At pi (straight) the foot is thigh + shank away from the hip.
    sim->SetJointAngle(knee, kPi);
    const double reach = (l < 2 ? 13.0 + 12.0 : 14.0 + 12.0) * 1e-3;
    EXPECT_NEAR(dist(sim->CurrentSample()), reach, 1e-9) << knee;
    sim->SetJointAngle(knee, rest);
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Passive decay of a trunk joint: the damping ratio checks delta's units.
//
// Isolation. The trunk2 joint (between trunk3 and the root trunk2) couples two chains of bodies,
// and the five other trunk-row joints (neck .. trunk0) share its Table 2 row, so in the full body a
// released joint rings in several modes at once (peaks of the joint angle beat; no single log
// decrement). The test therefore keeps the two segments on either side of the joint and the trunk
// row untouched and makes the rest of the body light: every other segment and leg mass x 1e-3,
// with the tail rows, the limb rows and the tail-pitch spring scaled by the same 1e-3 so that their
// own modes keep their real frequencies while their inertial coupling to the tested joint drops a
// thousandfold. Gravity off, in water with drag 0, E = 0.
//
// The joint is then one mode of stiffness gamma and effective inertia I_eff; with
// omega_n = sqrt(gamma / I_eff) measured from the period, zeta_expected = delta / (2 sqrt(gamma I_eff))
// = delta omega_n / (2 gamma). I_eff is also estimated from SegmentYawInertia: two free rigid
// bodies (central yaw inertia I1, I2; masses m1, m2; centres d1, d2 from the pin) joined by a pin
// have, for the relative angle, I = [I1 I2 + mu (I1 d2^2 + I2 d1^2)] / [I1 + I2 + mu (d1 + d2)^2]
// with mu = m1 m2 / (m1 + m2) (linear and angular momentum conserved).
TEST(PassiveDecay, TrunkJointDampingRatio) {
  ModelParams model = Model();
  model.drag_across = 0;
  model.drag_along = 0;
  const double s = 1e-3;
  for (auto& seg : model.segments)
    if (seg.name != "trunk3" && seg.name != "trunk2") seg.mass_kg *= s;
  for (auto* part : {&model.fore.thigh, &model.fore.shank, &model.hind.thigh, &model.hind.shank})
    part->mass_kg *= s;
  auto scale_row = [s](MuscleParams& m) {
    m.alpha *= s;
    m.beta *= s;
    m.gamma *= s;
    m.delta *= s;
  };
  for (auto& row : model.tail) scale_row(row);
  scale_row(model.protractor_retractor);
  scale_row(model.abductor_adductor);
  scale_row(model.extensor_flexor);
  model.tail_pitch_stiffness *= s;
  model.tail_pitch_damping *= s;

  auto sim = Floating(model);
  sim->SetJointAngle("trunk2", 10 * kDeg);
  std::vector<double> t, a;
  t.push_back(0);
  a.push_back(sim->JointAngle("trunk2"));
  for (int k = 0; k < 1000; ++k) {  // 1 s
    sim->Step();
    t.push_back(sim->time_s());
    a.push_back(sim->JointAngle("trunk2"));
  }
  // Positive peaks, refined by a parabola through the three samples around each.
  std::vector<double> pt, pa;
  for (size_t i = 1; i + 1 < a.size(); ++i) {
    if (!(a[i] > a[i - 1] && a[i] >= a[i + 1] && a[i] > 0)) continue;
    const double y0 = a[i - 1], y1 = a[i], y2 = a[i + 1], den = y0 - 2 * y1 + y2;
    const double off = den != 0 ? 0.5 * (y0 - y2) / den : 0;
    pt.push_back(t[i] + off * (t[i + 1] - t[i]));
    pa.push_back(y1 - 0.25 * (y0 - y2) * off);
  }
  ASSERT_GE(pt.size(), 10u) << "expected a lightly damped oscillation";
  // Log decrement: least-squares slope of ln(peak) against the peak number.
  const size_t n = pa.size();
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) {
    mx += static_cast<double>(k) / static_cast<double>(n);
    my += std::log(pa[k]) / static_cast<double>(n);
  }
  double sxy = 0, sxx = 0;
  for (size_t k = 0; k < n; ++k) {
    sxy += (static_cast<double>(k) - mx) * (std::log(pa[k]) - my);
    sxx += (static_cast<double>(k) - mx) * (static_cast<double>(k) - mx);
  }
  const double decrement = -sxy / sxx;
  const double zeta = decrement / std::sqrt(4 * kPi * kPi + decrement * decrement);
  const double period = (pt.back() - pt.front()) / static_cast<double>(n - 1);
  const double omega_n = 2 * kPi / period / std::sqrt(1 - zeta * zeta);
  const double gamma = 4.4e-3, delta = 0.3e-6;  // Table 2 trunk row, SI
  const double zeta_expected = delta * omega_n / (2 * gamma);
  const double I_eff = gamma / (omega_n * omega_n);

  const double I1 = sim->SegmentYawInertia("trunk3"), I2 = sim->SegmentYawInertia("trunk2");
  const double m1 = 5.07e-3, m2 = 5.53e-3, d1 = 7.5e-3, d2 = 7.5e-3, mu = m1 * m2 / (m1 + m2);
  const double I_est = (I1 * I2 + mu * (I1 * d2 * d2 + I2 * d1 * d1)) / (I1 + I2 + mu * (d1 + d2) * (d1 + d2));
  const double omega_est = std::sqrt(gamma / I_est);

  std::cout << "peaks " << n << ", period " << period * 1e3 << " ms, omega_n " << omega_n
            << " rad/s (two-body estimate " << omega_est << "), I_eff " << I_eff << " kg m^2 (estimate "
            << I_est << "), zeta " << zeta << " vs delta omega_n / (2 gamma) = " << zeta_expected << "\n";
  Margin("decay_zeta_ratio", zeta / zeta_expected);
  Margin("decay_omega_ratio", omega_n / omega_est);
  EXPECT_NEAR(zeta / zeta_expected, 1.0, 0.2);
  EXPECT_GT(omega_n / omega_est, 0.5);
  EXPECT_LT(omega_n / omega_est, 2.0);
  // Period consistency: successive peaks are one period apart.
  for (size_t k = 1; k < n; ++k) EXPECT_NEAR(pt[k] - pt[k - 1], period, 0.05 * period);
}

// ---------------------------------------------------------------------------------------------
// 4. Standing on four feet.

TEST(Standing, RestsOnFourFeet) {
  Simulation sim(Model(), Settings(Environment::kGround, true));  // seed 0 perturbation
  EXPECT_TRUE(sim.ContactsTouching().empty()) << "released above the ground";
  SetTonicStance(sim, 0.2, false);
  sim.RunUntil(2.0);
  Sample s = sim.CurrentSample();
  // Belly clearance from each segment's geometry: head, neck and the five trunk segments.
  const std::vector<double> low = sim.SegmentLowestZ();
  ASSERT_EQ(low.size(), 15u);
  const double clearance = *std::min_element(low.begin(), low.begin() + 7);
  Margin("standing_belly_clearance_mm", clearance * 1e3);
  EXPECT_GT(clearance, 0);
  EXPECT_NEAR(s.lowest_body_z_m, clearance, 1e-12);
  // Only the feet and the tail touch; all four feet do.
  const std::vector<std::string> touching = sim.ContactsTouching();
  std::string list;
  for (const auto& c : touching) list += c + " ";
  std::cout << "touching: " << list << "\n";
  for (const auto& l : kLimbs)
    EXPECT_NE(std::find(touching.begin(), touching.end(), l + "_foot"), touching.end()) << l << " foot up";
  for (const auto& c : touching) {
    const bool foot = c.size() == 7 && c.substr(2) == "_foot";
    EXPECT_TRUE(foot || c.rfind("tail", 0) == 0) << c;
  }
  for (int l = 0; l < 4; ++l) EXPECT_TRUE(s.foot_down[static_cast<size_t>(l)]) << kLimbs[static_cast<size_t>(l)];
  // At rest.
  const double v = Norm(s.com_velocity_m_s);
  Margin("standing_com_speed_mm_s", v * 1e3);
  EXPECT_LT(v, 1e-3);
  // Every joint within its range (the stops are springs: a small tolerance).
  const double tol = 0.5 * kDeg;
  double worst = -1e9;
  for (size_t i = 0; i < sim.joint_names().size(); ++i) {
    const auto r = sim.JointRange(sim.joint_names()[i]);
    const double a = s.joint_angle_rad[i];
    EXPECT_GE(a, r[0] - tol) << sim.joint_names()[i];
    EXPECT_LE(a, r[1] + tol) << sim.joint_names()[i];
    if (std::isfinite(r[0])) worst = std::max({worst, r[0] - a, a - r[1]});
  }
  Margin("standing_worst_range_excess_deg", worst / kDeg);
  double feet = 0;
  for (double f : s.foot_force_N) feet += f;
  const double W = sim.total_mass_kg() * kG;
  std::cout << "feet carry " << 100 * feet / W << "% of the weight (lf " << s.foot_force_N[0] << ", rf "
            << s.foot_force_N[1] << ", lh " << s.foot_force_N[2] << ", rh " << s.foot_force_N[3] << " N)\n";
  EXPECT_GT(feet, 0.5 * W);
  EXPECT_LT(feet, 1.05 * W);
}

TEST(Standing, PushedOverItFallsAndSaysSo) {
  // A body lifted on its left side and pushed to the right rolls over. A trunk tilted past 90
  // degrees is a fall (DESIGN 16), not a numerical fault: Step() does not throw, fall() names
  // the segment and its tilt, and the first fall is kept while stepping goes on.
  Simulation sim(Model(), Settings(Environment::kGround, true));
  SetTonicStance(sim, 0.2, false);
  sim.RunUntil(0.5);
  EXPECT_EQ(sim.fall(), "");
  const double W = sim.total_mass_kg() * kG;
  for (const char* thigh : {"lf_thigh", "lh_thigh"}) sim.SetExternalForce(thigh, {0, -0.5 * W, 1.5 * W});
  double t_fall = -1;
  for (int k = 0; k < 2000 && t_fall < 0; ++k) {
    ASSERT_NO_THROW(sim.Step());
    if (!sim.fall().empty()) t_fall = sim.time_s();
  }
  std::cout << "fall: " << sim.fall() << "\n";
  ASSERT_GT(t_fall, 0) << "the body did not fall within 2 s of the push";
  EXPECT_TRUE(std::regex_search(sim.fall(), std::regex("^t=[0-9.]+ s: segment trunk[0-4] tilted (9[0-9]|1[0-7][0-9])\\.[0-9] "
                                                       "deg from upright \\(past 90 deg\\): the animal fell$")))
      << sim.fall();
  const std::string first = sim.fall();
  for (int k = 0; k < 20; ++k) sim.Step();
  EXPECT_EQ(sim.fall(), first);
}

// ---------------------------------------------------------------------------------------------
// 5. Joint stops: full activation toward a stop for 1 s, from the rest posture, body floating.
// The hold (the second half of the second) must stay within the range + 2 deg. The impact
// overshoot in the first half is printed, not asserted: the stop is a lightly damped spring.

void HoldAgainstStops(bool toward_max) {
  auto sim = std::make_unique<Simulation>(Model(), Settings(Environment::kWater, false));
  sim->SetGravityEnabled(false);
  struct Driven {
    std::string joint, agonist, antagonist;
  };
  std::vector<Driven> driven;
  for (const auto& l : kLimbs) {
    driven.push_back({l + "_protraction", l + "_protractor", l + "_retractor"});
    driven.push_back({l + "_abduction", l + "_abductor", l + "_adductor"});
    driven.push_back({KneeName(l), l + "_extensor", l + "_flexor"});
  }
  for (const auto& d : driven) {
    sim->SetActivation(toward_max ? d.agonist : d.antagonist, 1.0);
    sim->SetActivation(toward_max ? d.antagonist : d.agonist, 0.0);
  }
  std::map<std::string, double> peak, hold;
  for (int k = 1; k <= 1000; ++k) {
    sim->Step();
    for (const auto& d : driven) {
      const auto r = sim->JointRange(d.joint);
      const double a = sim->JointAngle(d.joint);
      const double beyond = toward_max ? a - r[1] : r[0] - a;
      peak[d.joint] = std::max(peak.count(d.joint) ? peak[d.joint] : -1e9, beyond);
      if (k > 500) hold[d.joint] = std::max(hold.count(d.joint) ? hold[d.joint] : -1e9, beyond);
    }
  }
  const std::string dir = toward_max ? "max" : "min";
  for (const auto& d : driven) {
    std::cout << d.joint << " toward " << dir << ": held " << hold[d.joint] / kDeg << " deg beyond the stop"
              << " (impact peak " << peak[d.joint] / kDeg << " deg)\n";
    Margin("stop_" + dir + "_" + d.joint + "_margin_deg", 2.0 - hold[d.joint] / kDeg);
    EXPECT_LE(hold[d.joint], 2.0 * kDeg) << d.joint << " held " << hold[d.joint] / kDeg
                                          << " deg beyond its " << dir << " stop";
    EXPECT_GT(hold[d.joint], -0.5 * kDeg) << d.joint << " did not reach its stop";
  }
}

TEST(JointStops, FullActivationTowardMaximum) { HoldAgainstStops(true); }
TEST(JointStops, FullActivationTowardMinimum) { HoldAgainstStops(false); }

// ---------------------------------------------------------------------------------------------
// 6. Friction. The animal stands 0.5 s (all 24 limb muscles co-activated at E = 1: braced; at the
// 0.2 stance of test 4 a push of twice the friction limit on trunk2 folds the forelimbs and the
// head hits the ground within 50 ms), then is pushed forward on trunk2.
//
// Normal-force accounting: the feet's normal forces are measured (Sample::foot_force_N); the tail's
// share is the rest of the weight (W - feet; + m a_z while sliding). The friction limit is then
// mu_eff W = mu_foot N_feet + mu_tail N_tail.

struct Stance {
  std::string state;  // SaveState() after settling
  double W = 0, m = 0, feet_N = 0, limit_N = 0;
};

const Stance& Settled() {
  static const Stance stance = [] {
    Stance st;
    Simulation sim(Model(), Settings(Environment::kGround, true));
    SetTonicStance(sim, 1.0, true);
    sim.RunUntil(0.5);
    st.state = sim.SaveState();
    st.m = sim.total_mass_kg();
    st.W = st.m * kG;
    const Sample s = sim.CurrentSample();
    for (double f : s.foot_force_N) st.feet_N += f;
    st.limit_N = Model().foot_friction * st.feet_N + Model().tail_friction * (st.W - st.feet_N);
    std::cout << "settled: feet carry " << 100 * st.feet_N / st.W << "% of W = " << st.W
              << " N; friction limit mu_eff W = " << st.limit_N << " N (mu_eff " << st.limit_N / st.W << ")\n";
    return st;
  }();
  return stance;
}

// Creep speed (m/s) of the COM under a horizontal push F on trunk2, ramped over 0.3 s (a step
// rocks the body on its compliant legs), averaged over the last 0.5 s of `push_s`.
double CreepSpeed(const ModelParams& model, double F, double push_s) {
  const double transition_velocity = model.transition_velocity;
  Simulation sim(model, Settings(Environment::kGround, true));
  sim.RestoreState(Settled().state);
  const int ticks = static_cast<int>(std::lround(push_s / sim.control_step_s()));
  const int window = static_cast<int>(std::lround(0.5 / sim.control_step_s()));
  double x0 = 0, t0 = 0, x_mid = 0, t_mid = 0;
  for (int k = 1; k <= ticks; ++k) {
    const double ramp = std::min(1.0, k * sim.control_step_s() / 0.3);
    if (k * sim.control_step_s() < 0.3 + 1.5 * sim.control_step_s())
      sim.SetExternalForce("trunk2", {F * ramp, 0, 0});
    sim.Step();
    if (k == ticks - window || k == ticks - window / 2) {
      const Sample s = sim.CurrentSample();
      (k == ticks - window ? x0 : x_mid) = s.com_m[0];
      (k == ticks - window ? t0 : t_mid) = s.time_s;
    }
  }
  const Sample s = sim.CurrentSample();
  const double v = (s.com_m[0] - x0) / (s.time_s - t0);
  std::cout << "v_t " << transition_velocity * 1e3 << " mm/s: creep " << v * 1e3 << " mm/s (halves "
            << (x_mid - x0) / (t_mid - t0) * 1e3 << ", " << (s.com_m[0] - x_mid) / (s.time_s - t_mid) * 1e3
            << ")\n";
  return v;
}

double CreepSpeed(double transition_velocity, double F, double push_s) {
  ModelParams model = Model();
  model.transition_velocity = transition_velocity;
  return CreepSpeed(model, F, push_s);
}

// The elastic friction option (ground.friction_model: elastic): a spring-damper to a ground
// anchor per contact, capped at mu F_n; the anchor slides when the cap is reached.
ModelParams ElasticModel() {
  ModelParams m = Model();
  m.friction_model = "elastic";
  m.friction_stiffness = 300;
  m.friction_damping = 0.3;
  return m;
}

TEST(Friction, ElasticHoldsBelowTheLimitWithoutCreep) {
  const Stance& st = Settled();
  const double F = 0.3 * st.limit_N;
  const double regularised_bound = Model().transition_velocity * F / st.limit_N;
  const double v = CreepSpeed(ElasticModel(), F, 1.5);
  Margin("elastic_creep_over_regularised_bound", v / regularised_bound);
  // The springs take the load within a few mm of travel, then the body stands still.
  EXPECT_LT(std::abs(v), 0.02 * regularised_bound);
}

TEST(Friction, ElasticSlidesAboveTheLimitAtTheCoulombRate) {
  const Stance& st = Settled();
  const double F = 2.0 * st.limit_N;
  Simulation sim(ElasticModel(), Settings(Environment::kGround, true));
  sim.RestoreState(st.state);
  sim.SetExternalForce("trunk2", {F, 0, 0});
  for (int k = 0; k < 50; ++k) sim.Step();
  const Sample a = sim.CurrentSample();
  double feet_sum = 0;
  const int n = 200;
  for (int k = 0; k < n; ++k) {
    sim.Step();
    for (double f : sim.CurrentSample().foot_force_N) feet_sum += f;
  }
  const Sample b = sim.CurrentSample();
  const double dt = b.time_s - a.time_s;
  const double acc = (b.com_velocity_m_s[0] - a.com_velocity_m_s[0]) / dt;
  const double az = (b.com_velocity_m_s[2] - a.com_velocity_m_s[2]) / dt;
  const double feet = feet_sum / n, total = st.m * (kG + az);
  const double friction = Model().foot_friction * feet + Model().tail_friction * (total - feet);
  const double expected = (F - friction) / st.m;
  std::cout << "elastic: F " << F << " N; a " << acc << " m/s^2; (F - friction)/m " << expected << "\n";
  Margin("elastic_sliding_accel_ratio", acc / expected);
  EXPECT_NEAR(acc / expected, 1.0, 0.10);
}

TEST(Friction, ElasticAnchorsAreSavedAndRestoredBitIdentically) {
  Simulation a(ElasticModel(), Settings(Environment::kGround, true));
  a.RestoreState(Settled().state);
  a.SetExternalForce("trunk2", {0.5 * Settled().limit_N, 0, 0});
  a.RunUntil(a.time_s() + 0.1);
  const std::string mid = a.SaveState();
  EXPECT_NE(mid.find("anchors 68"), std::string::npos);  // (x, y) per contact: 4 feet, 2 per axial segment
  a.RunUntil(a.time_s() + 0.1);
  Simulation b(ElasticModel(), Settings(Environment::kGround, true));
  b.RestoreState(mid);
  b.SetExternalForce("trunk2", {0.5 * Settled().limit_N, 0, 0});
  b.RunUntil(b.time_s() + 0.1);
  EXPECT_EQ(a.SaveState(), b.SaveState());
}

TEST(Friction, CreepBelowTheLimitScalesWithTransitionVelocity) {
  const Stance& st = Settled();
  const double F = 0.3 * st.limit_N;
  const double vt = Model().transition_velocity;
  const double bound = vt * F / st.limit_N;
  const double v1 = CreepSpeed(vt, F, 1.5);
  const double v10 = CreepSpeed(10 * vt, F, 1.0);
  Margin("creep_over_bound", v1 / bound);
  Margin("creep_over_bound_vt_x10", v10 / (10 * bound));
  Margin("creep_ratio_vt_x10", v10 / v1);
  EXPECT_GT(v1, 0);
  EXPECT_LE(v1, 1.1 * bound);
  EXPECT_LE(v10, 1.1 * 10 * bound);
  EXPECT_GE(v10 / v1, 7.0);
  EXPECT_LE(v10 / v1, 13.0);
}

TEST(Friction, SlidingAboveTheLimitAccelerates) {
  const Stance& st = Settled();
  const double F = 2.0 * st.limit_N;
  Simulation sim(Model(), Settings(Environment::kGround, true));
  sim.RestoreState(st.state);
  sim.SetExternalForce("trunk2", {F, 0, 0});
  for (int k = 0; k < 50; ++k) sim.Step();  // sliding starts at once; skip the first 50 ms
  Sample a = sim.CurrentSample();
  std::array<double, 4> foot_prev{};
  for (int l = 0; l < 4; ++l) foot_prev[static_cast<size_t>(l)] = a.foot_position_m[static_cast<size_t>(l)][0];
  double feet_sum = 0;
  double min_foot_speed = 1e9;
  const int n = 200;  // 0.2 s
  for (int k = 0; k < n; ++k) {
    sim.Step();
    const Sample q = sim.CurrentSample();
    for (double f : q.foot_force_N) feet_sum += f;
    for (int l = 0; l < 4; ++l) {
      const double x = q.foot_position_m[static_cast<size_t>(l)][0];
      if (q.foot_force_N[static_cast<size_t>(l)] > 0)
        min_foot_speed = std::min(min_foot_speed, (x - foot_prev[static_cast<size_t>(l)]) / sim.control_step_s());
      foot_prev[static_cast<size_t>(l)] = x;
    }
  }
  const Sample b = sim.CurrentSample();
  const double dt = b.time_s - a.time_s;
  const double acc = (b.com_velocity_m_s[0] - a.com_velocity_m_s[0]) / dt;
  const double az = (b.com_velocity_m_s[2] - a.com_velocity_m_s[2]) / dt;
  const double feet = feet_sum / n;                  // mean normal force on the feet
  const double total = st.m * (kG + az);             // mean normal force on everything
  const double friction = Model().foot_friction * feet + Model().tail_friction * (total - feet);
  const double expected = (F - friction) / st.m;
  const double expected_static = (F - st.limit_N) / st.m;  // with the settled load split
  std::cout << "F " << F << " N; a " << acc << " m/s^2; (F - friction)/m " << expected
            << " m/s^2 with the sliding load split (feet " << 100 * feet / total << "%), "
            << expected_static << " with the settled one; slowest loaded foot " << min_foot_speed * 1e3
            << " mm/s\n";
  Margin("sliding_accel_ratio", acc / expected);
  Margin("sliding_accel_ratio_settled_split", acc / expected_static);
  EXPECT_NEAR(acc / expected, 1.0, 0.10);
  EXPECT_GT(min_foot_speed, Model().transition_velocity) << "a loaded foot did not slide";
}

// ---------------------------------------------------------------------------------------------
// 7. Water.

TEST(Water, QuadraticDragAcrossMuchLessAlong) {
  Simulation sim(Model(), Settings(Environment::kWater, false));
  auto force_at = [&](std::array<double, 3> v) {
    sim.SetRootVelocity(v, {0, 0, 0});
    return sim.WaterForce("trunk2");
  };
  const double v = 0.05;
  const auto f1 = force_at({0, v, 0});
  const auto f2 = force_at({0, 2 * v, 0});
  const double ratio = Norm(f2) / Norm(f1);
  Margin("water_drag_ratio_2v_over_v", ratio);
  EXPECT_NEAR(ratio, 4.0, 0.2);  // +/- 5%
  // Opposite to the velocity (+y): along -y.
  EXPECT_LT(f1[1], 0);
  EXPECT_NEAR(f1[1] / Norm(f1), -1.0, 1e-9);
  // Magnitude: 1/2 rho C_across (L h) v^2 for trunk2 (L 15 mm, h 13.6 mm).
  EXPECT_NEAR(Norm(f1), 0.5 * 1000 * 1.0 * (15e-3 * 13.6e-3) * v * v, 1e-12);
  // Vertical motion is across too: area L w.
  const auto fz = force_at({0, 0, -v});
  EXPECT_NEAR(fz[2], 0.5 * 1000 * 1.0 * (15e-3 * 27.2e-3) * v * v, 1e-12);
  // Along the body axis (+x) at the same speed: C_along 0.05 on the cross-section pi w h / 4.
  const auto fa = force_at({v, 0, 0});
  EXPECT_LT(fa[0], 0);
  const double along_over_across = Norm(fa) / Norm(f1);
  Margin("water_along_over_across", along_over_across);
  EXPECT_LT(along_over_across, 0.2);
  EXPECT_NEAR(Norm(fa), 0.5 * 1000 * 0.05 * (kPi * 27.2e-3 * 13.6e-3 / 4) * v * v, 1e-12);
  // Decelerating: moving sideways, the body slows down (gravity off: nothing else acts).
  sim.SetGravityEnabled(false);
  sim.SetRootVelocity({0, 2 * v, 0}, {0, 0, 0});
  const double v0 = sim.CurrentSample().com_velocity_m_s[1];
  for (int k = 0; k < 20; ++k) sim.Step();
  const double v1 = sim.CurrentSample().com_velocity_m_s[1];
  Margin("water_lateral_speed_after_20ms_over_start", v1 / v0);
  EXPECT_GT(v1, 0);
  EXPECT_LT(v1, 0.99 * v0);
}

TEST(Water, NeutrallyBuoyantNeitherSinksNorRises) {
  Simulation sim(Model(), Settings(Environment::kWater, false));
  const double z0 = sim.CurrentSample().com_m[2];
  sim.RunUntil(1.0);  // gravity on
  const double dz = sim.CurrentSample().com_m[2] - z0;
  Margin("buoyancy_com_dz_mm", dz * 1e3);
  EXPECT_LT(std::abs(dz), 0.1e-3);
  // With gravity turned off there is no buoyancy either.
  sim.SetGravityEnabled(false);
  const double z1 = sim.CurrentSample().com_m[2];
  sim.RunUntil(1.2);
  const double dz_off = sim.CurrentSample().com_m[2] - z1;
  Margin("gravity_off_com_dz_mm", dz_off * 1e3);
  EXPECT_LT(std::abs(dz_off), 0.1e-3);
}

}  // namespace
