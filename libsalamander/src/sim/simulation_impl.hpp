#pragma once
// Simulation's private state, shared by its units: simulation.cpp (construction, the tick
// loop, setters), samples.cpp (what is read out: samples, sensors, queries), snapshot.cpp
// (save and restore).
#include <Simbody.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

#include "body/body.hpp"
#include "forces/ground_contact.hpp"
#include "forces/model_forces.hpp"
#include "forces/muscles.hpp"
#include "forces/water.hpp"
#include "salamander/simulation.hpp"
#include "step/implicit_stepper.hpp"

namespace salamander {

/// The index of `name` in a name map. @throws std::out_of_range listing the known names.
template <class Map>
size_t Lookup(const Map& m, const std::string& name, const char* what) {
  auto it = m.find(name);
  if (it == m.end()) {
    std::string known;
    for (const auto& kv : m) known += (known.empty() ? "" : ", ") + kv.first;
    throw std::out_of_range(std::string("unknown ") + what + " '" + name + "'; known: " + known);
  }
  return it->second;
}

struct Simulation::Impl {
  ModelParams model;
  SimulationSettings settings;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity;  // a handle; the force subsystem owns the element
  std::unique_ptr<body::BodyTree> body;
  // The force terms; the environment's are summed by the one force element (forces/).
  forces::StateSlots slots;
  std::unique_ptr<forces::JointTorques> joint_torques;
  std::unique_ptr<forces::GroundContact> ground;  // null in water
  std::unique_ptr<forces::Water> water;           // null on ground
  std::unique_ptr<forces::ExternalForces> external;
  std::vector<std::string> joint_names = JointNames(), muscle_names = MuscleNames(),
                           segment_names = SegmentNames();
  std::map<std::string, size_t> muscle_index, joint_index, segment_index;
  double total_mass = 0;
  SimTK::State state;
  std::unique_ptr<SimTK::Integrator> integ;               // Simbody's (the reference mode), or
  std::unique_ptr<step::ImplicitStepper> implicit;       // the implicit stepper, on `state`
  bool initialized = false;
  bool dirty = false;
  SimTK::Stage dirty_stage = SimTK::Stage::Infinity;
  std::vector<double> activations;
  int64_t tick = 0;
  double heading = 0;
  double muscle_work = 0;
  std::string fall;  // the first fall's diagnosis (sim/health), "" while upright enough

  Impl(const ModelParams& m, const SimulationSettings& s) : model(m), settings(s) {}

  bool on_ground() const { return settings.environment == Environment::kGround; }
  const SimTK::State& S() const { return initialized && integ ? integ->getAdvancedState() : state; }
  SimTK::State& MutS(SimTK::Stage stage) {
    if (initialized && integ) {
      dirty = true;
      dirty_stage = std::min(dirty_stage, stage);
      return integ->updAdvancedState();
    }
    return state;
  }
  /// Normal force of the ground on contact point ci (a foot or a body rim), N; 0 off the
  /// ground or in water.
  double FootNormalForce(const SimTK::State& s, size_t ci) const {
    // The implicit stepper reports the force it applied over the last sub-step.
    if (implicit) {
      const auto& F = implicit->applied_contact_forces();
      return ci < F.size() ? F[ci][2] : 0.0;
    }
    SimTK::Vec3 cp, f;
    return ground && ground->ContactForce(s, ci, &cp, &f) ? f[2] : 0.0;
  }

  int Substeps() const {
    return on_ground() ? settings.integrator.substeps_ground : settings.integrator.substeps_water;
  }
  void Build();
  void Place();
  void CheckHealth();
};

}  // namespace salamander
