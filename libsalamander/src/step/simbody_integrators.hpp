#pragma once
// Simbody's own integrators, the reference mode of the mechanics (error-controlled or fixed
// step; DESIGN 8, 12). Made once per simulation from its IntegratorSettings.
#include <Simbody.h>

#include <memory>

#include "salamander/simulation.hpp"

namespace salamander::step {

/// The integrator `settings.method` names, set up for lock-step control (no interpolation,
/// at most one control step per internal step unless max_step_s says otherwise, a stall limit).
/// @throws std::invalid_argument naming the method or the bad setting.
std::unique_ptr<SimTK::Integrator> MakeSimbodyIntegrator(const SimTK::MultibodySystem& system,
                                                         const IntegratorSettings& settings,
                                                         double control_step_s);

}  // namespace salamander::step
