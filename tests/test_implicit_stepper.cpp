// The implicit contact stepper (issue 12, item 6): the production class
// (libsalamander/src/step/implicit_stepper.*) on small systems whose answers are known in
// closed form or as invariants.
#include <gtest/gtest.h>

#include <Simbody.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include <random>
#include <tuple>

#include "body/body.hpp"
#include "salamander/model.hpp"
#include "salamander/simulation.hpp"
#include "step/implicit_stepper.hpp"
#include "step/tree_dynamics.hpp"

namespace {

using namespace SimTK;
using salamander::step::ContactLaw;
using salamander::step::ImplicitStepper;
using salamander::step::JointForceModel;
using salamander::step::ContactShape;
using salamander::step::PointContact;

constexpr double kG = 9.81;
// The model's ground (config/model/salamander.yaml): k, c, v_t.
const ContactLaw kGround{1e5, 3.0, 0.01};

// A box of mass m on four corner spheres, gravity tilted by `slope` about y (a slope of that
// angle, seen in the slope's frame), released at the static penetration.
struct BoxOnSpheres {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Free box;
  Force::Gravity gravity;
  std::vector<PointContact> spheres;
  State state;
  double mass = 0.1, radius = 2e-3;

  BoxOnSpheres(double mu, double slope_rad) {
    const Vec3 half(0.02, 0.01, 0.005);
    Body::Rigid body(MassProperties(mass, Vec3(0), mass * UnitInertia::brick(half)));
    box = MobilizedBody::Free(matter.Ground(), Transform(), body, Transform());
    gravity = Force::Gravity(forces, matter, UnitVec3(std::sin(slope_rad), 0, -std::cos(slope_rad)), kG);
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        spheres.push_back({"corner", box.getMobilizedBodyIndex(),
                           ContactShape::Sphere(Vec3(sx * half[0], sy * half[1], -half[2]), radius), mu});
    state = system.realizeTopology();
    system.realizeModel(state);
    // Static penetration of each sphere under a quarter of the normal load.
    const double load = mass * kG * std::cos(slope_rad) / 4;
    const double depth = std::pow(load / kGround.stiffness, 2.0 / 3.0);
    box.setQToFitTranslation(state, Vec3(0, 0, half[2] + radius - depth));
    system.realize(state, Stage::Velocity);
  }
};

// Mean acceleration along x over [t0, t1] of a box sliding from v0 (1 ms ticks, 4 sub-steps).
// multirate: the multi-rate tick (own tree dynamics, gravity re-evaluated per sub-step).
double SlideAcceleration(BoxOnSpheres& b, double v0, double t0, double t1, double* creep = nullptr,
                         bool multirate = false) {
  salamander::step::ImplicitSettings settings;
  settings.multirate = multirate;
  ImplicitStepper stepper(b.system, b.spheres, kGround, nullptr, settings, &b.gravity);
  b.box.setUToFitLinearVelocity(b.state, Vec3(v0, 0, 0));
  double x0 = 0, v_at_t0 = 0;
  State& s = b.state;
  const int n1 = static_cast<int>(std::lround(t1 / 1e-3));
  const int n0 = static_cast<int>(std::lround(t0 / 1e-3));
  for (int k = 0; k < n1; ++k) {
    stepper.Advance(s, 1e-3, 4);
    if (k + 1 == n0) {
      v_at_t0 = b.box.getBodyOriginVelocity(s)[0];
      x0 = b.box.getBodyOriginLocation(s)[0];
    }
  }
  const double v1 = b.box.getBodyOriginVelocity(s)[0];
  if (creep) *creep = (b.box.getBodyOriginLocation(s)[0] - x0) / (t1 - t0);
  return (v1 - v_at_t0) / (t1 - t0);
}

// Every stepper test runs both schemes: implicit_euler (a Simbody realization per sub-step)
// and the multi-rate tick (own tree dynamics per sub-step, one realization per Advance).
class ImplicitStepperTest : public ::testing::TestWithParam<bool> {
 protected:
  bool multirate() const { return GetParam(); }
  salamander::step::ImplicitSettings Settings() const {
    salamander::step::ImplicitSettings st;
    st.multirate = GetParam();
    return st;
  }
};
INSTANTIATE_TEST_SUITE_P(Schemes, ImplicitStepperTest, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return std::string(i.param ? "implicit_multirate" : "implicit_euler");
                         });

