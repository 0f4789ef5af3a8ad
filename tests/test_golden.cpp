// Golden trajectories of the reference integrators (issue 12, item 7; DESIGN 16a).
//
// The physics code is restructured (body plan, force rooms, stepper) under the rule that the
// reference integrators' trajectories stay bit-identical. This test runs a fixed set of short
// trials through the public Simulation API, with activations computed here (no plugin, no trial
// file, so neither can move the hashes), and hashes every double of every tick's sample, the
// integrator's work and the final SaveState() text. The hashes are committed in
// tests/data/golden_trajectories.txt.
//
// A change that alters the model on purpose (a force law, a parameter, the contact set) changes
// the hashes: remake them with
//   SALAMANDER_GOLDEN_UPDATE=tests/data/golden_trajectories.txt build/tests/test_golden
// and say why in the commit. A change that only moves code must leave them alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "salamander/model.hpp"
#include "salamander/simulation.hpp"

namespace {

using salamander::Environment;
using salamander::Sample;
using salamander::Simulation;
using salamander::SimulationSettings;

// FNV-1a, 64 bit, over raw bytes.
class Hasher {
 public:
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) {
      h_ ^= b[i];
      h_ *= 1099511628211ULL;
    }
  }
  void D(double v) { Bytes(&v, sizeof v); }
  template <class C>
  void All(const C& c) {
    for (double v : c) D(v);
  }
  void I(int64_t v) { Bytes(&v, sizeof v); }
  uint64_t value() const { return h_; }

 private:
  uint64_t h_ = 1469598103934665603ULL;
};

void HashSample(const Sample& x, Hasher* h) {
  h->I(x.utime);
  h->D(x.time_s);
  for (const auto& s : x.segments) {
    h->All(s.position_m);
    h->All(s.quaternion);
  }
  h->All(x.joint_angle_rad);
  h->All(x.joint_rate_rad_s);
  h->All(x.com_m);
  h->All(x.com_velocity_m_s);
  h->D(x.heading_rad);
  h->All(x.trunk_dorsal_z);
  h->D(x.lowest_body_z_m);
  h->All(x.foot_force_N);
  for (const auto& p : x.foot_position_m) h->All(p);
  for (uint8_t d : x.foot_down) h->I(d);
  h->All(x.activation);
  h->D(x.muscle_work_J);
  h->D(x.kinetic_energy_J);
  h->All(x.body_contact_force_N);
  for (uint8_t t : x.body_touching) h->I(t);
  h->All(x.immersion);
  h->D(x.gait_period_s);
  h->D(x.drive);
  h->D(x.drive_threshold);
}

// A deterministic activation pattern that moves every muscle: a 2 Hz burst per muscle with a
// phase from its index, axial muscles weak (they are strong per unit activation), limb muscles
// on a tonic base.
std::vector<double> Pattern(const std::vector<std::string>& muscles, double t, double axial_amp,
                            double limb_amp) {
  std::vector<double> E(muscles.size());
  for (size_t i = 0; i < muscles.size(); ++i) {
    const std::string& m = muscles[i];
    const bool limb = m.size() > 3 && m[2] == '_' && (m[0] == 'l' || m[0] == 'r');
    const double s = std::sin(2 * M_PI * 2.0 * t + 0.37 * static_cast<double>(i));
    const double burst = 0.5 * (1 + s * s * s);
    // Limbs: the standing trial's tonic 0.2 (it holds the body up) plus the burst.
    E[i] = limb ? 0.2 + limb_amp * burst : axial_amp * burst;
  }
  return E;
}

struct GoldenCase {
  std::string name;
  Environment env;
  std::string integrator;
  double accuracy;
  double fixed_step_s;
  std::string friction;
  uint64_t seed;
  double duration_s;
  double axial_amp, limb_amp;
};

const std::vector<GoldenCase>& Cases() {
  static const std::vector<GoldenCase> cases = {
      {"ground_default", Environment::kGround, "semi_explicit_euler2", 1e-2, 0, "regularised", 1, 0.4, 0.01, 0.1},
      {"ground_elastic", Environment::kGround, "semi_explicit_euler2", 1e-2, 0, "elastic", 2, 0.3, 0.01, 0.1},
      {"ground_fixed_step", Environment::kGround, "semi_explicit_euler", 1e-2, 2.5e-5, "regularised", 3, 0.15, 0.01, 0.1},
      {"ground_reference", Environment::kGround, "semi_explicit_euler2", 1e-5, 0, "regularised", 4, 0.1, 0.01, 0.1},
      {"water_default", Environment::kWater, "semi_explicit_euler2", 1e-2, 0, "regularised", 5, 0.4, 0.05, 0.0},
      {"water_rk_merson", Environment::kWater, "rk_merson", 1e-3, 0, "regularised", 6, 0.2, 0.05, 0.0},
  };
  return cases;
}

