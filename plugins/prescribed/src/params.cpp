// params.cpp -- parsing of the prescribed plugin's parameters and the gait phase tables.
#include "prescribed/params.hpp"

#include <cmath>
#include <stdexcept>

namespace salamander::prescribed {

Gait ParseGait(const std::string& s) {
  if (s == "walking") return Gait::kWalking;
  if (s == "trotting") return Gait::kTrotting;
  if (s == "swimming") return Gait::kSwimming;
  throw std::invalid_argument("prescribed: gait must be walking, trotting or swimming, got '" + s +
                              "'");
}

const char* GaitName(Gait g) {
  switch (g) {
    case Gait::kWalking: return "walking";
    case Gait::kTrotting: return "trotting";
    case Gait::kSwimming: return "swimming";
  }
  return "?";
}

TurnStrategy ParseTurnStrategy(const std::string& s) {
  if (s == "none") return TurnStrategy::kNone;
  if (s == "bend") return TurnStrategy::kBend;
  if (s == "sidestep") return TurnStrategy::kSidestep;
  if (s == "both") return TurnStrategy::kBoth;
  throw std::invalid_argument(
      "prescribed: turn_strategy must be none, bend, sidestep or both, got '" + s + "'");
}

BendJoints ParseBendJoints(const std::string& s) {
  if (s == "auto") return BendJoints::kAuto;
  if (s == "trunk") return BendJoints::kTrunk;
  if (s == "axial") return BendJoints::kAxial;
  throw std::invalid_argument("prescribed: bend_joints must be auto, trunk or axial, got '" + s +
                              "'");
}

namespace {

const salamander_param_decl& Decl(const std::string& name) {
  for (const auto& d : kPrescribedParams)
    if (name == d.name) return d;
  throw std::logic_error("prescribed: undeclared parameter '" + name + "'");
}

// The host validates ranges already; checking again keeps direct C++ users honest.
double Num(const PluginParams& p, const std::string& name) {
  const auto& d = Decl(name);
  const double v = p.Number(name);
  if (!std::isfinite(v) || v < d.min || v > d.max)
    throw std::invalid_argument("prescribed: parameter '" + name + "' = " + std::to_string(v) +
                                " is outside [" + std::to_string(d.min) + ", " +
                                std::to_string(d.max) + "]");
  return v;
}

std::vector<double> List(const PluginParams& p, const std::string& name, size_t n) {
  const auto& d = Decl(name);
  std::vector<double> v = p.List(name);
  if (!v.empty() && v.size() != n)
    throw std::invalid_argument("prescribed: parameter '" + name + "' needs " + std::to_string(n) +
                                " values (or [] for the gait's table), got " +
                                std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x) || x < d.min || x > d.max)
      throw std::invalid_argument("prescribed: an element of '" + name + "' is outside [" +
                                  std::to_string(d.min) + ", " + std::to_string(d.max) + "]");
  return v;
}

}  // namespace

