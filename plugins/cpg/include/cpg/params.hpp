#pragma once
/// @file params.hpp  The cpg plugin's declared parameters (validated by the host against the
/// config's `controller.cpg:` block) and their conversion into options.
#include <map>
#include <string>
#include <vector>

#include "cpg/network.hpp"
#include "salamander/plugin.hpp"
#include "salamander/plugin_api.h"

namespace salamander::cpg {

/// How network outputs become muscle activations (docs/cpg.md, "Outputs").
struct OutputOptions {
  double gain_axial = 0.08;     ///< axial activation = gain_axial * x (x in [0, 2 R])
  double gain_limb = 0.4;       ///< limb flexor-pair activation = gain_limb * r (1 +- cos)
  double abductor_lead = 0.09;  ///< cycles by which the abductor leads the protractor
  double extensor_tonic = 0.3;  ///< knee/elbow extensor while the network is on
  double flexor_tonic = 0.3;    ///< knee/elbow flexor while the network is on
  double abductor_tonic = 0.2;  ///< added to the abductor while the network is on
  double adductor_tonic = 0.3;  ///< added to the adductor while the network is on
  double fold_retractor = 0.6;  ///< retractor activation folding the limbs back when swimming
  /// Limb pattern: false = cosine (gain r (1 +- cos)), true = burst (Eqs. 2-3 of Harischandra
  /// et al. 2010 in the CPG's phase: b = max(cos, 0)^3; Eq. 2 muscle g r b, Eq. 3 muscle
  /// g (R - r b)).
  bool limb_burst = false;
  double gain_tail = 0.08;       ///< tail7..tail0 activation = gain_tail * x (neck, trunk: gain_axial)
  double gain_abductor = 0.4;    ///< burst pattern: abductor g (gain of r b(theta + lead))
  double gain_adductor = 0.4;    ///< burst pattern: adductor g (R - r b(theta + lead))
  double fore_limb_scale = 1.0;  ///< multiplies the rhythmic limb terms of the fore limbs
  double hind_limb_scale = 1.0;  ///< ... and of the hind limbs
  double gain_sidestep = 0.0;    ///< elbow side-step pattern amplitude per unit (d_left - d_right) and r
  double sidestep_lead = 0.08;   ///< cycles by which the elbow pattern leads the protractor
  double swim_abductor = -1.0;   ///< swimming: abductor activation (< 0: abductor_tonic)
  double swim_adductor = -1.0;   ///< swimming: adductor activation (< 0: adductor_tonic)
};

struct CpgOptions {
  NetworkOptions network;
  OutputOptions output;
};

// Defaults are YAML text and must equal the defaults of NetworkOptions/OutputOptions (a test
// checks that). Numbers: inclusive [min, max].
inline constexpr salamander_param_decl kCpgParams[] = {
    {"drive_left", SALAMANDER_PARAM_DOUBLE, "1", "2.0", 0.0, 10.0,
     "descending drive, left body oscillators and lf/lh: 1-3 stepping, (3,5] swimming, else off"},
    {"drive_right", SALAMANDER_PARAM_DOUBLE, "1", "2.0", 0.0, 10.0,
     "descending drive, right body oscillators and rf/rh"},
    {"drive_ramp_start_s", SALAMANDER_PARAM_DOUBLE, "s", "0.0", 0.0, 1e6,
     "start of a linear drive ramp (active only when drive_ramp_end_s > drive_ramp_start_s)"},
    {"drive_ramp_end_s", SALAMANDER_PARAM_DOUBLE, "s", "0.0", 0.0, 1e6,
     "end of the drive ramp; both sides then hold drive_ramp_to"},
    {"drive_ramp_to", SALAMANDER_PARAM_DOUBLE, "1", "4.0", 0.0, 10.0,
     "drive reached by both sides at drive_ramp_end_s"},
    {"body_c_nu1", SALAMANDER_PARAM_DOUBLE, "Hz", "0.2", -10.0, 10.0,
     "body oscillators: nu = body_c_nu1 d + body_c_nu0"},
    {"body_c_nu0", SALAMANDER_PARAM_DOUBLE, "Hz", "0.3", -10.0, 10.0, "body frequency offset"},
    {"body_c_R1", SALAMANDER_PARAM_DOUBLE, "1", "0.065", -10.0, 10.0,
     "body oscillators: R = body_c_R1 d + body_c_R0"},
    {"body_c_R0", SALAMANDER_PARAM_DOUBLE, "1", "0.196", -10.0, 10.0, "body amplitude offset"},
    {"body_d_low", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 10.0,
     "body oscillators are off (nu = R = 0) below this drive"},
    {"body_d_high", SALAMANDER_PARAM_DOUBLE, "1", "5.0", 0.0, 10.0,
     "body oscillators are off above this drive"},
    {"limb_c_nu1", SALAMANDER_PARAM_DOUBLE, "Hz", "0.2", -10.0, 10.0,
     "limb oscillators: nu = limb_c_nu1 d + limb_c_nu0"},
    {"limb_c_nu0", SALAMANDER_PARAM_DOUBLE, "Hz", "0.0", -10.0, 10.0, "limb frequency offset"},
    {"limb_c_R1", SALAMANDER_PARAM_DOUBLE, "1", "0.131", -10.0, 10.0,
     "limb oscillators: R = limb_c_R1 d + limb_c_R0"},
    {"limb_c_R0", SALAMANDER_PARAM_DOUBLE, "1", "0.131", -10.0, 10.0, "limb amplitude offset"},
    {"limb_d_low", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 10.0,
     "limb oscillators are off below this drive"},
    {"limb_d_high", SALAMANDER_PARAM_DOUBLE, "1", "3.0", 0.0, 10.0,
     "limb oscillators are off above this drive (swimming: limbs folded back)"},
    {"amplitude_rate", SALAMANDER_PARAM_DOUBLE, "1/s", "20.0", 0.1, 1000.0,
     "a in r'' = a (a/4 (R - r) - r'), critically damped, time constant 2/a"},
    {"w_body", SALAMANDER_PARAM_DOUBLE, "1/s", "10.0", 0.0, 1000.0,
     "coupling weight between same-side body neighbours"},
    {"w_contra", SALAMANDER_PARAM_DOUBLE, "1/s", "10.0", 0.0, 1000.0,
     "coupling weight between the left and right oscillators of a joint (bias pi)"},
    {"w_limb", SALAMANDER_PARAM_DOUBLE, "1/s", "10.0", 0.0, 1000.0,
     "coupling weight between adjacent limbs (bias pi; diagonal limbs lock in phase)"},
    {"w_limb_body", SALAMANDER_PARAM_DOUBLE, "1/s", "30.0", 0.0, 1000.0,
     "one-way weight limb -> same-side body oscillators of its girdle"},
    {"w_body_far", SALAMANDER_PARAM_DOUBLE, "1/s", "1.0", 0.0, 1000.0,
     "weight between same-side body oscillators 2..13 joints apart (bias: that many body_phase_lag); "
     "locks the travelling wave within ~2 s (0 = neighbours only)"},
    {"body_phase_lag", SALAMANDER_PARAM_DOUBLE, "rad", "0.44879895051282759", -3.15, 3.15,
     "phase lag per axial joint, head leads (default 2 pi / 14: one wave per body)"},
    {"limb_body_phase_bias", SALAMANDER_PARAM_DOUBLE, "rad", "3.1415926535897931", -6.3, 6.3,
     "theta_limb - theta_body at lock (same side, own girdle); pi: body side antiphase to limb"},
    {"gain_axial", SALAMANDER_PARAM_DOUBLE, "1", "0.08", 0.0, 0.95,
     "axial activation = gain_axial x; x <= 2 R(5) = 1.042, so <= 0.95 keeps E in [0, 1]"},
    {"gain_limb", SALAMANDER_PARAM_DOUBLE, "1", "0.4", 0.0, 0.95,
     "limb rhythmic activation = gain_limb r (1 +- cos); x_limb <= 2 R(3) = 1.048"},
    {"abductor_lead", SALAMANDER_PARAM_DOUBLE, "cycle", "0.09", -0.5, 0.5,
     "fraction of a cycle by which the abductor (foot lift) leads the protractor"},
    {"extensor_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.3", 0.0, 1.0,
     "tonic knee/elbow extensor activation while the network is on"},
    {"flexor_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.3", 0.0, 1.0,
     "tonic knee/elbow flexor activation while the network is on"},
    {"abductor_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.2", 0.0, 1.0,
     "tonic activation added to the abductor (foot lift) while the network is on"},
    {"adductor_tonic", SALAMANDER_PARAM_DOUBLE, "1", "0.3", 0.0, 1.0,
     "tonic activation added to the adductor while the network is on (> abductor: holds the body up)"},
    {"fold_retractor", SALAMANDER_PARAM_DOUBLE, "1", "0.6", 0.0, 1.0,
     "retractor activation that folds the limbs back while swimming (limbs off, body on)"},
    {"limb_pattern", SALAMANDER_PARAM_STRING, "", "cosine", 0.0, 0.0,
     "limb muscles from the limb phase: cosine (gain r (1 +- cos)) | burst (Eqs. 2-3 shape: "
     "b = max(cos, 0)^3, protractor g r b, retractor g (R - r b); docs/cpg.md)"},
    {"gain_tail", SALAMANDER_PARAM_DOUBLE, "1", "0.08", 0.0, 0.95,
     "tail7..tail0 axial activation = gain_tail x (neck and trunk use gain_axial)"},
    {"gain_abductor", SALAMANDER_PARAM_DOUBLE, "1", "0.4", 0.0, 0.95,
     "burst pattern: abductor = abductor_tonic + gain_abductor r b(theta + lead)"},
    {"gain_adductor", SALAMANDER_PARAM_DOUBLE, "1", "0.4", 0.0, 0.95,
     "burst pattern: adductor = adductor_tonic + gain_adductor (R - r b(theta + lead))"},
    {"fore_limb_scale", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 2.0,
     "multiplies the rhythmic (gain) terms of the fore-limb muscles"},
    {"hind_limb_scale", SALAMANDER_PARAM_DOUBLE, "1", "1.0", 0.0, 2.0,
     "multiplies the rhythmic (gain) terms of the hind-limb muscles"},
    {"gain_sidestep", SALAMANDER_PARAM_DOUBLE, "1", "0.0", 0.0, 2.0,
     "stepping: fore-limb elbow side-step pattern s = gain_sidestep (d_left - d_right), turning-side "
     "extensor + |s| r b, flexor + |s| (R - r b), the other elbow reversed (0 = off; docs/cpg.md)"},
    {"sidestep_lead", SALAMANDER_PARAM_DOUBLE, "cycle", "0.08", -0.5, 0.5,
     "fraction of a cycle by which the elbow side-step pattern leads the protractor"},
    {"swim_abductor", SALAMANDER_PARAM_DOUBLE, "1", "-1.0", -1.0, 1.0,
     "abductor activation of the folded limbs while swimming (< 0: abductor_tonic)"},
    {"swim_adductor", SALAMANDER_PARAM_DOUBLE, "1", "-1.0", -1.0, 1.0,
     "adductor activation of the folded limbs while swimming (< 0: adductor_tonic)"},
    {"feedback_kind", SALAMANDER_PARAM_STRING, "", "none", 0.0, 0.0,
     "sensory feedback: none | stretch (joint angles) | contact (foot load brakes swing)"},
    {"feedback_gain", SALAMANDER_PARAM_DOUBLE, "1/s", "0.0", 0.0, 1000.0,
     "feedback gain k (rad/s per rad for stretch, rad/s for contact); 0 = off"},
    {"integrator", SALAMANDER_PARAM_STRING, "", "adams", 0.0, 0.0,
     "CVODE method: adams (fixed-point iteration) | bdf (Newton, dense linear solver)"},
    {"rtol", SALAMANDER_PARAM_DOUBLE, "1", "1.0e-6", 0.0, 1.0,
     "CVODE relative tolerance (phases use a fixed 1 rad scale)"},
    {"atol", SALAMANDER_PARAM_DOUBLE, "1", "1.0e-8", 0.0, 1.0, "CVODE absolute tolerance"},
    {"max_steps", SALAMANDER_PARAM_INT, "1", "5000", 1.0, 1e9,
     "CVODE internal steps allowed per control tick before CV_TOO_MUCH_WORK"},
    {"restart_each_tick", SALAMANDER_PARAM_BOOL, "", "false", 0.0, 1.0,
     "false: one CVODE run, restore re-inits at the snapshot and resumes to tolerance, not bit "
     "for bit; true: CVodeReInit every tick, bit-identical resume, slower"},
};
inline constexpr std::size_t kNumCpgParams = sizeof(kCpgParams) / sizeof(kCpgParams[0]);

/// Reads options from validated parameters; parameters that are absent keep their defaults.
/// @throws std::invalid_argument on an unknown integrator/feedback_kind or inconsistent ranges.
CpgOptions ParseOptions(const PluginParams& params);

/// Parameter values built from a declaration table's YAML defaults, with overrides: what a host
/// hands to create(). Used by tests and by programs that drive the controller directly.
class ParamValues {
 public:
  explicit ParamValues(const salamander_param_decl* decls = kCpgParams,
                       std::size_t n = kNumCpgParams);
  ParamValues& Set(const std::string& name, double value);
  ParamValues& Set(const std::string& name, const std::string& text);
  ParamValues& Set(const std::string& name, const char* text) { return Set(name, std::string(text)); }
  /// Valid until the next Set().
  const salamander_param_value* data();
  std::size_t size() const { return entries_.size(); }
  PluginParams Build() { return PluginParams(data(), size()); }

 private:
  struct Entry {
    std::string name;
    salamander_param_type type;
    double number = 0;
    std::string text;
  };
  Entry& Find(const std::string& name);
  std::vector<Entry> entries_;
  std::vector<salamander_param_value> values_;
};

}  // namespace salamander::cpg
