#pragma once
/// @file network.hpp  The salamander CPG: an amplitude-controlled phase-oscillator network
/// (Ijspeert, Crespi, Ryczko & Cabelguen 2007, Science 315:1416), integrated with SUNDIALS CVODE.
///
///   theta_i' = 2 pi nu_i + sum_j r_j w_ij sin(theta_j - theta_i - phi_ij) [+ feedback]
///   r_i''    = a (a/4 (R_i - r_i) - r_i')
///   x_i      = r_i (1 + cos theta_i)
///
/// With the term sin(theta_j - theta_i - phi_ij) a satisfied coupling has theta_j - theta_i =
/// phi_ij, i.e. phi_ij is "how far oscillator j is ahead of oscillator i". See docs/cpg.md.
///
/// This header (and the whole salamander_cpg_core library) never includes Simbody; SUNDIALS is
/// kept behind a private implementation so users need no SUNDIALS headers.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace salamander::cpg {

inline constexpr int kNumAxial = 14;                        ///< axial joints
inline constexpr int kNumBody = 2 * kNumAxial;              ///< body oscillators (left + right)
inline constexpr int kNumLimbs = 4;                         ///< lf, rf, lh, rh
inline constexpr int kNumOscillators = kNumBody + kNumLimbs;  ///< 32
inline constexpr int kNumStates = 3 * kNumOscillators;        ///< theta, r, r' per oscillator: 96
inline constexpr int kNumForeGirdle = 6;  ///< axial joints driven by the fore limbs (neck..trunk0)
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// Axial joints from head to tail. Oscillator index of joint j: left j, right kNumAxial + j.
inline constexpr std::array<const char*, kNumAxial> kAxialJoints = {
    "neck",  "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7",
    "tail6", "tail5",  "tail4",  "tail3",  "tail2",  "tail1",  "tail0"};
/// Limbs; oscillator index of limb l: kNumBody + l.
inline constexpr std::array<const char*, kNumLimbs> kLimbs = {"lf", "rf", "lh", "rh"};

constexpr int BodyLeft(int joint) { return joint; }
constexpr int BodyRight(int joint) { return kNumAxial + joint; }
constexpr int LimbOscillator(int limb) { return kNumBody + limb; }
constexpr bool IsLeftLimb(int limb) { return limb == 0 || limb == 2; }
constexpr bool IsForeLimb(int limb) { return limb < 2; }

/// "trunk2_left", "tail0_right", "lf", ...
std::string OscillatorName(int oscillator);

/// Drive -> frequency and amplitude, with saturation: zero outside [d_low, d_high].
struct Saturation {
  double c_nu1, c_nu0;  ///< nu = c_nu1 d + c_nu0, Hz
  double c_R1, c_R0;    ///< R = c_R1 d + c_R0
  double d_low, d_high; ///< active range (inclusive)
  bool Active(double d) const { return d >= d_low && d <= d_high; }
  double Nu(double d) const { return Active(d) ? c_nu1 * d + c_nu0 : 0.0; }
  double R(double d) const { return Active(d) ? c_R1 * d + c_R0 : 0.0; }
};

enum class Integrator { kAdams, kBdf };
enum class Feedback { kNone, kStretch, kContact };

