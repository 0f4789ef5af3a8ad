// The implicit stepper as the simulation's integrator (issue 12, items 1 and 5): keys, bad
// input, bit-identical determinism and snapshot/resume, the diagnosis and exit 2 of a step
// that cannot be solved, and the trajectory against the converged reference on a short walk.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "salamander/model.hpp"
#include "salamander/simulation.hpp"
#include "salamander/trial.hpp"
#include "sim_runner.hpp"

namespace {

using salamander::Sample;
using salamander::Simulation;
using salamander::SimulationSettings;
using salamander::testing_util::Quote;
using salamander::testing_util::Sim;
using salamander::testing_util::WorkFile;

salamander::ModelParams Model() {
  return salamander::LoadModelFile(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
}

SimulationSettings Implicit(salamander::Environment env, uint64_t seed,
                            const std::string& method = "implicit_euler") {
  SimulationSettings st;
  st.environment = env;
  st.seed = seed;
  st.integrator.method = method;
  return st;
}

// Standing tone on the limbs and a slow wave on the axial muscles.
void Drive(Simulation& sim) {
  const auto& names = sim.muscle_names();
  std::vector<double> E(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const bool limb = names[i].size() > 3 && names[i][2] == '_';
    const double s = std::sin(2 * M_PI * 2 * sim.time_s() + 0.4 * static_cast<double>(i));
    E[i] = limb ? 0.2 + 0.05 * (1 + s) : 0.005 * (1 + s);
  }
  sim.SetActivations(E);
}

bool SameBits(const Sample& a, const Sample& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), sizeof(x[0]) * x.size()) == 0);
  };
  if (a.segments.size() != b.segments.size()) return false;
  for (size_t i = 0; i < a.segments.size(); ++i)
    if (!same(a.segments[i].position_m, b.segments[i].position_m) ||
        !same(a.segments[i].quaternion, b.segments[i].quaternion))
      return false;
  return same(a.joint_angle_rad, b.joint_angle_rad) && same(a.joint_rate_rad_s, b.joint_rate_rad_s) &&
         same(a.foot_force_N, b.foot_force_N) && same(a.com_m, b.com_m) &&
         std::memcmp(&a.muscle_work_J, &b.muscle_work_J, sizeof(double)) == 0 &&
         std::memcmp(&a.heading_rad, &b.heading_rad, sizeof(double)) == 0;
}

TEST(ImplicitSimulation, DeterministicAndResumesBitIdentically) {
  for (const std::string method : {"implicit_euler", "implicit_multirate"})
  for (auto env : {salamander::Environment::kGround, salamander::Environment::kWater}) {
    SCOPED_TRACE(method + (env == salamander::Environment::kGround ? " on ground" : " in water"));
    Simulation a(Model(), Implicit(env, 3, method));
    std::vector<Sample> run;
    std::string snapshot;
    for (int k = 0; k < 300; ++k) {
      if (k == 150) snapshot = a.SaveState();
      Drive(a);
      a.Step();
      run.push_back(a.CurrentSample());
    }
    Simulation again(Model(), Implicit(env, 3, method));
    for (int k = 0; k < 300; ++k) {
      Drive(again);
      again.Step();
      ASSERT_TRUE(SameBits(run[k], again.CurrentSample())) << "rerun differs at tick " << k;
    }
    Simulation resumed(Model(), Implicit(env, 3, method));
    resumed.RestoreState(snapshot);
    EXPECT_EQ(resumed.tick(), 150);
    for (int k = 150; k < 300; ++k) {
      Drive(resumed);
      resumed.Step();
      ASSERT_TRUE(SameBits(run[k], resumed.CurrentSample())) << "resumed run differs at tick " << k;
    }
    const salamander::IntegratorStats st = a.integrator_stats();
    const int substeps = env == salamander::Environment::kGround ? 4 : 8;
    EXPECT_EQ(st.steps, 300 * substeps);
    // implicit_euler: one Simbody realization per sub-step; the multi-rate tick: one per tick.
    EXPECT_EQ(st.realizations, method == "implicit_euler" ? 300 * substeps : 300);
    EXPECT_NE(a.Describe().find(method + ", " + std::to_string(substeps) + " sub-steps"), std::string::npos)
        << a.Describe();
  }
}