TEST_P(ImplicitStepperTest, SlidingBoxDeceleratesAtMuG) {
  const double mu = 0.1;
  BoxOnSpheres b(mu, 0);
  const double a = SlideAcceleration(b, 0.2, 0.02, 0.15, nullptr, multirate());
  std::printf("sliding box: a = %.5f m/s^2, -mu g = %.5f m/s^2\n", a, -mu * kG);
  EXPECT_NEAR(a, -mu * kG, 0.01 * mu * kG);
}

TEST_P(ImplicitStepperTest, SlopeHoldsAtMuHalfAndSlidesAtMuPointThree) {
  const double theta = 20 * M_PI / 180;
  {
    // mu = 0.5 > tan 20 deg: the box holds, creeping no faster than the regularised friction's
    // bound v_t F_t / (mu F_n) = v_t tan(theta) / mu.
    BoxOnSpheres b(0.5, theta);
    double creep = 0;
    SlideAcceleration(b, 0.0, 0.2, 0.5, &creep, multirate());
    const double bound = kGround.transition_velocity * std::tan(theta) / 0.5;
    std::printf("slope, mu 0.5: creep %.5f m/s, bound %.5f m/s\n", creep, bound);
    EXPECT_GT(creep, 0.0);
    EXPECT_LE(creep, bound * 1.01);
  }
  {
    BoxOnSpheres b(0.3, theta);
    const double expected = kG * (std::sin(theta) - 0.3 * std::cos(theta));
    const double a = SlideAcceleration(b, 0.0, 0.1, 0.3, nullptr, multirate());
    std::printf("slope, mu 0.3: a = %.5f m/s^2, g (sin - mu cos) = %.5f m/s^2\n", a, expected);
    EXPECT_NEAR(a, expected, 0.01 * expected);
  }
}

// A 10 g sphere of radius 2 mm on a Free mobilizer, under gravity.
struct Ball {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  double m = 0.01, r = 2e-3;
  MobilizedBody::Free ball;
  Force::Gravity gravity;
  State s;
  Ball() {
    Body::Rigid body(MassProperties(m, Vec3(0), m * UnitInertia::sphere(r)));
    ball = MobilizedBody::Free(matter.Ground(), Transform(), body, Transform());
    gravity = Force::Gravity(forces, matter, -ZAxis, kG);
    s = system.realizeTopology();
    system.realizeModel(s);
  }
};

TEST_P(ImplicitStepperTest, DroppedSphereSettlesAtStaticHuntCrossleyPenetration) {
  Ball b;
  MultibodySystem& system = b.system;
  State& s = b.s;
  MobilizedBody::Free& ball = b.ball;
  const double m = b.m, r = b.r;
  ball.setQToFitTranslation(s, Vec3(0, 0, r + 1e-3));
  ImplicitStepper stepper(system, {{"ball", ball.getMobilizedBodyIndex(), ContactShape::Sphere(Vec3(0), r), 1.0}}, kGround, nullptr,
                          Settings(), &b.gravity);
  for (int k = 0; k < 1000; ++k) stepper.Advance(s, 1e-3, 4);
  const double depth = r - ball.getBodyOriginLocation(s)[2];
  const double expected = std::pow(m * kG / kGround.stiffness, 2.0 / 3.0);
  std::printf("sphere: depth %.6e m, (mg/k)^(2/3) = %.6e m\n", depth, expected);
  EXPECT_NEAR(depth, expected, 0.01 * expected);
  EXPECT_NEAR(stepper.applied_contact_forces()[0][2], m * kG, 1e-3 * m * kG);
}

// A pin joint with a linear spring-damper, as the stepper sees a muscle pair's passive terms.
class SpringDamper : public JointForceModel {
 public:
  SpringDamper(double k, double d) : k_(k), d_(d) {}
  void Evaluate(const State&, const double* q, const double* u, double* f, double* dfdq, double* dfdu) const override {
    f[0] += -k_ * q[0] - d_ * u[0];
    dfdq[0] += -k_;
    dfdu[0] += -d_;
  }
  std::string MobilityName(int) const override { return "joint pin"; }

