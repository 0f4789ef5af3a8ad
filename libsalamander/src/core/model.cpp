#include "salamander/model.hpp"

#include <cmath>
#include <sstream>

namespace salamander {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kG = 1e-3, kMm = 1e-3, kNmm = 1e-3, kNmmMs = 1e-6;

// Generous bounds that keep every value finite and of the right sign; the physical checks
// (ranges of angles, knee rest inside its range) are below.
constexpr double kBig = 1e9;
constexpr NumberRange kPositive{0, kBig, true};
constexpr NumberRange kNonNegative{0, kBig};
constexpr NumberRange kAngle{-180, 180};

std::vector<NumericKey> DeclareModelKeys() {
  std::vector<NumericKey> k;
  for (const char* key : {"mass_g", "length_mm", "height_mm", "width_mm"})
    k.push_back({std::string("body.segments[].") + key, key[0] == 'm' ? "g" : "mm", kPositive});
  k.push_back({"body.tail_pitch.rest_deg", "deg", {-90, 90}});
  k.push_back({"body.tail_pitch.min_deg", "deg", {-90, 90}});
  k.push_back({"body.tail_pitch.max_deg", "deg", {-90, 90}});
  k.push_back({"body.tail_pitch.stiffness_Nmm_rad", "N·mm/rad", kNonNegative});
  k.push_back({"body.tail_pitch.damping_Nmm_ms_rad", "N·mm·ms/rad", kNonNegative});
  for (const char* pair : {"fore", "hind"})
    for (const char* part : {"thigh", "shank"})
      for (const char* key : {"mass_g", "length_mm", "diameter_mm"})
        k.push_back({std::string("legs.") + pair + "." + part + "." + key, key[0] == 'm' ? "g" : "mm", kPositive});
  k.push_back({"legs.attach_angle_below_lateral_deg", "deg", {0, 90}});
  k.push_back({"legs.rest.thigh_elevation_deg", "deg", {-90, 90}});
  k.push_back({"legs.rest.knee_deg", "deg", {0, 180}});
  k.push_back({"legs.range.protraction_deg", "deg", {0, 90}});
  for (const char* key : {"abduction_min_deg", "abduction_max_deg"})
    k.push_back({std::string("legs.range.") + key, "deg", kAngle});
  for (const char* key : {"knee_min_deg", "knee_max_deg"}) k.push_back({std::string("legs.range.") + key, "deg", {0, 180}});
  k.push_back({"joint_stops.stiffness_Nmm_rad", "N·mm/rad", kPositive});
  k.push_back({"joint_stops.damping_Nmm_ms_rad", "N·mm·ms/rad", kNonNegative});
  for (const char* row : {"protractor_retractor", "abductor_adductor", "extensor_flexor", "trunk", "tail[]"})
    for (const char* key : {"alpha_Nmm", "beta_Nmm", "gamma_Nmm", "delta_Nmm_ms"})
      k.push_back({std::string("muscles.") + row + "." + key, key[0] == 'd' ? "N·mm·ms" : "N·mm", kNonNegative});
  k.push_back({"muscles.extra_damping_Nmm_ms", "N·mm·ms/rad", kNonNegative});
  k.push_back({"ground.stiffness_N_m1_5", "N/m^1.5", kPositive});
  k.push_back({"ground.dissipation_s_m", "s/m", kNonNegative});
  k.push_back({"ground.foot_friction", "", kNonNegative});
  k.push_back({"ground.tail_friction", "", kNonNegative});
  k.push_back({"ground.body_friction", "", kNonNegative});
  k.push_back({"ground.transition_velocity_m_s", "m/s", kPositive});
  k.push_back({"ground.friction_stiffness_N_m", "N/m", kPositive});
  k.push_back({"ground.friction_damping_N_s_m", "N·s/m", kNonNegative});
  k.push_back({"ground.foot_down_threshold_body_weight", "body weights", {0, 10, true}});
  k.push_back({"water.density_kg_m3", "kg/m³", kPositive});
  k.push_back({"water.drag_across", "", kNonNegative});
  k.push_back({"water.drag_along", "", kNonNegative});
  k.push_back({"water.relative_density", "", {0.1, 10}});
  k.push_back({"water.lung_offset_mm", "mm", {0, 20}});
  return k;
}

// "muscles.tail[3].beta_Nmm" -> "muscles.tail[].beta_Nmm"
std::string Pattern(const std::string& path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      while (i + 1 < path.size() && path[i + 1] != ']') ++i;
    }
  }
  return out;
}

