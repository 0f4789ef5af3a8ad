#pragma once
/// @file controller.hpp  The prescribed controller: every muscle driven open-loop by Eq. 2, Eq. 3
/// or a constant, all at one frequency (Harischandra et al. 2010, §2.2). See docs/prescribed.md.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "prescribed/params.hpp"
#include "salamander/controller.hpp"
#include "salamander/plugin.hpp"

namespace salamander::prescribed {

/// How one muscle is driven: E = offset + amplitude * pattern(theta), theta = 2 pi (f t - lag).
struct Drive {
  enum class Eq { kConst, kEp, kEr };  ///< constant (offset only), Eq. 2, Eq. 3
  Eq eq = Eq::kConst;
  double amplitude = 0;
  double offset = 0;
  double lag = 0;  ///< cycles
};

class PrescribedController : public Controller {
 public:
  /// @throws std::invalid_argument on a bad parameter or a muscle missing from setup (named).
  PrescribedController(const ControllerSetup& setup, const PluginParams& params);
  explicit PrescribedController(const ControllerSetup& setup, const PrescribedConfig& config);

  void Step(const Sensors& sensors, std::vector<double>& activations) override;
  void Reset() override { time_s_ = 0; }
  /// 16 bytes: the magic "PRESCRB1" and the time of the last Step (a double, host byte order).
  std::vector<uint8_t> SaveState() const override;
  void RestoreState(const std::vector<uint8_t>& state) override;
  /// "phase" (frac of f t at the last step, [0, 1)), "frequency_Hz", "turning" (0/1).
  std::vector<std::pair<std::string, double>> Telemetry() const override;
  /// The gait period (and for the CPG the drive and its walk-to-swim threshold), ABI 2.
  ControllerGait Gait() const override;
  std::string name() const override { return "prescribed"; }

  /// Activations at time t without changing any state (same as Step at that time).
  void Evaluate(double t_s, std::vector<double>& activations) const;
  /// True when the turn stimulus is on at time t.
  bool Turning(double t_s) const;

  const PrescribedConfig& config() const { return config_; }
  /// The drive of each muscle (setup order) without / with the turn stimulus (the bend
  /// increment is added on top of the turning drives at evaluation, see bend_mask()).
  const std::vector<Drive>& base_drives() const { return base_; }
  const std::vector<Drive>& turn_drives() const { return turn_; }
  /// 1 for muscles that receive bend_increment while turning.
  const std::vector<uint8_t>& bend_mask() const { return bend_mask_; }

 private:
  void Build(const ControllerSetup& setup);

  PrescribedConfig config_;
  std::vector<Drive> base_, turn_;
  std::vector<uint8_t> bend_mask_, sidestep_mask_;
  double time_s_ = 0;
};

}  // namespace salamander::prescribed