struct Outcome {
  uint64_t hash = 0;
  int64_t ticks = 0;
  std::string status;
};

Outcome RunCase(const GoldenCase& c) {
  salamander::ModelParams model =
      salamander::LoadModelFile(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  model.friction_model = c.friction;
  SimulationSettings st;
  st.environment = c.env;
  st.seed = c.seed;
  st.integrator.method = c.integrator;
  st.integrator.accuracy = c.accuracy;
  st.integrator.fixed_step_s = c.fixed_step_s;
  Simulation sim(model, st);
  Hasher h;
  Sample x;
  sim.FillSample(&x);
  HashSample(x, &h);
  Outcome out;
  out.status = "ok";
  const int64_t n = std::llround(c.duration_s / sim.control_step_s());
  try {
    for (int64_t k = 0; k < n; ++k) {
      sim.SetActivations(Pattern(sim.muscle_names(), sim.time_s(), c.axial_amp, c.limb_amp));
      sim.Step();
      sim.FillSample(&x);
      HashSample(x, &h);
      ++out.ticks;
    }
  } catch (const salamander::DivergenceError& e) {
    out.status = std::string("diverged: ") + e.what();
    h.Bytes(e.what(), std::strlen(e.what()));
  }
  const salamander::IntegratorStats is = sim.integrator_stats();
  h.I(is.steps);
  h.I(is.attempts);
  h.I(is.realizations);
  h.I(is.error_test_failures);
  const std::string state = sim.SaveState();
  h.Bytes(state.data(), state.size());
  out.hash = h.value();
  return out;
}

std::string GoldenFile() { return std::string(SALAMANDER_SOURCE_DIR) + "/tests/data/golden_trajectories.txt"; }

// name -> hex hash, ticks
std::map<std::string, std::pair<std::string, int64_t>> ReadGolden() {
  std::map<std::string, std::pair<std::string, int64_t>> m;
  std::ifstream in(GoldenFile());
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, hash;
    int64_t ticks = 0;
    if (ls >> name >> hash >> ticks) m[name] = {hash, ticks};
  }
  return m;
}

std::string Hex(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

TEST(GoldenTrajectories, ReferenceIntegratorsAreBitIdentical) {
  const char* update = std::getenv("SALAMANDER_GOLDEN_UPDATE");
  std::ostringstream table;
  table << "# Golden trajectories of the reference integrators: case, FNV-1a-64 of every sample's\n"
           "# doubles, the integrator's work and the final SaveState(), ticks run.\n"
           "# Written by tests/test_golden.cpp (see its header for when and how to remake).\n";
  const auto golden = ReadGolden();
  if (!update) {
    ASSERT_FALSE(golden.empty()) << "no golden hashes in " << GoldenFile();
  }
  for (const GoldenCase& c : Cases()) {
    const Outcome o = RunCase(c);
    table << c.name << " " << Hex(o.hash) << " " << o.ticks << "\n";
    std::printf("%-18s %s %5lld ticks  %s\n", c.name.c_str(), Hex(o.hash).c_str(),
                static_cast<long long>(o.ticks), o.status.c_str());
    EXPECT_EQ(o.status, "ok") << c.name;
    if (update) continue;
    auto it = golden.find(c.name);
    ASSERT_NE(it, golden.end()) << "case " << c.name << " missing from " << GoldenFile();
    EXPECT_EQ(o.ticks, it->second.second) << c.name;
    EXPECT_EQ(Hex(o.hash), it->second.first)
        << c.name << ": the trajectory changed bit-wise. If the model changed on purpose, remake "
        << "the table (see tests/test_golden.cpp); if code only moved, this is a regression.";
  }
  if (update) {
    std::ofstream out(update);
    out << table.str();
    ASSERT_TRUE(out.good()) << "cannot write " << update;
  }
}