 private:
  double k_, d_;
};

struct Oscillator {
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  MobilizedBody::Pin rod;
  State state;
  double inertia;
  Oscillator() {
    // A rod of 1 g and 20 mm turning about its end: I = m L^2 / 3.
    const double m = 1e-3, L = 0.02;
    inertia = m * L * L / 3;
    Body::Rigid body(MassProperties(m, Vec3(L / 2, 0, 0), m * UnitInertia::cylinderAlongX(1e-4, L / 2).shiftFromCentroid(Vec3(-L / 2, 0, 0))));
    rod = MobilizedBody::Pin(matter.Ground(), Transform(), body, Transform());
    state = system.realizeTopology();
    system.realizeModel(state);
  }
};

// Decay rate (1/s) and the angle after `ticks` ticks of the linear oscillator under the stepper.
void RunOscillator(double k, double d, int substeps, int ticks, double* q_end, double* decay, bool multirate) {
  Oscillator o;
  SpringDamper sd(k, d);
  salamander::step::ImplicitSettings settings;
  settings.multirate = multirate;
  ImplicitStepper stepper(o.system, {}, kGround, &sd, settings);
  o.rod.setOneQ(o.state, 0, 0.1);
  o.system.realize(o.state, Stage::Velocity);
  // Energy-like amplitude sqrt(k q^2 + I u^2) at the start and end.
  auto amplitude = [&](const State& s) {
    const double q = s.getQ()[0], u = s.getU()[0];
    return std::sqrt(k * q * q + o.inertia * u * u);
  };
  const double a0 = amplitude(o.state);
  for (int t = 0; t < ticks; ++t) stepper.Advance(o.state, 1e-3, substeps);
  *q_end = o.state.getQ()[0];
  *decay = -std::log(amplitude(o.state) / a0) / (ticks * 1e-3);
}

TEST_P(ImplicitStepperTest, DampedJointOscillatorDecaysAsTheDiscreteSchemeSays) {
  Oscillator probe;
  const double I = probe.inertia;
  // Named oscillator: a 1 g, 20 mm rod on a pin (I = m L^2/3) with omega = 200 rad/s and
  // zeta = 0.05, about the shank-on-knee scale of the model (DESIGN 5).
  const double omega = 200, zeta = 0.05, k = I * omega * omega, d = 2 * zeta * omega * I;
  const int substeps = 4;
  const double h = 1e-3 / substeps;
  // Backward Euler in u, q from the new u: [q1; u1] = B [q0; u0], decay = -ln|lambda| / h.
  const double den = 1 + h * d / I + h * h * k / I;
  const double b11 = 1 - h * h * k / I / den, b12 = h / den, b21 = -h * k / I / den, b22 = 1 / den;
  const double tr = b11 + b22, det = b11 * b22 - b12 * b21;
  const std::complex<double> lam = (tr + std::sqrt(std::complex<double>(tr * tr - 4 * det))) / 2.0;
  const double discrete = -std::log(std::abs(lam)) / h;
  const double continuous = zeta * omega;
  double q_end = 0, measured = 0;
  RunOscillator(k, d, substeps, 200, &q_end, &measured, multirate());
  std::printf("oscillator (omega %.0f rad/s, zeta %.2f, h %.2e s): decay measured %.3f 1/s, "
              "discrete closed form %.3f 1/s, continuous %.3f 1/s (numerical damping %.3f 1/s, "
              "h omega^2/2 = %.3f 1/s)\n",
              omega, zeta, h, measured, discrete, continuous, discrete - continuous, h * omega * omega / 2);
  EXPECT_NEAR(measured, discrete, 0.05 * discrete);
}

