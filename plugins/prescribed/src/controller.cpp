// controller.cpp -- the prescribed controller: drive tables built once, evaluated per tick.
#include "prescribed/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>

namespace salamander::prescribed {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
constexpr double kTimeEps = 1e-9;  // window edges on a floating-point clock
constexpr char kMagic[8] = {'P', 'R', 'E', 'S', 'C', 'R', 'B', '1'};

// frac(x) in [0, 1).
double Frac(double x) {
  double r = x - std::floor(x);
  return r >= 1.0 ? 0.0 : r;
}

}  // namespace

PrescribedController::PrescribedController(const ControllerSetup& setup, const PluginParams& params)
    : config_(ParseConfig(params)) {
  Build(setup);
}

PrescribedController::PrescribedController(const ControllerSetup& setup,
                                           const PrescribedConfig& config)
    : config_(config) {
  Build(setup);
}

void PrescribedController::Build(const ControllerSetup& setup) {
  const PrescribedConfig& c = config_;
  if (!(c.frequency_Hz > 0) || !std::isfinite(c.frequency_Hz))
    throw std::invalid_argument("prescribed: frequency_Hz must be > 0");
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < setup.muscle_names.size(); ++i) index[setup.muscle_names[i]] = i;
  auto at = [&](const std::string& name) -> size_t {
    auto it = index.find(name);
    if (it == index.end())
      throw std::invalid_argument("prescribed: muscle '" + name +
                                  "' is missing from the model's muscle names");
    return it->second;
  };

  base_.assign(setup.muscle_names.size(), Drive{});  // unknown muscles stay at 0
  bend_mask_.assign(setup.muscle_names.size(), 0);
  sidestep_mask_.assign(setup.muscle_names.size(), 0);

  // Axial muscles: both sides on Eq. 2, the right half a cycle after the left.
  std::array<double, kNumAxial> phases =
      GaitAxialPhases(c.gait, c.walk_hind_lag, c.swim_wave_cycles);
  if (!c.axial_phases.empty()) std::copy(c.axial_phases.begin(), c.axial_phases.end(), phases.begin());
  for (size_t j = 0; j < kNumAxial; ++j) {
    const double amp = !c.axial_amplitudes.empty() ? c.axial_amplitudes[j]
                       : IsTailJoint(j)            ? c.tail_amplitude
                                                   : c.axial_amplitude;
    const double lag = phases[j] + c.axial_phase_offset;
    const std::string joint = kAxialJoints[j];
    base_[at(joint + "_left")] = {Drive::Eq::kEp, amp, c.axial_offset, lag};
    base_[at(joint + "_right")] = {Drive::Eq::kEp, amp, c.axial_offset, lag + 0.5};
  }

  // Limbs.
  std::array<double, kNumLimbs> limb = GaitLimbPhases(c.gait, c.walk_hind_lag);
  if (!c.limb_phases.empty()) std::copy(c.limb_phases.begin(), c.limb_phases.end(), limb.begin());
  for (size_t l = 0; l < kNumLimbs; ++l) {
    const std::string n = std::string(kLimbs[l]) + "_";
    const size_t pro = at(n + "protractor"), ret = at(n + "retractor"), abd = at(n + "abductor"),
                 add = at(n + "adductor"), ext = at(n + "extensor"), flx = at(n + "flexor");
    base_[ext] = {Drive::Eq::kConst, 0, c.knee_tonic, 0};
    base_[flx] = {Drive::Eq::kConst, 0, c.knee_tonic, 0};
    if (c.gait == Gait::kSwimming) {
      // Limbs folded back against the body at the retraction limit.
      base_[pro] = {Drive::Eq::kConst, 0, c.protractor_offset, 0};
      base_[ret] = {Drive::Eq::kConst, 0, c.swim_retractor, 0};
      const double tilt = (l < 2 ? c.swim_fore_abduction : c.swim_hind_abduction) / 2;
      base_[abd] = {Drive::Eq::kConst, 0, std::clamp(c.swim_limb_tonic + tilt, 0.0, 1.0), 0};
      base_[add] = {Drive::Eq::kConst, 0, std::clamp(c.swim_limb_tonic - tilt, 0.0, 1.0), 0};
      continue;
    }
    const double s = l < 2 ? c.fore_amplitude_scale : c.hind_amplitude_scale;
    const double lag = limb[l], lift = limb[l] - c.abductor_lead;
    base_[pro] = {Drive::Eq::kEp, s * c.protractor_amplitude, c.protractor_offset, lag};
    base_[ret] = {Drive::Eq::kEr, s * c.retractor_amplitude, c.retractor_offset, lag};
    base_[abd] = {Drive::Eq::kEp, s * c.abductor_amplitude, c.abductor_offset, lift};
    base_[add] = {Drive::Eq::kEr, s * c.adductor_amplitude, c.adductor_offset, lift};
  }

  // The turn stimulus.
  turn_ = base_;
  if (c.turn_strategy == TurnStrategy::kNone) return;
  const bool left = c.turn_direction > 0;
  if (c.sidesteps()) {
    // Fore-limb elbows: the turning side extends in swing (extensor Eq. 2, flexor Eq. 3), the
    // other side the reverse; both lead their leg's protractor by sidestep_lead. The patterns
    // ride on knee_tonic (the co-contraction that keeps the elbow stiff).
    for (size_t l = 0; l < 2; ++l) {
      const std::string n = std::string(kLimbs[l]) + "_";
      const bool turning_side = (l == 0) == left;
      const double lag = limb[l] - c.sidestep_lead;
      const Drive eq2{Drive::Eq::kEp, c.sidestep_amplitude, c.knee_tonic, lag};
      const Drive eq3{Drive::Eq::kEr, c.sidestep_amplitude, c.knee_tonic, lag};
      turn_[at(n + "extensor")] = turning_side ? eq2 : eq3;
      turn_[at(n + "flexor")] = turning_side ? eq3 : eq2;
      sidestep_mask_[at(n + "extensor")] = sidestep_mask_[at(n + "flexor")] = 1;
    }
  }
  if (c.bends()) {
    const bool all = c.bend_joints == BendJoints::kAxial ||
                     (c.bend_joints == BendJoints::kAuto && c.gait == Gait::kSwimming);
    for (size_t j = 0; j < kNumAxial; ++j)
      if (all || IsTrunkJoint(j))
        bend_mask_[at(std::string(kAxialJoints[j]) + (left ? "_left" : "_right"))] = 1;
  }
}