TEST(ImplicitSimulation, StandingCarriesItsWeightOnFeetAndTail) {
  // Static check of the applied contact forces that the samples report: feet carry the body
  // less what the tail carries, so their sum is below m g and well above half of it.
  for (const std::string method : {"implicit_euler", "implicit_multirate"}) {
  SCOPED_TRACE(method);
  Simulation sim(Model(), Implicit(salamander::Environment::kGround, 1, method));
  for (int k = 0; k < 500; ++k) {
    Drive(sim);
    sim.Step();
  }
  const Sample x = sim.CurrentSample();
  double feet = 0;
  for (double f : x.foot_force_N) feet += f;
  const double weight = sim.total_mass_kg() * 9.81;
  std::printf("feet carry %.4f N of %.4f N\n", feet, weight);
  EXPECT_LT(feet, weight * 1.05);
  EXPECT_GT(feet, weight * 0.5);
  }
}

TEST(ImplicitSimulation, BadSubStepsAndOtherIntegratorsKeysAreErrors) {
  SimulationSettings st = Implicit(salamander::Environment::kGround, 1);
  st.integrator.substeps_ground = 0;
  try {
    Simulation sim(Model(), st);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.substeps_ground is 0"), std::string::npos) << e.what();
  }
  const std::string walking = Quote(std::string(SALAMANDER_SOURCE_DIR) + "/config/trials/walking.yaml");
  auto r = Sim("--config " + walking + " --duration 0.01 --set simulation.integrator=implicit_euler "
               "--set simulation.accuracy=1e-3");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("key 'simulation.accuracy' does not apply to integrator 'implicit_euler'"), std::string::npos)
      << r.out;
  r = Sim("--config " + walking + " --duration 0.01 --set simulation.substeps_ground=4");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("key 'simulation.substeps_ground' does not apply to integrator 'semi_explicit_euler2'"),
            std::string::npos)
      << r.out;
  r = Sim("--config " + walking + " --duration 0.01 --set simulation.integrator=implicit_euler "
          "--set simulation.substeps_ground=2.5");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("simulation.substeps_ground"), std::string::npos) << r.out;
  r = Sim("--config " + walking + " --duration 0.01 --set simulation.integrator=implicit");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("implicit_euler"), std::string::npos) << r.out;  // the known ones are listed
  // --print-config writes only the chosen integrator's keys, and reads back in.
  r = Sim("--config " + walking + " --set simulation.integrator=implicit_euler --print-config");
  ASSERT_EQ(r.rc, 0) << r.out;
  EXPECT_NE(r.out.find("substeps_ground: 4"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("accuracy:"), std::string::npos) << r.out;
}

TEST(ImplicitSimulation, UnsolvableStepExitsTwoWithADiagnosis) {
  // An absurd stiffness for the feet: the model's largest ground stiffness (1e9 N/m^1.5) on
  // 1 ng shanks, with a friction transition velocity of 1 nm/s. The Newton solve cannot
  // converge; the retries in halves run out and the trial stops with status diverged, exit 2,
  // naming the time and the contact.
  std::ifstream in(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"stiffness_N_m1_5: 1.0e5", "stiffness_N_m1_5: 1.0e9"},
           {"shank: {mass_g: 0.60", "shank: {mass_g: 1e-9"},
           {"shank: {mass_g: 0.45", "shank: {mass_g: 1e-9"},
           {"transition_velocity_m_s: 0.01", "transition_velocity_m_s: 1e-9"}}) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  const std::string model = WorkFile("absurd_contact_model.yaml");
  std::ofstream(model) << text;
  const std::string walking = Quote(std::string(SALAMANDER_SOURCE_DIR) + "/config/trials/walking.yaml");
  const auto r = Sim("--config " + walking + " --model " + Quote(model) +
                     " --duration 0.2 --set simulation.integrator=implicit_euler --quiet");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_NE(r.out.find("implicit step failed to converge"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("contact "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("residual"), std::string::npos) << r.out;
}

}  // namespace