// A numeric key of the model, checked against its declared range.
double Num(const ConfigNode& n, const std::string& key) {
  ConfigNode v = n[key];
  const std::string pattern = Pattern(v.path());
  for (const auto& k : ModelNumericKeys())
    if (k.path == pattern) return v.AsNumber(k.range, k.unit);
  throw std::logic_error("model key '" + pattern + "' has no declared range (ModelNumericKeys)");
}

MuscleParams Muscle(const ConfigNode& n) {
  n.CheckKeys({"alpha_Nmm", "beta_Nmm", "gamma_Nmm", "delta_Nmm_ms"});
  MuscleParams m;
  m.alpha = Num(n, "alpha_Nmm") * kNmm;
  m.beta = Num(n, "beta_Nmm") * kNmm;
  m.gamma = Num(n, "gamma_Nmm") * kNmm;
  m.delta = Num(n, "delta_Nmm_ms") * kNmmMs;
  return m;
}

LimbPartParams Part(const ConfigNode& n) {
  n.CheckKeys({"mass_g", "length_mm", "diameter_mm"});
  return {Num(n, "mass_g") * kG, Num(n, "length_mm") * kMm,
          Num(n, "diameter_mm") * kMm};
}

void Range(const ConfigNode& n, const std::string& lo_key, const std::string& hi_key,
           double* lo, double* hi) {
  *lo = Num(n, lo_key);
  *hi = Num(n, hi_key);
  if (*lo > *hi)
    n[lo_key].Fail("range '" + n.path() + "': " + lo_key + " (" + n[lo_key].Text() +
                   ") is greater than " + hi_key + " (" + n[hi_key].Text() + ")");
}

}  // namespace

const std::vector<NumericKey>& ModelNumericKeys() {
  static const std::vector<NumericKey> kKeys = DeclareModelKeys();
  return kKeys;
}

double ModelParams::total_mass_kg() const {
  double m = 0;
  for (const auto& s : segments) m += s.mass_kg;
  m += 2 * (fore.thigh.mass_kg + fore.shank.mass_kg + hind.thigh.mass_kg + hind.shank.mass_kg);
  return m;
}

std::vector<std::string> AxialJointNames() {
  return {"neck",  "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7",
          "tail6", "tail5",  "tail4",  "tail3",  "tail2",  "tail1",  "tail0"};
}

std::vector<std::string> JointNames() {
  auto j = AxialJointNames();
  j.push_back("tail_pitch");
  for (const char* limb : {"lf", "rf", "lh", "rh"}) {
    std::string l = limb;
    j.push_back(l + "_protraction");
    j.push_back(l + "_abduction");
    j.push_back(l + (l[1] == 'f' ? "_elbow" : "_knee"));
  }
  return j;
}

std::vector<std::string> MuscleNames() {
  std::vector<std::string> m;
  for (const auto& j : AxialJointNames()) {
    m.push_back(j + "_left");
    m.push_back(j + "_right");
  }
  for (const char* limb : {"lf", "rf", "lh", "rh"})
    for (const char* mus :
         {"protractor", "retractor", "abductor", "adductor", "extensor", "flexor"})
      m.push_back(std::string(limb) + "_" + mus);
  return m;
}

std::vector<std::string> SegmentNames() {
  std::vector<std::string> s = {"head",  "neck",  "trunk4", "trunk3", "trunk2",
                                "trunk1", "trunk0", "tail7", "tail6", "tail5",
                                "tail4", "tail3", "tail2",  "tail1",  "tail0"};
  for (const char* limb : {"lf", "rf", "lh", "rh"}) {
    s.push_back(std::string(limb) + "_thigh");
    s.push_back(std::string(limb) + "_shank");
  }
  return s;
}