PrescribedConfig ParseConfig(const PluginParams& p) {
  PrescribedConfig c;
  c.gait = ParseGait(p.Text("gait"));
  c.frequency_Hz = Num(p, "frequency_Hz");
  c.onset_s = Num(p, "onset_s");
  c.rectify = ParseRectify(p.Text("rectify"));
  c.axial_amplitude = Num(p, "axial_amplitude");
  c.tail_amplitude = Num(p, "tail_amplitude");
  c.axial_amplitudes = List(p, "axial_amplitudes", kNumAxial);
  c.axial_offset = Num(p, "axial_offset");
  c.axial_phases = List(p, "axial_phases", kNumAxial);
  c.axial_phase_offset = Num(p, "axial_phase_offset");
  c.swim_wave_cycles = Num(p, "swim_wave_cycles");
  c.walk_hind_lag = Num(p, "walk_hind_lag");
  c.limb_phases = List(p, "limb_phases", kNumLimbs);
  c.protractor_amplitude = Num(p, "protractor_amplitude");
  c.retractor_amplitude = Num(p, "retractor_amplitude");
  c.abductor_amplitude = Num(p, "abductor_amplitude");
  c.adductor_amplitude = Num(p, "adductor_amplitude");
  c.protractor_offset = Num(p, "protractor_offset");
  c.retractor_offset = Num(p, "retractor_offset");
  c.abductor_offset = Num(p, "abductor_offset");
  c.adductor_offset = Num(p, "adductor_offset");
  c.fore_amplitude_scale = Num(p, "fore_amplitude_scale");
  c.hind_amplitude_scale = Num(p, "hind_amplitude_scale");
  c.abductor_lead = Num(p, "abductor_lead");
  c.knee_tonic = Num(p, "knee_tonic");
  c.swim_retractor = Num(p, "swim_retractor");
  c.swim_limb_tonic = Num(p, "swim_limb_tonic");
  c.swim_fore_abduction = Num(p, "swim_fore_abduction");
  c.swim_hind_abduction = Num(p, "swim_hind_abduction");
  c.turn_strategy = ParseTurnStrategy(p.Text("turn_strategy"));
  const double dir = Num(p, "turn_direction");
  if (dir != 1.0 && dir != -1.0)
    throw std::invalid_argument("prescribed: turn_direction must be +1 (left) or -1 (right), got " +
                                std::to_string(dir));
  c.turn_direction = static_cast<int>(dir);
  c.turn_start_s = Num(p, "turn_start_s");
  c.turn_duration_s = Num(p, "turn_duration_s");
  c.turn_ramp_s = Num(p, "turn_ramp_s");
  c.bend_increment = Num(p, "bend_increment");
  c.bend_joints = ParseBendJoints(p.Text("bend_joints"));
  c.sidestep_amplitude = Num(p, "sidestep_amplitude");
  c.sidestep_lead = Num(p, "sidestep_lead");
  if (c.gait == Gait::kSwimming && c.sidesteps())
    throw std::invalid_argument(
        "prescribed: turn_strategy '" + p.Text("turn_strategy") +
        "' side-steps with the fore limbs; the swimming gait can only bend");
  return c;
}

std::array<double, kNumAxial> GaitAxialPhases(Gait gait, double walk_hind_lag,
                                              double swim_wave_cycles) {
  std::array<double, kNumAxial> ph{};
  switch (gait) {
    case Gait::kTrotting:
      // Standing wave: trunk joints in phase, tail and neck in antiphase.
      ph[0] = 0.5;
      for (size_t i = 1; i <= 5; ++i) ph[i] = 0.0;
      for (size_t i = 6; i < kNumAxial; ++i) ph[i] = 0.5;
      break;
    case Gait::kWalking:
      // As trotting, but a travelling wave between the girdles: trunk4 (fore girdle) at 0,
      // trunk0 (hind girdle) at walk_hind_lag, the tail half a cycle after trunk0, and the
      // neck in phase with the tail.
      for (size_t i = 1; i <= 5; ++i) ph[i] = walk_hind_lag * static_cast<double>(i - 1) / 4.0;
      for (size_t i = 6; i < kNumAxial; ++i) ph[i] = walk_hind_lag + 0.5;
      ph[0] = walk_hind_lag + 0.5;
      break;
    case Gait::kSwimming:
      // One travelling wave, head leading: constant lag, neck -> tail0 totals swim_wave_cycles.
      for (size_t i = 0; i < kNumAxial; ++i)
        ph[i] = swim_wave_cycles * static_cast<double>(i) / static_cast<double>(kNumAxial - 1);
      break;
  }
  return ph;
}

std::array<double, kNumLimbs> GaitLimbPhases(Gait gait, double walk_hind_lag) {
  // Diagonal limbs in phase, adjacent limbs (ipsi- and contralateral) half a cycle apart;
  // walking delays each hind limb by walk_hind_lag. (Unused when swimming.)
  if (gait == Gait::kWalking) return {0.0, 0.5, 0.5 + walk_hind_lag, walk_hind_lag};
  return {0.0, 0.5, 0.5, 0.0};
}

}  // namespace salamander::prescribed
