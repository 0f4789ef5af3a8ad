#pragma once
/// @file controller.hpp  The controller interface for programs that link libsalamander.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace salamander {

/// What a controller senses at one control tick (SI units).
struct Sensors {
  double time_s = 0;                       ///< simulated time, s
  std::vector<double> joint_angle_rad;     ///< model joint order (Simulation::joint_names)
  std::vector<double> joint_rate_rad_s;    ///< rad/s
  std::array<double, 3> com_m{};           ///< centre of mass, m
  std::array<double, 3> com_velocity_m_s{};///< m/s
  double heading_rad = 0;                  ///< yaw of the body axis, rad
  std::array<double, 4> foot_force_N{};    ///< ground normal force per foot (lf, rf, lh, rh), N
  std::array<uint8_t, 4> foot_down{};      ///< 1 when the foot is down (model threshold)
};

/// What a controller is told when it is created.
struct ControllerSetup {
  std::vector<std::string> muscle_names;  ///< output order of Step()
  std::vector<std::string> joint_names;   ///< order of Sensors::joint_angle_rad
  double control_step_s = 1e-3;           ///< period of Step() calls, s
  uint64_t seed = 0;                      ///< trial seed
};

/// What a controller declares about its gait at the current time; 0 means "none".
struct ControllerGait {
  double period_s = 0;         ///< the gait's cycle period, s: metrics cut cycles by it
  double drive = 0;            ///< descending drive (CPG), in the controller's own units
  double drive_threshold = 0;  ///< the drive above which the controller swims instead of walking
};

/// A controller turns a sensor snapshot into one activation per muscle, E in [0, 1].
/// Step() is called once per control step; activations are held for that step.
class Controller {
 public:
  virtual ~Controller() = default;
  /// Computes activations (size = number of muscles, order of ControllerSetup::muscle_names).
  /// @throws std::exception on failure; the trial then stops with a diagnosis.
  virtual void Step(const Sensors& sensors, std::vector<double>& activations) = 0;
  /// Returns to the state right after construction.
  virtual void Reset() {}
  /// Everything Step() depends on besides the sensors, as bytes.
  virtual std::vector<uint8_t> SaveState() const { return {}; }
  /// Restores what SaveState() returned. @throws std::exception on malformed input.
  virtual void RestoreState(const std::vector<uint8_t>& state) { (void)state; }
  /// Named internal values for telemetry (e.g. CPG phases); may be empty.
  virtual std::vector<std::pair<std::string, double>> Telemetry() const { return {}; }
  /// The gait now (read at every recorded sample): its period, and a CPG's drive.
  virtual ControllerGait Gait() const { return {}; }
  /// A short name for records.
  virtual std::string name() const { return "custom"; }
};

}  // namespace salamander