ModelParams LoadModel(const ConfigNode& root) {
  ModelParams p;
  p.source = root.file();
  p.yaml = root.Dump();
  root.CheckKeys({"body", "legs", "joint_stops", "muscles", "ground", "water"});

  ConfigNode body = root["body"];
  body.CheckKeys({"segments", "tail_pitch"});
  ConfigNode segs = body["segments"];
  if (!segs.IsSequence()) segs.Fail("key 'body.segments': expected a list of 15 segments");
  const auto names = SegmentNames();
  if (segs.size() != 15)
    segs.Fail("key 'body.segments': expected 15 segments (head to tail0), found " +
              std::to_string(segs.size()));
  for (size_t i = 0; i < segs.size(); ++i) {
    ConfigNode s = segs.at(i);
    s.CheckKeys({"name", "mass_g", "length_mm", "height_mm", "width_mm"});
    SegmentParams sp;
    sp.name = s["name"].AsString();
    if (sp.name != names[i])
      s["name"].Fail("key '" + s.path() + ".name': expected '" + names[i] + "', found '" +
                     sp.name + "'");
    sp.mass_kg = Num(s, "mass_g") * kG;
    sp.length_m = Num(s, "length_mm") * kMm;
    sp.height_m = Num(s, "height_mm") * kMm;
    sp.width_m = Num(s, "width_mm") * kMm;
    p.segments.push_back(sp);
  }
  ConfigNode tp = body["tail_pitch"];
  tp.CheckKeys({"rest_deg", "min_deg", "max_deg", "stiffness_Nmm_rad", "damping_Nmm_ms_rad"});
  p.tail_pitch_rest_rad = Num(tp, "rest_deg") * kDeg;
  Range(tp, "min_deg", "max_deg", &p.tail_pitch_min_rad, &p.tail_pitch_max_rad);
  p.tail_pitch_min_rad *= kDeg;
  p.tail_pitch_max_rad *= kDeg;
  p.tail_pitch_stiffness = Num(tp, "stiffness_Nmm_rad") * kNmm;
  p.tail_pitch_damping = Num(tp, "damping_Nmm_ms_rad") * kNmmMs;

  ConfigNode legs = root["legs"];
  legs.CheckKeys({"fore", "hind", "attach_angle_below_lateral_deg", "rest", "range"});
  for (auto [key, out] : {std::pair<const char*, LegPairParams*>{"fore", &p.fore},
                          std::pair<const char*, LegPairParams*>{"hind", &p.hind}}) {
    ConfigNode l = legs[key];
    l.CheckKeys({"segment", "thigh", "shank"});
    out->segment = l["segment"].AsString();
    bool found = false;
    for (const auto& s : p.segments) found |= s.name == out->segment;
    if (!found) l["segment"].Fail("key '" + l.path() + ".segment': no segment '" + out->segment + "'");
    out->thigh = Part(l["thigh"]);
    out->shank = Part(l["shank"]);
  }
  p.attach_angle_rad = Num(legs, "attach_angle_below_lateral_deg") * kDeg;
  ConfigNode rest = legs["rest"];
  rest.CheckKeys({"thigh_elevation_deg", "knee_deg"});
  p.thigh_elevation_rad = Num(rest, "thigh_elevation_deg") * kDeg;
  p.knee_rest_rad = Num(rest, "knee_deg") * kDeg;
  ConfigNode range = legs["range"];
  range.CheckKeys({"protraction_deg", "abduction_min_deg", "abduction_max_deg", "knee_min_deg",
                   "knee_max_deg"});
  p.protraction_range_rad = Num(range, "protraction_deg") * kDeg;
  Range(range, "abduction_min_deg", "abduction_max_deg", &p.abduction_min_rad, &p.abduction_max_rad);
  Range(range, "knee_min_deg", "knee_max_deg", &p.knee_min_rad, &p.knee_max_rad);
  p.abduction_min_rad *= kDeg;
  p.abduction_max_rad *= kDeg;
  p.knee_min_rad *= kDeg;
  p.knee_max_rad *= kDeg;
  if (p.knee_rest_rad < p.knee_min_rad || p.knee_rest_rad > p.knee_max_rad)
    rest["knee_deg"].Fail("key 'legs.rest.knee_deg': rest angle outside legs.range");

  ConfigNode stops = root["joint_stops"];
  stops.CheckKeys({"stiffness_Nmm_rad", "damping_Nmm_ms_rad"});
  p.stop_stiffness = Num(stops, "stiffness_Nmm_rad") * kNmm;
  p.stop_damping = Num(stops, "damping_Nmm_ms_rad") * kNmmMs;

  ConfigNode mus = root["muscles"];
  mus.CheckKeys({"protractor_retractor", "abductor_adductor", "extensor_flexor", "trunk",
                 "neck_uses_trunk_row", "tail", "extra_damping_Nmm_ms"});
  p.protractor_retractor = Muscle(mus["protractor_retractor"]);
  p.abductor_adductor = Muscle(mus["abductor_adductor"]);
  p.extensor_flexor = Muscle(mus["extensor_flexor"]);
  p.trunk = Muscle(mus["trunk"]);
  p.neck_uses_trunk_row = mus["neck_uses_trunk_row"].AsBool();
  ConfigNode tail = mus["tail"];
  if (!tail.IsSequence() || tail.size() != 8)
    tail.Fail("key 'muscles.tail': expected a list of 8 rows (tail7 .. tail0)");
  for (size_t i = 0; i < 8; ++i) p.tail.push_back(Muscle(tail.at(i)));
  p.extra_damping = Num(mus, "extra_damping_Nmm_ms") * kNmmMs;

  ConfigNode g = root["ground"];
  g.CheckKeys({"stiffness_N_m1_5", "dissipation_s_m", "foot_friction", "tail_friction", "body_friction",
               "transition_velocity_m_s", "foot_down_threshold_body_weight", "friction_model",
               "friction_stiffness_N_m", "friction_damping_N_s_m"});
  p.contact_stiffness = Num(g, "stiffness_N_m1_5");
  p.contact_dissipation = Num(g, "dissipation_s_m");
  p.foot_friction = Num(g, "foot_friction");
  p.tail_friction = Num(g, "tail_friction");
  p.body_friction = Num(g, "body_friction");
  p.transition_velocity = Num(g, "transition_velocity_m_s");
  p.friction_model = g["friction_model"].AsString();
  if (p.friction_model != "regularised" && p.friction_model != "elastic")
    g["friction_model"].Fail("key 'ground.friction_model': '" + p.friction_model +
                             "'; expected 'regularised' or 'elastic'");
  if (p.friction_model == "elastic") {
    p.friction_stiffness = Num(g, "friction_stiffness_N_m");
    p.friction_damping = Num(g, "friction_damping_N_s_m");
  }
  p.foot_down_threshold_bw = Num(g, "foot_down_threshold_body_weight");

  ConfigNode w = root["water"];
  if (w.Has("neutrally_buoyant"))
    w["neutrally_buoyant"].Fail("key 'water.neutrally_buoyant' was replaced in 0.2 by 'water.relative_density' "
                                "(body density / water density; 1.0 is the old neutral model) and "
                                "'water.lung_offset_mm' (0 for the old model)");
  w.CheckKeys({"density_kg_m3", "drag_across", "drag_along", "relative_density", "lung_offset_mm"});
  p.water_density = Num(w, "density_kg_m3");
  p.drag_across = Num(w, "drag_across");
  p.drag_along = Num(w, "drag_along");
  p.relative_density = Num(w, "relative_density");
  p.lung_offset = Num(w, "lung_offset_mm") * 1e-3;
  return p;
}

