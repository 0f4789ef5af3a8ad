#pragma once
/// @file sample.hpp  One recorded instant of a trial: what telemetry carries and metrics read.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace salamander {

/// Limb order used everywhere: left fore, right fore, left hind, right hind.
inline constexpr int kNumLimbs = 4;
inline constexpr std::array<const char*, 4> kLimbNames = {"lf", "rf", "lh", "rh"};

/// Pose of one rigid segment in the world frame (x forward, y left, z up).
struct SegmentPose {
  std::array<double, 3> position_m{};    ///< origin (segment centre) in world, m
  std::array<double, 4> quaternion{1, 0, 0, 0};  ///< body-to-world rotation, (w, x, y, z)
};

/// State of the simulated animal at one control tick. Every metric is computed from these
/// doubles only, so that a log analysed later gives identical numbers (DESIGN 10a).
struct Sample {
  int64_t utime = 0;      ///< simulated time, microseconds
  double time_s = 0;      ///< simulated time, s
  std::vector<SegmentPose> segments;      ///< body segments head..tail0, then lf,rf,lh,rh thigh+shank
  std::vector<double> joint_angle_rad;    ///< every joint, model order (see Simulation::joint_names)
  std::vector<double> joint_rate_rad_s;   ///< time derivative of joint_angle_rad, rad/s
  std::array<double, 3> com_m{};          ///< centre of mass, m
  std::array<double, 3> com_velocity_m_s{};  ///< centre-of-mass velocity, m/s
  double heading_rad = 0;                 ///< yaw of the body axis (trunk0 -> trunk4), rad, unwrapped
  std::vector<double> trunk_dorsal_z;     ///< z-component of each trunk segment's dorsal axis (trunk4..trunk0)
  double lowest_body_z_m = 0;             ///< lowest surface point of head, neck and trunk (the tail may touch), m
  std::array<double, 4> foot_force_N{};   ///< ground normal force on each foot, N (lf, rf, lh, rh)
  std::array<std::array<double, 3>, 4> foot_position_m{};  ///< foot sphere centres, m
  std::array<uint8_t, 4> foot_down{};     ///< foot_force_N > model's foot-down threshold
  std::vector<double> activation;         ///< muscle activations held over the last tick, [0, 1]
  double muscle_work_J = 0;               ///< cumulative positive mechanical work of the muscles, J
  double kinetic_energy_J = 0;            ///< kinetic energy of the whole body, J
  // Added in 0.2 (LCM sample_extra_t). Empty vectors: not recorded (a log written before 0.2).
  std::vector<double> body_contact_force_N;  ///< ground normal force per axial segment (head..tail0), N
  std::vector<uint8_t> body_touching;        ///< body_contact_force_N > the foot-down threshold
  std::vector<double> immersion;             ///< share of each axial segment under water, [0, 1]
  double gait_period_s = 0;    ///< the controller's gait period now, s; 0 = not reported
  double drive = 0;            ///< the controller's drive now; 0 = none reported
  double drive_threshold = 0;  ///< its walk-to-swim drive threshold; 0 = none reported
};

}  // namespace salamander
