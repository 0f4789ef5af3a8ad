// controller.cpp -- the cpg controller: network -> muscle activations.
#include "cpg/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace salamander::cpg {

namespace {
enum LimbMuscle { kProtractor, kRetractor, kAbductor, kAdductor, kExtensor, kFlexor };
constexpr const char* kLimbMuscles[6] = {"protractor", "retractor", "abductor",
                                         "adductor",   "extensor",  "flexor"};
constexpr int AxialMuscle(int joint, bool left) { return 2 * joint + (left ? 0 : 1); }
constexpr int LimbMuscleIndex(int limb, int m) { return 2 * kNumAxial + 6 * limb + m; }

std::string Time(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g s", t);
  return buf;
}
}  // namespace

const std::vector<std::string>& MuscleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const char* j : kAxialJoints) {
      v.push_back(std::string(j) + "_left");
      v.push_back(std::string(j) + "_right");
    }
    for (const char* l : kLimbs)
      for (const char* m : kLimbMuscles) v.push_back(std::string(l) + "_" + m);
    return v;
  }();
  return names;
}

const std::vector<std::string>& FeedbackJointNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v(kAxialJoints.begin(), kAxialJoints.end());
    for (const char* l : kLimbs) v.push_back(std::string(l) + "_protraction");
    return v;
  }();
  return names;
}

CpgController::CpgController(const ControllerSetup& setup, const PluginParams& params)
    : opt_(ParseOptions(params)) {
  Init(setup);
}

CpgController::CpgController(const ControllerSetup& setup, const CpgOptions& options)
    : opt_(options) {
  Init(setup);
}

void CpgController::Init(const ControllerSetup& setup) {
  if (!(setup.control_step_s > 0) || !std::isfinite(setup.control_step_s))
    throw std::invalid_argument("cpg: control_step_s must be positive");
  dt_ = setup.control_step_s;

  // Muscles by name: every model muscle must be one the cpg drives, and every cpg muscle must
  // exist in the model.
  const auto& ours = MuscleNames();
  std::map<std::string, int> internal;
  for (int i = 0; i < kNumMuscles; ++i) internal[ours[i]] = i;
  slot_of_muscle_.assign(kNumMuscles, -1);
  for (std::size_t s = 0; s < setup.muscle_names.size(); ++s) {
    const std::string& name = setup.muscle_names[s];
    auto it = internal.find(name);
    if (it == internal.end())
      throw std::invalid_argument("cpg: the model's muscle '" + name +
                                  "' has no cpg output (expected the 52 salamander muscles)");
    if (slot_of_muscle_[it->second] >= 0)
      throw std::invalid_argument("cpg: muscle '" + name + "' is listed twice");
    slot_of_muscle_[it->second] = static_cast<int>(s);
  }
  for (int i = 0; i < kNumMuscles; ++i)
    if (slot_of_muscle_[i] < 0)
      throw std::invalid_argument("cpg: the model lacks muscle '" + ours[i] + "'");
  num_outputs_ = setup.muscle_names.size();

  joint_index_.clear();
  if (opt_.network.feedback == Feedback::kStretch && opt_.network.feedback_gain != 0.0) {
    for (const auto& j : FeedbackJointNames()) {
      auto it = std::find(setup.joint_names.begin(), setup.joint_names.end(), j);
      if (it == setup.joint_names.end())
        throw std::invalid_argument("cpg: stretch feedback needs joint '" + j +
                                    "', which the model lacks");
      joint_index_.push_back(static_cast<int>(it - setup.joint_names.begin()));
    }
  }

  net_ = std::make_unique<Network>(opt_.network, setup.seed);
  out_y_ = net_->state();
  out_t_ = net_->time();

  telemetry_names_ = {"drive_left", "drive_right", "frequency_Hz"};
  for (int i = 0; i < kNumOscillators; ++i) telemetry_names_.push_back("phase." + OscillatorName(i));
  for (int i = 0; i < kNumOscillators; ++i) telemetry_names_.push_back("amp." + OscillatorName(i));
}