TEST_P(ImplicitStepperTest, ErrorFallsWithTheSubStepAtFirstOrder) {
  Oscillator probe;
  const double I = probe.inertia, omega = 200, k = I * omega * omega, d = 2 * 0.05 * omega * I;
  // Reference: the closed-form continuous solution at t = 0.1 s.
  const double wd = omega * std::sqrt(1 - 0.05 * 0.05), sigma = 0.05 * omega, T = 0.1;
  const double exact = 0.1 * std::exp(-sigma * T) * (std::cos(wd * T) + sigma / wd * std::sin(wd * T));
  std::vector<double> err;
  for (int sub : {8, 16, 32, 64}) {
    double q = 0, decay = 0;
    RunOscillator(k, d, sub, 100, &q, &decay, multirate());
    err.push_back(std::abs(q - exact));
    std::printf("sub-steps %2d: q(0.1 s) = %.6e, exact %.6e, error %.3e\n", sub, q, exact, err.back());
  }
  for (size_t i = 1; i < err.size(); ++i) {
    const double order = std::log2(err[i - 1] / err[i]);
    std::printf("observed order %zu: %.3f\n", i, order);
    EXPECT_GE(order, 0.9);
  }
}

TEST_P(ImplicitStepperTest, RootQuaternionStaysNormalised) {
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Body::Rigid body(MassProperties(0.05, Vec3(0), 0.05 * UnitInertia::brick(Vec3(0.03, 0.01, 0.005))));
  MobilizedBody::Free b(matter.Ground(), Transform(), body, Transform());
  State s = system.realizeTopology();
  system.realizeModel(s);
  b.setQToFitTranslation(s, Vec3(0, 0, 1));
  b.setUToFitAngularVelocity(s, Vec3(3, 7, 11));  // a tumbling, asymmetric body
  ImplicitStepper stepper(system, {}, kGround, nullptr, Settings());
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    stepper.Advance(s, 1e-3, 4);
    const int q0 = b.getFirstQIndex(s);
    double n2 = 0;
    for (int i = 0; i < 4; ++i) n2 += s.getQ()[q0 + i] * s.getQ()[q0 + i];
    worst = std::max(worst, std::abs(std::sqrt(n2) - 1));
  }
  std::printf("quaternion: max |norm - 1| = %.3e over 2000 ticks\n", worst);
  EXPECT_LE(worst, 1e-12);
}

