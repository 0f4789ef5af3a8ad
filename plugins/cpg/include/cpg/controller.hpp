#pragma once
/// @file controller.hpp  The cpg controller: the oscillator network, stepped in lock-step with
/// the mechanics, and its mapping onto the 52 muscles of the salamander model (by name).
#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cpg/network.hpp"
#include "cpg/params.hpp"
#include "salamander/controller.hpp"

namespace salamander::cpg {

inline constexpr int kNumMuscles = 2 * kNumAxial + 6 * kNumLimbs;  // 52

/// The muscles the controller drives, in its internal order: per axial joint j_left, j_right;
/// then per limb <l>_protractor, _retractor, _abductor, _adductor, _extensor, _flexor.
const std::vector<std::string>& MuscleNames();
/// Joints read by stretch feedback: the 14 axial joints, then <l>_protraction per limb.
const std::vector<std::string>& FeedbackJointNames();

class CpgController : public Controller {
 public:
  /// @throws std::invalid_argument naming any muscle the model lacks or the plugin lacks.
  CpgController(const ControllerSetup& setup, const PluginParams& params);
  CpgController(const ControllerSetup& setup, const CpgOptions& options);

  /// Output at sensors.time_s from the network state at sensors.time_s; then integrates the
  /// network to sensors.time_s + control_step_s with these sensors held.
  void Step(const Sensors& sensors, std::vector<double>& activations) override;
  void Reset() override;
  std::vector<uint8_t> SaveState() const override;
  void RestoreState(const std::vector<uint8_t>& state) override;
  /// State the last activations came from (tick start): drive_left, drive_right, frequency_Hz,
  /// phase.<oscillator> (wrapped to [0, 2 pi)), amp.<oscillator>.
  std::vector<std::pair<std::string, double>> Telemetry() const override;
  /// The gait period (and for the CPG the drive and its walk-to-swim threshold), ABI 2.
  ControllerGait Gait() const override;
  std::string name() const override { return "cpg"; }

  const Network& network() const { return *net_; }
  const CpgOptions& options() const { return opt_; }
  /// The 52 activations (internal order, see MuscleNames()) for a network state at time t.
  std::array<double, kNumMuscles> Activations(const std::array<double, kNumStates>& y,
                                              double t) const;
  /// Nominal rhythm frequency at time t: the mean limb nu while any limb steps, else the mean
  /// body nu of the active body oscillators, else 0.
  double FrequencyHz(double t) const;

 private:
  void Init(const ControllerSetup& setup);
  SensorInput Input(const Sensors& s) const;

  CpgOptions opt_;
  double dt_ = 1e-3;
  std::unique_ptr<Network> net_;
  std::vector<int> slot_of_muscle_;  // internal muscle index -> output slot
  std::vector<int> joint_index_;     // FeedbackJointNames() -> sensor index (stretch only)
  std::size_t num_outputs_ = 0;
  std::array<double, kNumStates> out_y_{};  // state the last output came from
  double out_t_ = 0.0;
  std::vector<std::string> telemetry_names_;
};

}  // namespace salamander::cpg