SensorInput CpgController::Input(const Sensors& s) const {
  SensorInput in;
  if (!joint_index_.empty()) {
    for (std::size_t k = 0; k < joint_index_.size(); ++k) {
      const auto idx = static_cast<std::size_t>(joint_index_[k]);
      if (idx >= s.joint_angle_rad.size())
        throw std::invalid_argument("cpg: sensors carry " + std::to_string(s.joint_angle_rad.size()) +
                                    " joint angles; stretch feedback needs joint '" +
                                    FeedbackJointNames()[k] + "'");
      const double a = s.joint_angle_rad[idx];
      if (!std::isfinite(a))
        throw std::invalid_argument("cpg: non-finite angle of joint '" + FeedbackJointNames()[k] + "'");
      if (k < static_cast<std::size_t>(kNumAxial)) in.axial_angle_rad[k] = a;
      else in.protraction_rad[k - kNumAxial] = a;
    }
  }
  for (int l = 0; l < kNumLimbs; ++l) in.foot_down[l] = s.foot_down[l] ? 1.0 : 0.0;
  return in;
}

std::array<double, kNumMuscles> CpgController::Activations(const std::array<double, kNumStates>& y,
                                                           double t) const {
  const OutputOptions& o = opt_.output;
  const NetworkOptions& n = opt_.network;
  std::array<double, kNumMuscles> e{};
  auto clamp01 = [](double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); };
  auto x = [&](int i) { return std::max(0.0, y[kNumOscillators + i]) * (1.0 + std::cos(y[i])); };
  for (int j = 0; j < kNumAxial; ++j) {
    const double g = j < kNumForeGirdle ? o.gain_axial : o.gain_tail;
    e[AxialMuscle(j, true)] = clamp01(g * x(BodyLeft(j)));
    e[AxialMuscle(j, false)] = clamp01(g * x(BodyRight(j)));
  }
  const double lead = kTwoPi * o.abductor_lead;
  auto burst = [](double th) {
    const double c = std::max(0.0, std::cos(th));
    return c * c * c;
  };
  for (int l = 0; l < kNumLimbs; ++l) {
    const int i = LimbOscillator(l);
    const double r = std::max(0.0, y[kNumOscillators + i]);
    const double th = y[i];
    const double d = net_->Drive(IsLeftLimb(l), t);
    const bool stepping = n.limb.Active(d);
    const bool swimming = !stepping && n.body.Active(d);
    const bool on = stepping || swimming;
    const double fold = swimming ? o.fold_retractor : 0.0;
    const double scale = IsForeLimb(l) ? o.fore_limb_scale : o.hind_limb_scale;
    double abd = on ? o.abductor_tonic : 0.0, add = on ? o.adductor_tonic : 0.0;
    if (swimming && o.swim_abductor >= 0.0) abd = o.swim_abductor;
    if (swimming && o.swim_adductor >= 0.0) add = o.swim_adductor;
    if (o.limb_burst) {
      // Eqs. 2-3 in the CPG's phase: the Eq. 2 muscle bursts around theta = 0 (abductor:
      // theta = -lead), the Eq. 3 muscle holds g R and drops by the same burst g r b, so at
      // r = R it is g R (1 - b): stance posture from the start, the rhythm growing with r.
      const double R = n.limb.R(d);
      const double bp = burst(th), ba = burst(th + lead);
      const double gp = scale * o.gain_limb, gab = scale * o.gain_abductor,
                   gad = scale * o.gain_adductor;
      e[LimbMuscleIndex(l, kProtractor)] = clamp01(gp * r * bp);
      e[LimbMuscleIndex(l, kRetractor)] = clamp01(gp * (R - r * bp) + fold);
      e[LimbMuscleIndex(l, kAbductor)] = clamp01(abd + gab * r * ba);
      e[LimbMuscleIndex(l, kAdductor)] = clamp01(add + gad * (R - r * ba));
    } else {
      const double g = scale * o.gain_limb;
      e[LimbMuscleIndex(l, kProtractor)] = clamp01(g * r * (1.0 + std::cos(th)));
      e[LimbMuscleIndex(l, kRetractor)] = clamp01(g * r * (1.0 - std::cos(th)) + fold);
      e[LimbMuscleIndex(l, kAbductor)] = clamp01(abd + g * r * (1.0 + std::cos(th + lead)));
      e[LimbMuscleIndex(l, kAdductor)] = clamp01(add + g * r * (1.0 - std::cos(th + lead)));
    }
    double ext = on ? o.extensor_tonic : 0.0, flx = on ? o.flexor_tonic : 0.0;
    if (stepping && IsForeLimb(l) && o.gain_sidestep != 0.0) {
      // Side-stepping (the prescribed plugin's elbow turn) scaled by the drive difference:
      // turning-side elbow extends in swing (Eq. 2 shape) and flexes in stance (Eq. 3 shape),
      // the other elbow the reverse.
      const double s = o.gain_sidestep * (net_->Drive(true, t) - net_->Drive(false, t));
      const bool turning_side = (s > 0) == IsLeftLimb(l);
      const double R = n.limb.R(d), b = burst(th + kTwoPi * o.sidestep_lead);
      const double eq2 = std::fabs(s) * r * b, eq3 = std::fabs(s) * std::max(0.0, R - r * b);
      ext += turning_side ? eq2 : eq3;
      flx += turning_side ? eq3 : eq2;
    }
    e[LimbMuscleIndex(l, kExtensor)] = clamp01(ext);
    e[LimbMuscleIndex(l, kFlexor)] = clamp01(flx);
  }
  return e;
}