TEST_P(ImplicitStepperTest, UnsolvableStepRetriesThenStopsWithADiagnosis) {
  Ball b;
  MultibodySystem& system = b.system;
  State& s = b.s;
  MobilizedBody::Free& ball = b.ball;
  const double r = b.r;
  // Deep in the ground with an absurd stiffness and two Newton iterations allowed: no sub-step
  // converges, however short (the force law changes by 1e25 N over a micrometre).
  ball.setQToFitTranslation(s, Vec3(0, 0, r - 1e-3));
  ball.setUToFitLinearVelocity(s, Vec3(0.3, 0, -1));
  const ContactLaw absurd{1e30, 3.0, 0.01};
  salamander::step::ImplicitSettings settings = Settings();
  settings.max_newton_iterations = 2;
  ImplicitStepper stepper(system, {{"ball", ball.getMobilizedBodyIndex(), ContactShape::Sphere(Vec3(0), r), 1.0}}, absurd, nullptr,
                          settings, &b.gravity);
  try {
    for (int k = 0; k < 10; ++k) stepper.Advance(s, 1e-3, 1);
    FAIL() << "expected a DivergenceError";
  } catch (const salamander::DivergenceError& e) {
    const std::string what = e.what();
    std::printf("diagnosis: %s\n", what.c_str());
    EXPECT_NE(what.find("t=0.000000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("failed to converge"), std::string::npos) << what;
    EXPECT_NE(what.find("contact ball"), std::string::npos) << what;
    EXPECT_NE(what.find("residual"), std::string::npos) << what;
  }
  EXPECT_EQ(stepper.stats().retries, settings.max_halvings);
}

}  // namespace

namespace {

// The multi-rate tick's own tree dynamics (step/tree_dynamics) against Simbody on the
// salamander's tree in a random posture and velocity: poses, velocities, M, station
// Jacobians, C - G (Simbody's residual with gravity the only force) and N u.
// Every output of TreeDynamics against Simbody's at `s` (realized to Dynamics; gravity kG down
// the only force): poses, velocities, M, the Jacobians of `stations`, C - G and N u.
void ExpectTreeDynamicsEqualsSimbodys(const MultibodySystem& system, const SimbodyMatterSubsystem& matter,
                                      const State& s,
                                      const std::vector<std::pair<MobilizedBodyIndex, Vec3>>& stations) {
  ASSERT_TRUE(salamander::step::TreeDynamics::Supports(matter));
  salamander::step::TreeDynamics dyn(matter, s);
  const int n = s.getNU(), nq = s.getNQ();
  std::vector<double> q(nq), u(n);
  for (int i = 0; i < nq; ++i) q[i] = s.getQ()[i];
  for (int i = 0; i < n; ++i) u[i] = s.getU()[i];
  dyn.SetQ(q.data());
  dyn.SetU(u.data());

  double perr = 0, rerr = 0, verr = 0;
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    perr = std::max(perr, (dyn.BodyTransform(b).p() - mb.getBodyTransform(s).p()).norm());
    rerr = std::max(rerr, (dyn.BodyTransform(b).R().asMat33() - mb.getBodyTransform(s).R().asMat33()).norm());
    const SpatialVec V = dyn.BodyVelocity(b), Vs = mb.getBodyVelocity(s);
    verr = std::max(verr, std::max((V[0] - Vs[0]).norm(), (V[1] - Vs[1]).norm()));
  }
  std::printf("poses: max position error %.3e m, rotation %.3e; velocities %.3e\n", perr, rerr, verr);
  EXPECT_LE(perr, 1e-14);
  EXPECT_LE(rerr, 1e-13);
  EXPECT_LE(verr, 1e-12);

  std::vector<double> M(static_cast<size_t>(n) * n);
  dyn.MassMatrix(M.data());
  Matrix Ms;
  matter.calcM(s, Ms);
  double scale = 0, err = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      scale = std::max(scale, std::abs(Ms(i, j)));
      err = std::max(err, std::abs(M[i * n + j] - Ms(i, j)));
    }
  std::printf("mass matrix: max |M - calcM| = %.3e (max |M| %.3e)\n", err, scale);
  EXPECT_LE(err, 1e-12 * scale);

  double jerr = 0;
  for (const auto& [station_body, station] : stations) {
    const Vec3 p = matter.getMobilizedBody(station_body).findStationLocationInGround(s, station);
    std::vector<std::pair<int, Vec3>> cols;
    dyn.StationJacobian(station_body, p, &cols);
    RowVector_<Vec3> JS;
    matter.calcStationJacobian(s, station_body, station, JS);
    std::vector<Vec3> dense(n, Vec3(0));
    for (const auto& [j, v] : cols) dense[j] = v;
    for (int j = 0; j < n; ++j) jerr = std::max(jerr, (dense[j] - JS[j]).norm());
  }
  std::printf("station Jacobians: max error %.3e\n", jerr);
  EXPECT_LE(jerr, 1e-13);

  // Simbody's residual with u' = 0: C(q, u) - f_applied, gravity the only applied force.
  Vector residual;
  matter.calcResidualForceIgnoringConstraints(s, system.getMobilityForces(s, Stage::Dynamics),
                                              system.getRigidBodyForces(s, Stage::Dynamics), Vector(), residual);
  std::vector<double> tau(n);
  dyn.BiasForces(Vec3(0, 0, -kG), tau.data());
  double terr = 0, tscale = 0;
  for (int i = 0; i < n; ++i) {
    tscale = std::max(tscale, std::abs(residual[i]));
    terr = std::max(terr, std::abs(tau[i] - residual[i]));
  }
  std::printf("bias and gravity forces: max |tau - residual| = %.3e (max |residual| %.3e)\n", terr, tscale);
  EXPECT_LE(terr, 1e-11 * tscale);
  // Without gravity the pass gives the velocity terms alone: zero at u = 0.
  std::vector<double> zero(n, 0.0);
  dyn.SetU(zero.data());
  dyn.BiasForces(Vec3(0), tau.data());
  for (int i = 0; i < n; ++i) EXPECT_EQ(tau[i], 0.0) << "mobility " << i;

  std::vector<double> qdot(nq);
  dyn.MultiplyByN(u.data(), qdot.data());
  Vector qdot_s;
  matter.multiplyByN(s, false, s.getU(), qdot_s);
  double nerr = 0;
  for (int i = 0; i < nq; ++i) nerr = std::max(nerr, std::abs(qdot[i] - qdot_s[i]));
  std::printf("N u: max error %.3e\n", nerr);
  EXPECT_LE(nerr, 1e-14);}

