#pragma once
/// @file params.hpp  The prescribed plugin's declared parameters and their parsed form.
/// Phases are cycle fractions of delay ("lags"): a unit with phase 0.14 does everything 0.14
/// cycle later than one with phase 0, i.e. its theta = 2 pi (f t - phase) (docs/prescribed.md).
#include <array>
#include <string>
#include <vector>

#include "prescribed/pattern.hpp"
#include "salamander/plugin.hpp"
#include "salamander/plugin_api.h"

namespace salamander::prescribed {

inline constexpr size_t kNumAxial = 14;  ///< neck, trunk4..trunk0, tail7..tail0
inline constexpr size_t kNumLimbs = 4;   ///< lf, rf, lh, rh
inline constexpr std::array<const char*, kNumAxial> kAxialJoints = {
    "neck",  "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7",
    "tail6", "tail5",  "tail4",  "tail3",  "tail2",  "tail1",  "tail0"};
inline constexpr std::array<const char*, kNumLimbs> kLimbs = {"lf", "rf", "lh", "rh"};
inline constexpr std::array<const char*, 6> kLimbMuscles = {"protractor", "retractor", "abductor",
                                                            "adductor",   "extensor",  "flexor"};
/// Axial joints 1..5 are the trunk joints; 6..13 the tail.
inline bool IsTrunkJoint(size_t axial_index) { return axial_index >= 1 && axial_index <= 5; }
inline bool IsTailJoint(size_t axial_index) { return axial_index >= 6; }

enum class Gait { kWalking, kTrotting, kSwimming };
enum class TurnStrategy { kNone, kBend, kSidestep, kBoth };
enum class BendJoints { kAuto, kTrunk, kAxial };

Gait ParseGait(const std::string& s);
TurnStrategy ParseTurnStrategy(const std::string& s);
BendJoints ParseBendJoints(const std::string& s);
const char* GaitName(Gait g);

// Defaults are YAML text. Numbers: inclusive [min, max] (list elements too).
inline constexpr salamander_param_decl kPrescribedParams[] = {
    {"gait", SALAMANDER_PARAM_STRING, "", "walking", 0, 0,
     "walking | trotting | swimming: selects the default phase tables (phase params override)"},
    {"frequency_Hz", SALAMANDER_PARAM_DOUBLE, "Hz", "2.0", 0.01, 20.0,
     "one frequency f for every unit (2.0 = the paper's 500 ms cycle)"},
    {"onset_s", SALAMANDER_PARAM_DOUBLE, "s", "0.0", 0.0, 1e6,
     "start-up: ||sin^3|| is scaled by t / onset_s over [0, onset_s), so the gait grows out of "
     "the stance posture (Eq. 3 muscles at A, Eq. 2 muscles at their offset); 0 = off"},
    {"rectify", SALAMANDER_PARAM_STRING, "", "half", 0, 0,
     "||x|| of Eqs. 2-3: half = max(x, 0) (default), abs = |x|"},
    {"axial_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.005", 0.0, 1.0,
     "Eq. 2 amplitude A of the neck and trunk muscles (left and right)"},
    {"tail_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.005", 0.0, 1.0,
     "Eq. 2 amplitude A of the tail muscles (tail7..tail0)"},
    {"axial_amplitudes", SALAMANDER_PARAM_LIST, "1", "[]", 0.0, 1.0,
     "14 per-joint amplitudes (neck, trunk4..trunk0, tail7..tail0) replacing the two above; [] = unused"},
    {"axial_offset", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "tonic activation added to every axial muscle (both sides)"},
    {"axial_phases", SALAMANDER_PARAM_LIST, "cycle", "[]", -10.0, 10.0,
     "14 lags of the left axial muscles (neck..tail0) replacing the gait's table; right = left + 0.5"},
    {"axial_phase_offset", SALAMANDER_PARAM_DOUBLE, "cycle", "0.5", -1.0, 1.0,
     "lag added to every axial phase, i.e. the body wave's timing relative to the limbs (0.5: the "
     "left trunk muscles peak in the middle of the left fore limb's stance)"},
    {"swim_wave_cycles", SALAMANDER_PARAM_DOUBLE, "cycle", "1.0", 0.0, 5.0,
     "swimming table: total lag from the neck to tail0 (constant lag per joint, head leading)"},
    {"walk_hind_lag", SALAMANDER_PARAM_DOUBLE, "cycle", "0.14", 0.0, 0.5,
     "walking table: lag of each hind limb behind the trot pattern (and of trunk0 behind trunk4)"},
    {"limb_phases", SALAMANDER_PARAM_LIST, "cycle", "[]", -10.0, 10.0,
     "4 lags of the protractors (lf, rf, lh, rh) replacing the gait's table; [] = unused"},
    {"protractor_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.07", 0.0, 1.0,
     "Eq. 2 amplitude of the protractors (swing)"},
    {"retractor_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.07", 0.0, 1.0,
     "Eq. 3 amplitude of the retractors (stance)"},
    {"abductor_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.04", 0.0, 1.0,
     "Eq. 2 amplitude of the abductors (lift the foot)"},
    {"adductor_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.06", 0.0, 1.0,
     "Eq. 3 amplitude of the adductors (press the foot down)"},
    {"protractor_offset", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "tonic activation added to the protractors"},
    {"retractor_offset", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "tonic activation added to the retractors"},
    {"abductor_offset", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "tonic activation added to the abductors (longer swing)"},
    {"adductor_offset", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 1.0,
     "tonic activation added to the adductors"},
    {"fore_amplitude_scale", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 10.0,
     "multiplies the four limb-muscle amplitudes above on the fore limbs"},
    {"hind_amplitude_scale", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 10.0,
     "multiplies the four limb-muscle amplitudes above on the hind limbs"},
    {"abductor_lead", SALAMANDER_PARAM_DOUBLE, "cycle", "0.09", 0.0, 0.5,
     "the abductor/adductor pair leads its limb's protractor by this much (lifts the foot first)"},
    {"knee_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.25", 0.0, 1.0,
     "constant activation of every elbow/knee extensor and flexor (unless side-stepping)"},
    {"swim_retractor", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0,
     "swimming: constant retractor activation holding the limbs back (protractors at their offset)"},
    {"swim_limb_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0,
     "swimming: constant abductor and adductor activation"},
    {"swim_fore_abduction", SALAMANDER_PARAM_DOUBLE, "1", "0.0", -1.0, 1.0,
     "swimming: fore-limb abductor minus adductor (each swim_limb_tonic +- half of it, clamped): "
     "> 0 tilts the folded limbs' tips up, < 0 down (hydroplanes trimming the pitch)"},
    {"swim_hind_abduction", SALAMANDER_PARAM_DOUBLE, "1", "0.0", -1.0, 1.0,
     "swimming: the same for the hind limbs"},
    {"turn_strategy", SALAMANDER_PARAM_STRING, "", "none", 0, 0,
     "none | bend | sidestep | both"},
    {"turn_direction", SALAMANDER_PARAM_INT, "1", "1", -1.0, 1.0, "+1 turns left, -1 right"},
    {"turn_start_s", SALAMANDER_PARAM_DOUBLE, "s", "1.0", 0.0, 1e6,
     "the turn is stimulated in [turn_start_s, turn_start_s + turn_duration_s)"},
    {"turn_duration_s", SALAMANDER_PARAM_DOUBLE, "s", "3.0", 0.0, 1e6, "length of the turn stimulus"},
    {"turn_ramp_s", SALAMANDER_PARAM_DOUBLE, "s", "0.0", 0.0, 1e6,
     "bend_increment and sidestep_amplitude rise linearly over the first turn_ramp_s of the turn "
     "window and fall over its last turn_ramp_s (0 = a step)"},
    {"bend_increment", SALAMANDER_PARAM_DOUBLE, "1", "0.003", 0.0, 1.0,
     "bend: activation added to the turning side's axial muscles (result clamped to [0, 1])"},
    {"bend_joints", SALAMANDER_PARAM_STRING, "", "auto", 0, 0,
     "joints that get bend_increment: trunk (trunk4..trunk0), axial (all 14), auto = trunk on "
     "stepping gaits, axial when swimming"},
    {"sidestep_amplitude", SALAMANDER_PARAM_DOUBLE, "1", "0.05", 0.0, 1.0,
     "sidestep: amplitude of the fore-limb elbow extensor/flexor patterns (added to knee_tonic)"},
    {"sidestep_lead", SALAMANDER_PARAM_DOUBLE, "cycle", "0.08", 0.0, 0.5,
     "sidestep: the elbow patterns lead their leg's protractor by this much"},
};
inline constexpr size_t kNumPrescribedParams =
    sizeof(kPrescribedParams) / sizeof(kPrescribedParams[0]);

/// Every parameter, parsed and checked.
struct PrescribedConfig {
  Gait gait = Gait::kWalking;
  double frequency_Hz = 2.0;
  double onset_s = 0;
  Rectify rectify = Rectify::kHalf;
  double axial_amplitude = 0, tail_amplitude = 0;
  std::vector<double> axial_amplitudes;  // empty or 14
  double axial_offset = 0;
  std::vector<double> axial_phases;  // empty or 14
  double axial_phase_offset = 0;
  double swim_wave_cycles = 1.0;
  double walk_hind_lag = 0.14;
  std::vector<double> limb_phases;  // empty or 4
  double protractor_amplitude = 0, retractor_amplitude = 0, abductor_amplitude = 0,
         adductor_amplitude = 0;
  double protractor_offset = 0, retractor_offset = 0, abductor_offset = 0, adductor_offset = 0;
  double fore_amplitude_scale = 1, hind_amplitude_scale = 1;
  double abductor_lead = 0.09;
  double knee_tonic = 0.25;
  double swim_retractor = 0.5, swim_limb_tonic = 0.2;
  double swim_fore_abduction = 0, swim_hind_abduction = 0;
  TurnStrategy turn_strategy = TurnStrategy::kNone;
  int turn_direction = 1;
  double turn_start_s = 1.0, turn_duration_s = 3.0;
  double turn_ramp_s = 0;
  double bend_increment = 0;
  BendJoints bend_joints = BendJoints::kAuto;
  double sidestep_amplitude = 0, sidestep_lead = 0.08;

  bool bends() const { return turn_strategy == TurnStrategy::kBend || turn_strategy == TurnStrategy::kBoth; }
  bool sidesteps() const {
    return turn_strategy == TurnStrategy::kSidestep || turn_strategy == TurnStrategy::kBoth;
  }
};

/// Reads and checks every declared parameter. @throws std::invalid_argument naming the parameter.
PrescribedConfig ParseConfig(const PluginParams& params);

/// The gait's table of left-axial lags (neck..tail0), before axial_phase_offset.
std::array<double, kNumAxial> GaitAxialPhases(Gait gait, double walk_hind_lag,
                                              double swim_wave_cycles);
/// The gait's table of protractor lags (lf, rf, lh, rh).
std::array<double, kNumLimbs> GaitLimbPhases(Gait gait, double walk_hind_lag);

}  // namespace salamander::prescribed