ModelParams LoadModelFile(const std::string& path) { return LoadModel(ConfigNode::LoadFile(path)); }

std::string ModelText(const ModelParams& p) {
  std::string out;
  char buf[64];
  auto num = [&](const std::string& key, double v) {
    std::snprintf(buf, sizeof buf, " %.17g\n", v);
    out += key;
    out += buf;
  };
  auto text = [&](const std::string& key, const std::string& v) { out += key + " " + v + "\n"; };
  auto muscle = [&](const std::string& key, const MuscleParams& m) {
    num(key + ".alpha", m.alpha);
    num(key + ".beta", m.beta);
    num(key + ".gamma", m.gamma);
    num(key + ".delta", m.delta);
  };
  auto part = [&](const std::string& key, const LimbPartParams& l) {
    num(key + ".mass_kg", l.mass_kg);
    num(key + ".length_m", l.length_m);
    num(key + ".diameter_m", l.diameter_m);
  };
  text("segments", std::to_string(p.segments.size()));
  for (size_t i = 0; i < p.segments.size(); ++i) {
    const SegmentParams& s = p.segments[i];
    const std::string key = "segments[" + std::to_string(i) + "].";
    text(key + "name", s.name);
    num(key + "mass_kg", s.mass_kg);
    num(key + "length_m", s.length_m);
    num(key + "height_m", s.height_m);
    num(key + "width_m", s.width_m);
  }
  num("tail_pitch_rest_rad", p.tail_pitch_rest_rad);
  num("tail_pitch_min_rad", p.tail_pitch_min_rad);
  num("tail_pitch_max_rad", p.tail_pitch_max_rad);
  num("tail_pitch_stiffness", p.tail_pitch_stiffness);
  num("tail_pitch_damping", p.tail_pitch_damping);
  for (const auto& [name, leg] : {std::pair<const char*, const LegPairParams*>{"fore", &p.fore}, {"hind", &p.hind}}) {
    text(std::string(name) + ".segment", leg->segment);
    part(std::string(name) + ".thigh", leg->thigh);
    part(std::string(name) + ".shank", leg->shank);
  }
  num("attach_angle_rad", p.attach_angle_rad);
  num("thigh_elevation_rad", p.thigh_elevation_rad);
  num("knee_rest_rad", p.knee_rest_rad);
  num("protraction_range_rad", p.protraction_range_rad);
  num("abduction_min_rad", p.abduction_min_rad);
  num("abduction_max_rad", p.abduction_max_rad);
  num("knee_min_rad", p.knee_min_rad);
  num("knee_max_rad", p.knee_max_rad);
  num("stop_stiffness", p.stop_stiffness);
  num("stop_damping", p.stop_damping);
  muscle("protractor_retractor", p.protractor_retractor);
  muscle("abductor_adductor", p.abductor_adductor);
  muscle("extensor_flexor", p.extensor_flexor);
  muscle("trunk", p.trunk);
  text("neck_uses_trunk_row", p.neck_uses_trunk_row ? "true" : "false");
  text("tail", std::to_string(p.tail.size()));
  for (size_t i = 0; i < p.tail.size(); ++i) muscle("tail[" + std::to_string(i) + "]", p.tail[i]);
  num("extra_damping", p.extra_damping);
  num("contact_stiffness", p.contact_stiffness);
  num("contact_dissipation", p.contact_dissipation);
  num("foot_friction", p.foot_friction);
  num("tail_friction", p.tail_friction);
  num("body_friction", p.body_friction);
  num("transition_velocity", p.transition_velocity);
  text("friction_model", p.friction_model);
  num("friction_stiffness", p.friction_stiffness);
  num("friction_damping", p.friction_damping);
  num("foot_down_threshold_bw", p.foot_down_threshold_bw);
  num("water_density", p.water_density);
  num("drag_across", p.drag_across);
  num("drag_along", p.drag_along);
  num("relative_density", p.relative_density);
  num("lung_offset", p.lung_offset);
  return out;
}

std::string ModelHash(const ModelParams& model) { return HashText(ModelText(model)); }

std::vector<std::string> ModelDifferences(const ModelParams& model, const ModelParams& base) {
  auto lines = [](const std::string& text) {
    std::vector<std::pair<std::string, std::string>> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      const size_t sp = line.find(' ');
      out.emplace_back(line.substr(0, sp), sp == std::string::npos ? "" : line.substr(sp + 1));
    }
    return out;
  };
  const auto a = lines(ModelText(model)), b = lines(ModelText(base));
  if (a.size() != b.size()) return {"segments"};
  std::vector<std::string> diff;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].first != b[i].first || a[i].second != b[i].second) diff.push_back(a[i].first);
  return diff;
}


}  // namespace salamander