void CpgController::Step(const Sensors& s, std::vector<double>& act) {
  const double t = s.time_s;
  if (!std::isfinite(t)) throw std::invalid_argument("cpg: non-finite sensor time");
  if (act.size() != num_outputs_)
    throw std::length_error("cpg: " + std::to_string(act.size()) + " activation slots, expected " +
                            std::to_string(num_outputs_));
  const SensorInput in = Input(s);
  if (!net_->anchored()) {
    net_->Anchor(t);  // the first tick (after construction or Reset) defines the start time
  } else {
    const double tol = 1e-9 * std::max(1.0, std::fabs(t));
    if (t < net_->time() - tol)
      throw std::runtime_error("cpg: Step() at t = " + Time(t) + " but the network is already at " +
                               Time(net_->time()) + " (time went backwards; RestoreState first)");
    if (t > net_->time() + tol) net_->Advance(t, in);  // skipped ticks: catch up, input held
  }
  out_y_ = net_->state();
  out_t_ = t;
  const auto e = Activations(out_y_, t);
  for (int i = 0; i < kNumMuscles; ++i) {
    if (!std::isfinite(e[i]))
      throw std::runtime_error("cpg: non-finite activation of muscle '" + MuscleNames()[i] +
                               "' at t = " + Time(t));
    act[static_cast<std::size_t>(slot_of_muscle_[i])] = e[i];
  }
  net_->Advance(t + dt_, in);
}

void CpgController::Reset() {
  net_->Reset();
  out_y_ = net_->state();
  out_t_ = net_->time();
}

std::vector<uint8_t> CpgController::SaveState() const { return net_->Save(); }

void CpgController::RestoreState(const std::vector<uint8_t>& state) {
  net_->Restore(state);
  out_y_ = net_->state();
  out_t_ = net_->time();
}

double CpgController::FrequencyHz(double t) const {
  double sum = 0;
  int n = 0;
  for (int l = 0; l < kNumLimbs; ++l) {
    const int i = LimbOscillator(l);
    if (opt_.network.limb.Active(net_->DriveOf(i, t))) {
      sum += net_->Nu(i, t);
      ++n;
    }
  }
  if (n > 0) return sum / n;
  for (int i = 0; i < kNumBody; ++i) {
    if (opt_.network.body.Active(net_->DriveOf(i, t))) {
      sum += net_->Nu(i, t);
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

ControllerGait CpgController::Gait() const {
  ControllerGait g;
  const double f = FrequencyHz(out_t_);
  g.period_s = f > 0 ? 1.0 / f : 0.0;
  g.drive = 0.5 * (net_->Drive(true, out_t_) + net_->Drive(false, out_t_));
  // Above the limb oscillators' saturation the limbs stop and the body swims (Ijspeert 2007).
  g.drive_threshold = opt_.network.limb.d_high;
  return g;
}

std::vector<std::pair<std::string, double>> CpgController::Telemetry() const {
  std::vector<std::pair<std::string, double>> v;
  v.reserve(telemetry_names_.size());
  std::size_t k = 0;
  v.emplace_back(telemetry_names_[k++], net_->Drive(true, out_t_));
  v.emplace_back(telemetry_names_[k++], net_->Drive(false, out_t_));
  v.emplace_back(telemetry_names_[k++], FrequencyHz(out_t_));
  for (int i = 0; i < kNumOscillators; ++i) {
    double ph = std::fmod(out_y_[i], kTwoPi);
    if (ph < 0) ph += kTwoPi;
    v.emplace_back(telemetry_names_[k++], ph);
  }
  for (int i = 0; i < kNumOscillators; ++i)
    v.emplace_back(telemetry_names_[k++], out_y_[kNumOscillators + i]);
  return v;
}

}  // namespace salamander::cpg
