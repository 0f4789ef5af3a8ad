#pragma once
// Health of the integrated state (DESIGN 8): a trial that blows up stops with a diagnosis that
// names the time and the segment (non-finite state, runaway kinetic energy, a body segment
// sunk through the ground).
#include <string>
#include <vector>

#include "body/body.hpp"

namespace salamander::sim {

struct HealthLimits {
  double total_mass_kg = 0;
  bool on_ground = true;  ///< check penetration of the axial segments
};

/// @throws DivergenceError with the diagnosis. Realizes `s` to Velocity.
void CheckHealth(const body::BodyTree& body, const SimTK::MultibodySystem& system,
                 const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                 const std::vector<std::string>& segment_names, const HealthLimits& limits);

}  // namespace salamander::sim
