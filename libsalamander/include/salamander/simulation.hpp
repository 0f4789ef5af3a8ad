#pragma once
/// @file simulation.hpp  The salamander in Simbody: body, muscles, ground or water, stepped
/// one control step at a time. No Simbody header is included here (a consumer may build with
/// NDEBUG; DESIGN 10b).
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/model.hpp"
#include "salamander/sample.hpp"

namespace salamander {

enum class Environment { kGround, kWater };

/// Parses "ground" / "water". @throws std::invalid_argument listing the known ones.
Environment ParseEnvironment(const std::string& name);
const char* EnvironmentName(Environment e);

/// How the mechanics is integrated between control ticks.
struct IntegratorSettings {
  /// One of IntegratorMethods(): semi_explicit_euler2 (adaptive, default), semi_explicit_euler
  /// (first order, needs fixed_step_s), rk_merson, rk3, cpodes, verlet (Simbody's), or
  /// implicit_euler (the velocity-implicit contact stepper: fixed sub-steps, see substeps_*,
  /// one Simbody realization per sub-step) or implicit_multirate (the same sub-steps on the
  /// library's own tree dynamics: one Simbody realization per control step, water and external
  /// forces held over it; DESIGN 13.7).
  std::string method = "semi_explicit_euler2";
  double accuracy = 1e-2;       ///< relative accuracy of error-controlled methods
  double max_step_s = 0;        ///< 0: at most one control step
  double fixed_step_s = 0;      ///< > 0: no error control, every step this long (a divisor of the control step)
  double min_step_s = 1e-9;     ///< a step below this is a stall (diagnosis)
  int max_steps_per_tick = 10000;  ///< more is a stall (diagnosis)
  /// implicit_euler, implicit_multirate: sub-steps per control step on ground and in water
  /// (whole numbers >= 1).
  int substeps_ground = 4;
  int substeps_water = 8;
};

/// The values IntegratorSettings::method accepts, in the order the docs list them.
const std::vector<std::string>& IntegratorMethods();
/// IntegratorMethods() comma-separated, for error messages.
std::string IntegratorMethodList();
/// True for the library's own fixed-step contact steppers (implicit_euler, implicit_multirate),
/// false for Simbody's integrators.
bool IsImplicitMethod(const std::string& method);

struct SimulationSettings {
  Environment environment = Environment::kGround;
  double control_step_s = 1e-3;  ///< activations are held for this long
  uint64_t seed = 0;             ///< draws the initial perturbation (joints +/-1 deg, height +/-0.5 mm)
  bool perturb = true;           ///< apply the seed's perturbation
  IntegratorSettings integrator;
};

/// Thrown when the integration fails (non-finite state, runaway energy, a contact deeper than
/// the ground law allows, a stalled integrator): a numerical fault, not a fall.
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The simulated salamander.
/// Work done by the integrator: steps taken and attempted (rejected ones failed the error test),
/// and evaluations of the system (each a realisation up to accelerations).
struct IntegratorStats {
  int64_t steps = 0, attempts = 0, realizations = 0, error_test_failures = 0;
};

class Simulation {
 public:
  /// Builds the Simbody system and places the animal in its rest posture, standing.
  /// @throws std::invalid_argument on bad settings.
  Simulation(const ModelParams& model, const SimulationSettings& settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const std::vector<std::string>& joint_names() const;
  const std::vector<std::string>& muscle_names() const;
  const std::vector<std::string>& segment_names() const;
  /// Index of a muscle. @throws std::out_of_range naming it.
  size_t MuscleIndex(const std::string& name) const;
  size_t JointIndex(const std::string& name) const;

  /// Activation E in [0, 1] held from the next Step() on. @throws std::out_of_range.
  void SetActivation(size_t index, double E);
  void SetActivation(const std::string& muscle, double E);
  /// All activations at once (size num_muscles()). @throws std::invalid_argument.
  void SetActivations(const std::vector<double>& E);
  const std::vector<double>& activations() const;

  /// Advances one control step. @throws DivergenceError with a diagnosis.
  void Step();
  /// "" until a step ends with a trunk segment tilted past 90 degrees; then that fall's
  /// diagnosis (kept). A trial ends there with status "fell"; stepping on is allowed.
  const std::string& fall() const;
  /// Steps until time_s() >= t (to the nearest control tick).
  void RunUntil(double t_s);

  double time_s() const;
  int64_t tick() const;
  double control_step_s() const;
  Environment environment() const;

  Sample CurrentSample() const;
  Sensors CurrentSensors() const;
  void FillSample(Sample* sample) const;

  // Facts read from the built system (not the config).
  double total_mass_kg() const;
  double body_length_m() const;       ///< sum of the 15 axial segment lengths
  double snout_vent_length_m() const; ///< head + neck + trunk
  int num_dofs() const;
  size_t num_muscles() const;
  double foot_down_threshold_N() const;
  /// Joint angle in the model's convention (see JointNames()).
  double JointAngle(const std::string& joint) const;
  double JointRate(const std::string& joint) const;
  /// Rest angle of a joint (rad).
  double JointRestAngle(const std::string& joint) const;
  /// [min, max] of a limited joint (rad); {-inf, inf} for the free ones.
  std::array<double, 2> JointRange(const std::string& joint) const;
  /// Net muscle-pair torque on each joint at the current state (N m, model order).
  std::vector<double> MuscleTorques() const;
  /// Rotational inertia of a segment about its own vertical axis through its centre (kg m^2).
  double SegmentYawInertia(const std::string& segment) const;
  /// Lowest point of each axial segment's surface (m).
  std::vector<double> SegmentLowestZ() const;
  /// Which contact points touch the ground now: names like "lf_foot", "tail3_rear", "head_front".
  std::vector<std::string> ContactsTouching() const;
  /// Water force on one segment at the current state, in world (N).
  std::array<double, 3> WaterForce(const std::string& segment) const;

  // Test and tool hooks (they change the state; call between steps).
  void SetJointAngle(const std::string& joint, double angle_rad);
  void SetJointRate(const std::string& joint, double rate_rad_s);
  /// Turns gravity on or off (tests of isolated joints; buoyancy in water follows it).
  void SetGravityEnabled(bool on);
  /// A constant world-frame force (N) on a segment's centre, from the next step on.
  void SetExternalForce(const std::string& segment, const std::array<double, 3>& force_N);
  /// Moves the whole body rigidly to a pose and velocity (root trunk2 at x,y,z with yaw),
  /// all joints keeping their angles.
  void SetRootPose(const std::array<double, 3>& position_m, double yaw_rad);
  void SetRootVelocity(const std::array<double, 3>& velocity_m_s,
                       const std::array<double, 3>& angular_velocity_rad_s);

  /// Everything the integration carries across ticks, as text (hex floats).
  std::string SaveState() const;
  /// Restores SaveState()'s text. @throws std::invalid_argument on mismatch.
  void RestoreState(const std::string& text);

  /// Human-readable integrator and contact settings.
  std::string Describe() const;
  /// Integrator work so far (since the last initialisation).
  IntegratorStats integrator_stats() const;

  struct Impl;

 private:
  void StepImplicit();
  std::unique_ptr<Impl> impl_;
};

}  // namespace salamander
