#pragma once
// Health of the integrated state (DESIGN 8, 16). A numerical fault stops the trial as
// "diverged" with a diagnosis naming the time and the segment or contact: a non-finite state,
// runaway kinetic energy, or a contact deeper than the contact law can be pushed (100 body
// weights on one contact). A body on the ground is contact, not a fault; a trunk that tilts past
// 90 degrees is a fall ("fell"): the software worked and the animal fell over.
#include <string>
#include <vector>

#include "body/body.hpp"

namespace salamander::sim {

struct HealthLimits {
  double total_mass_kg = 0;
  bool on_ground = true;         ///< check the contacts' penetration
  double contact_stiffness = 0;  ///< the ground's k, N/m^1.5
};

/// The depth at which one contact carries 100 body weights under the Hunt-Crossley law
/// (static part): (100 m g / k)^(2/3), m. Deeper means the integration failed.
double MaxContactDepth(const HealthLimits& limits);

/// Returns "" when the trunk is not past 90 degrees of tilt, else the fall's diagnosis.
/// @throws DivergenceError with the diagnosis of a numerical fault. Realizes `s` to Velocity.
std::string CheckHealth(const body::BodyTree& body, const SimTK::MultibodySystem& system,
                 const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s,
                 const std::vector<std::string>& segment_names, const HealthLimits& limits);

}  // namespace salamander::sim