bool PrescribedController::Turning(double t) const {
  if (config_.turn_strategy == TurnStrategy::kNone) return false;
  return t >= config_.turn_start_s - kTimeEps &&
         t < config_.turn_start_s + config_.turn_duration_s - kTimeEps;
}

void PrescribedController::Evaluate(double t, std::vector<double>& act) const {
  if (!std::isfinite(t)) throw std::invalid_argument("prescribed: time is not finite");
  const bool turning = Turning(t);
  const std::vector<Drive>& drives = turning ? turn_ : base_;
  act.resize(drives.size());
  const double ft = config_.frequency_Hz * t;
  // The turn's strength: 1, or ramped in and out over turn_ramp_s.
  double strength = 1.0;
  if (turning && config_.turn_ramp_s > 0) {
    const double in = (t - config_.turn_start_s) / config_.turn_ramp_s;
    const double out = (config_.turn_start_s + config_.turn_duration_s - t) / config_.turn_ramp_s;
    strength = std::clamp(std::min(in, out), 0.0, 1.0);
  }
  const double bend = strength * config_.bend_increment;
  // Start-up: w grows 0 -> 1 over [0, onset_s) and ||sin^3|| is scaled by it, so the animal
  // starts from the Eq.-3 ("stance") posture: Eq. 3 muscles at A, Eq. 2 muscles at their offset.
  const double w = config_.onset_s > 0 && t < config_.onset_s ? std::max(0.0, t / config_.onset_s) : 1.0;
  for (size_t i = 0; i < drives.size(); ++i) {
    const Drive& d = drives[i];
    double e = d.offset;
    if (d.eq != Drive::Eq::kConst) {
      const double theta = kTwoPi * Frac(ft - d.lag);
      const double r = w * RectifiedSinCubed(theta, config_.rectify);
      const double amp = turning && sidestep_mask_[i] ? strength * d.amplitude : d.amplitude;
      e += d.eq == Drive::Eq::kEp ? amp * r : amp * (1.0 - r);
    }
    if (turning && bend_mask_[i]) e += bend;
    if (!std::isfinite(e)) throw std::logic_error("prescribed: non-finite activation");
    act[i] = std::clamp(e, 0.0, 1.0);
  }
}

void PrescribedController::Step(const Sensors& sensors, std::vector<double>& activations) {
  Evaluate(sensors.time_s, activations);
  time_s_ = sensors.time_s;
}

std::vector<uint8_t> PrescribedController::SaveState() const {
  std::vector<uint8_t> out(16);
  std::memcpy(out.data(), kMagic, 8);
  std::memcpy(out.data() + 8, &time_s_, 8);
  return out;
}

void PrescribedController::RestoreState(const std::vector<uint8_t>& state) {
  if (state.size() != 16 || std::memcmp(state.data(), kMagic, 8) != 0)
    throw std::invalid_argument("prescribed: malformed state (expected 16 bytes starting with "
                                "PRESCRB1, got " + std::to_string(state.size()) + " bytes)");
  double t;
  std::memcpy(&t, state.data() + 8, 8);
  if (!std::isfinite(t)) throw std::invalid_argument("prescribed: malformed state (time)");
  time_s_ = t;
}

ControllerGait PrescribedController::Gait() const {
  ControllerGait g;
  g.period_s = config_.frequency_Hz > 0 ? 1.0 / config_.frequency_Hz : 0.0;
  return g;
}

std::vector<std::pair<std::string, double>> PrescribedController::Telemetry() const {
  return {{"phase", Frac(config_.frequency_Hz * time_s_)},
          {"frequency_Hz", config_.frequency_Hz},
          {"turning", Turning(time_s_) ? 1.0 : 0.0}};
}

}  // namespace salamander::prescribed
