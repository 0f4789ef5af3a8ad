#include "step/simbody_integrators.hpp"

#include <cmath>
#include <stdexcept>

namespace salamander::step {

using namespace SimTK;

std::unique_ptr<Integrator> MakeSimbodyIntegrator(const MultibodySystem& system,
                                                  const IntegratorSettings& is, double control_step_s) {
  std::unique_ptr<Integrator> integ;
  if (is.method == "semi_explicit_euler2") {
    integ = std::make_unique<SemiExplicitEuler2Integrator>(system);
  } else if (is.method == "semi_explicit_euler") {
    if (!(is.fixed_step_s > 0))
      throw std::invalid_argument(
          "integrator 'semi_explicit_euler' has no error control: set simulation.fixed_step_s");
    integ = std::make_unique<SemiExplicitEulerIntegrator>(system, is.fixed_step_s);
  } else if (is.method == "rk_merson") {
    integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
  } else if (is.method == "rk3") {
    integ = std::make_unique<RungeKutta3Integrator>(system);
  } else if (is.method == "cpodes") {
    integ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
  } else if (is.method == "verlet") {
    integ = std::make_unique<VerletIntegrator>(system);
  } else {
    throw std::invalid_argument("unknown integrator '" + is.method + "'; known: " + IntegratorMethodList());
  }
  if (!(is.accuracy > 0 && is.accuracy < 1))
    throw std::invalid_argument("integrator accuracy must be in (0, 1)");
  integ->setAccuracy(is.accuracy);
  integ->setAllowInterpolation(false);
  integ->setReturnEveryInternalStep(false);
  // stepTo() hands control back after this many internal steps, so a stall is seen at once.
  integ->setInternalStepLimit(is.max_steps_per_tick + 1);
  integ->setMaximumStepSize(is.max_step_s > 0 ? is.max_step_s : control_step_s);
  if (is.fixed_step_s > 0) {
    const double n = control_step_s / is.fixed_step_s;
    if (std::abs(n - std::round(n)) > 1e-9 || n < 1)
      throw std::invalid_argument("fixed integrator step must divide the control step");
    integ->setFixedStepSize(is.fixed_step_s);
  }
  return integ;
}

}  // namespace salamander::step
