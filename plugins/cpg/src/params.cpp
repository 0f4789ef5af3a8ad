// params.cpp -- parameter parsing for the cpg controller.
#include "cpg/params.hpp"

#include <cstdlib>
#include <stdexcept>

namespace salamander::cpg {

CpgOptions ParseOptions(const PluginParams& p) {
  CpgOptions o;
  NetworkOptions& n = o.network;
  OutputOptions& out = o.output;
  auto num = [&](const char* name, double& field) {
    if (p.Has(name)) field = p.Number(name);
  };
  num("drive_left", n.drive_left);
  num("drive_right", n.drive_right);
  num("drive_ramp_start_s", n.ramp_start_s);
  num("drive_ramp_end_s", n.ramp_end_s);
  num("drive_ramp_to", n.ramp_to);
  num("body_c_nu1", n.body.c_nu1);
  num("body_c_nu0", n.body.c_nu0);
  num("body_c_R1", n.body.c_R1);
  num("body_c_R0", n.body.c_R0);
  num("body_d_low", n.body.d_low);
  num("body_d_high", n.body.d_high);
  num("limb_c_nu1", n.limb.c_nu1);
  num("limb_c_nu0", n.limb.c_nu0);
  num("limb_c_R1", n.limb.c_R1);
  num("limb_c_R0", n.limb.c_R0);
  num("limb_d_low", n.limb.d_low);
  num("limb_d_high", n.limb.d_high);
  num("amplitude_rate", n.amplitude_rate);
  num("w_body", n.w_body);
  num("w_contra", n.w_contra);
  num("w_limb", n.w_limb);
  num("w_limb_body", n.w_limb_body);
  num("w_body_far", n.w_body_far);
  num("body_phase_lag", n.body_phase_lag);
  num("limb_body_phase_bias", n.limb_body_phase_bias);
  num("feedback_gain", n.feedback_gain);
  num("rtol", n.rtol);
  num("atol", n.atol);
  if (p.Has("max_steps")) n.max_steps = static_cast<long>(p.Number("max_steps"));
  if (p.Has("restart_each_tick")) n.restart_each_tick = p.Bool("restart_each_tick");
  if (p.Has("feedback_kind")) {
    const std::string k = p.Text("feedback_kind");
    if (k == "none") n.feedback = Feedback::kNone;
    else if (k == "stretch") n.feedback = Feedback::kStretch;
    else if (k == "contact") n.feedback = Feedback::kContact;
    else throw std::invalid_argument("cpg: feedback_kind '" + k + "' is not none, stretch or contact");
  }
  if (p.Has("integrator")) {
    const std::string k = p.Text("integrator");
    if (k == "adams") n.integrator = Integrator::kAdams;
    else if (k == "bdf") n.integrator = Integrator::kBdf;
    else throw std::invalid_argument("cpg: integrator '" + k + "' is not adams or bdf");
  }
  num("gain_axial", out.gain_axial);
  num("gain_limb", out.gain_limb);
  num("abductor_lead", out.abductor_lead);
  num("extensor_tonic", out.extensor_tonic);
  num("flexor_tonic", out.flexor_tonic);
  num("abductor_tonic", out.abductor_tonic);
  num("adductor_tonic", out.adductor_tonic);
  num("fold_retractor", out.fold_retractor);
  num("gain_tail", out.gain_tail);
  num("gain_abductor", out.gain_abductor);
  num("gain_adductor", out.gain_adductor);
  num("fore_limb_scale", out.fore_limb_scale);
  num("hind_limb_scale", out.hind_limb_scale);
  num("gain_sidestep", out.gain_sidestep);
  num("sidestep_lead", out.sidestep_lead);
  num("swim_abductor", out.swim_abductor);
  num("swim_adductor", out.swim_adductor);
  if (p.Has("limb_pattern")) {
    const std::string k = p.Text("limb_pattern");
    if (k == "cosine") out.limb_burst = false;
    else if (k == "burst") out.limb_burst = true;
    else throw std::invalid_argument("cpg: limb_pattern '" + k + "' is not cosine or burst");
  }
  if (n.body.d_low > n.body.d_high)
    throw std::invalid_argument("cpg: body_d_low exceeds body_d_high");
  if (n.limb.d_low > n.limb.d_high)
    throw std::invalid_argument("cpg: limb_d_low exceeds limb_d_high");
  return o;
}

ParamValues::ParamValues(const salamander_param_decl* decls, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    Entry e;
    e.name = decls[i].name;
    e.type = decls[i].type;
    const std::string def = decls[i].default_value ? decls[i].default_value : "";
    switch (e.type) {
      case SALAMANDER_PARAM_DOUBLE:
      case SALAMANDER_PARAM_INT:
        e.number = std::strtod(def.c_str(), nullptr);
        break;
      case SALAMANDER_PARAM_BOOL:
        e.number = (def == "true" || def == "1") ? 1.0 : 0.0;
        break;
      case SALAMANDER_PARAM_STRING:
        e.text = def;
        break;
      case SALAMANDER_PARAM_LIST:
        throw std::invalid_argument("ParamValues: list parameters are not supported");
    }
    entries_.push_back(std::move(e));
  }
}

ParamValues::Entry& ParamValues::Find(const std::string& name) {
  for (auto& e : entries_)
    if (e.name == name) return e;
  throw std::invalid_argument("no parameter '" + name + "'");
}

ParamValues& ParamValues::Set(const std::string& name, double value) {
  Entry& e = Find(name);
  if (e.type == SALAMANDER_PARAM_STRING)
    throw std::invalid_argument("parameter '" + name + "' is text");
  e.number = value;
  return *this;
}

ParamValues& ParamValues::Set(const std::string& name, const std::string& text) {
  Entry& e = Find(name);
  if (e.type != SALAMANDER_PARAM_STRING)
    throw std::invalid_argument("parameter '" + name + "' is not text");
  e.text = text;
  return *this;
}

const salamander_param_value* ParamValues::data() {
  values_.clear();
  for (const auto& e : entries_) {
    salamander_param_value v{};
    v.name = e.name.c_str();
    v.type = e.type;
    v.number = e.number;
    v.text = e.type == SALAMANDER_PARAM_STRING ? e.text.c_str() : nullptr;
    v.list = nullptr;
    v.list_size = 0;
    values_.push_back(v);
  }
  return values_.data();
}

}  // namespace salamander::cpg