struct NetworkOptions {
  // Drive: d(t) = drive_side, ramping linearly to ramp_to between ramp_start_s and ramp_end_s
  // (the ramp is active only when ramp_end_s > ramp_start_s).
  double drive_left = 2.0;
  double drive_right = 2.0;
  double ramp_start_s = 0.0;
  double ramp_end_s = 0.0;
  double ramp_to = 4.0;
  Saturation body{0.2, 0.3, 0.065, 0.196, 1.0, 5.0};
  Saturation limb{0.2, 0.0, 0.131, 0.131, 1.0, 3.0};
  double amplitude_rate = 20.0;  ///< a, 1/s (critically damped amplitude dynamics)
  double w_body = 10.0;          ///< same-side body neighbours
  double w_contra = 10.0;        ///< left <-> right body oscillators of one joint
  double w_limb = 10.0;          ///< limb <-> limb (adjacent limbs)
  double w_limb_body = 30.0;     ///< limb -> body oscillators of its girdle (one way)
  /// Same-side body oscillators k and m with |k - m| >= 2 (every such pair, both ways), bias
  /// (m - k) body_phase_lag: consistent with the neighbour biases, it speeds up the wave's
  /// locking (the nearest-neighbour chain alone relaxes at w_body R 2 (1 - cos(pi/14))).
  double w_body_far = 1.0;
  double body_phase_lag = kTwoPi / kNumAxial;  ///< rad per joint, head leads
  double limb_body_phase_bias = kPi;  ///< theta_limb - theta_body(same side, same girdle)
  Feedback feedback = Feedback::kNone;
  double feedback_gain = 0.0;    ///< k, rad/s per rad (stretch) or rad/s (contact)
  Integrator integrator = Integrator::kAdams;
  double rtol = 1e-6;
  double atol = 1e-8;
  long max_steps = 5000;         ///< CVODE steps allowed per tick
  bool restart_each_tick = false;  ///< CVodeReInit at every tick: bit-identical save/restore
};

/// Sensor values the feedback terms use; held constant over one tick (zero-order hold).
struct SensorInput {
  std::array<double, kNumAxial> axial_angle_rad{};  ///< + = body bent to the left
  std::array<double, kNumLimbs> protraction_rad{};  ///< limb protraction angle
  std::array<double, kNumLimbs> foot_down{};        ///< 1 when the foot carries load
};

/// The oscillator network and its CVODE integrator. Not copyable (CVODE holds pointers into it).
class Network {
 public:
  Network(const NetworkOptions& options, std::uint64_t seed);
  ~Network();
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  /// Back to the initial state: phases drawn from the seed, r = r' = 0, not anchored.
  void Reset();
  /// (Re)starts the integration at time t from the current state (CVodeReInit).
  void Anchor(double t);
  /// Integrates from time() exactly to t_next (CVodeSetStopTime + CV_NORMAL) with `input` held.
  /// @throws std::runtime_error naming the CVODE flag and the time on failure.
  void Advance(double t_next, const SensorInput& input);

  bool anchored() const { return anchored_; }
  double time() const { return t_; }
  const std::array<double, kNumStates>& state() const { return y_; }
  double Phase(int i) const { return y_[i]; }
  double Amplitude(int i) const { return y_[kNumOscillators + i]; }
  double AmplitudeRate(int i) const { return y_[2 * kNumOscillators + i]; }
  /// x_i = r_i (1 + cos theta_i).
  double Output(int i) const;

  double Drive(bool left, double t) const;
  double DriveOf(int oscillator, double t) const;
  double Nu(int oscillator, double t) const;               ///< intrinsic frequency, Hz
  double TargetAmplitude(int oscillator, double t) const;  ///< R_i
  const Eigen::MatrixXd& weights() const { return w_; }  ///< w(i, j): influence of j on i
  const Eigen::MatrixXd& biases() const { return phi_; }  ///< phi(i, j)
  const NetworkOptions& options() const { return opt_; }
  long total_steps() const;  ///< CVODE steps since the last (re)initialisation

  /// The right-hand side with the held input (pure; public for tests).
  void Derivatives(double t, const double* y, double* ydot) const;

  /// Bytes: format tag, anchored flag, time and the 96 states. See docs/cpg.md.
  std::vector<std::uint8_t> Save() const;
  /// @throws std::invalid_argument on malformed bytes.
  void Restore(const std::vector<std::uint8_t>& bytes);

 private:
  struct Edge {
    int i, j;
    double w, phi;
  };
  struct Solver;
  void BuildCouplings();
  void ReInit(double t);
  [[noreturn]] void Fail(const char* what, int flag, double t) const;

  NetworkOptions opt_;
  std::uint64_t seed_;
  Eigen::MatrixXd w_, phi_;
  std::vector<Edge> edges_;
  std::array<double, kNumStates> y_{};
  double t_ = 0.0;
  bool anchored_ = false;
  bool failed_ = false;
  SensorInput input_{};
  std::unique_ptr<Solver> solver_;
};

}  // namespace salamander::cpg