TEST(TreeDynamics, EveryOutputEqualsSimbodys) {
  const salamander::ModelParams model =
      salamander::LoadModelFile(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity gravity(forces, matter, -ZAxis, kG);
  salamander::body::BodyTree body(model, matter);
  State s = system.realizeTopology();
  system.realizeModel(s);
  body.BindIndices(s);
  body.Place(system, s, 7, true, true);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), rate(-3, 3);
  for (int i = 0; i < s.getNQ(); ++i) s.updQ()[i] += angle(rng);
  matter.normalizeQuaternions(s);
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = rate(rng);
  system.realize(s, Stage::Dynamics);
  std::vector<std::pair<MobilizedBodyIndex, Vec3>> stations;
  for (const auto& c : body.contacts) stations.emplace_back(c.body, c.shape.centre);
  ExpectTreeDynamicsEqualsSimbodys(system, matter, s, stations);
}

TEST(TreeDynamics, AFreeBodyUnderMovingParentsEqualsSimbodys) {
  // A Free body two joints out (a spinning Pin, then a Universal), every frame offset and
  // rotated, asymmetric inertias: the terms the salamander's ground-rooted Free never uses
  // (the Free's Coriolis term 2 w_p x v_rel, a Universal's second axis moving with its body).
  MultibodySystem system;
  SimbodyMatterSubsystem matter(system);
  GeneralForceSubsystem forces(system);
  Force::Gravity gravity(forces, matter, -ZAxis, kG);
  auto brick = [](double m, const Vec3& com, const Vec3& half) {
    return Body::Rigid(MassProperties(m, com, m * UnitInertia::brick(half).shiftFromCentroid(-com)));
  };
  const Transform tilt(Rotation(0.3, XAxis) * Rotation(-0.2, ZAxis), Vec3(0.01, -0.02, 0.03));
  MobilizedBody::Pin a(matter.Ground(), tilt, brick(0.2, Vec3(0.01, 0.002, -0.003), Vec3(0.02, 0.01, 0.005)),
                       Transform(Rotation(0.1, YAxis), Vec3(-0.01, 0, 0.004)));
  MobilizedBody::Universal b(a, Transform(Rotation(0.4, ZAxis), Vec3(0.03, 0.01, 0)),
                             brick(0.1, Vec3(-0.004, 0.01, 0.002), Vec3(0.01, 0.02, 0.004)),
                             Transform(Rotation(-0.5, XAxis), Vec3(0, -0.01, 0.002)));
  MobilizedBody::Free c(b, Transform(Rotation(0.7, YAxis), Vec3(0.02, 0.005, -0.01)),
                        brick(0.05, Vec3(0.003, -0.002, 0.006), Vec3(0.006, 0.004, 0.01)),
                        Transform(Rotation(0.2, ZAxis), Vec3(0.004, 0, -0.003)));
  State s = system.realizeTopology();
  system.realizeModel(s);
  system.realize(s, Stage::Time);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-8, 8);
  for (int i = 0; i < s.getNQ(); ++i) s.updQ()[i] = angle(rng);
  matter.normalizeQuaternions(s);
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = rate(rng);
  system.realize(s, Stage::Dynamics);
  ExpectTreeDynamicsEqualsSimbodys(system, matter, s,
                                   {{a.getMobilizedBodyIndex(), Vec3(0.01, 0, 0)},
                                    {b.getMobilizedBodyIndex(), Vec3(0, 0.02, -0.01)},
                                    {c.getMobilizedBodyIndex(), Vec3(0.005, 0.005, 0.01)}});
}

}  // namespace
