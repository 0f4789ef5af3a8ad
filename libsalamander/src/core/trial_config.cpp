// Trial files: parsing, defaults, --set overrides and lookup by name. No Simbody here, so
// the config fuzzers can link it alone.
#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <climits>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

#ifndef SALAMANDER_SOURCE_CONFIG_DIR
#define SALAMANDER_SOURCE_CONFIG_DIR ""
#endif

#include "core/paths.hpp"

namespace salamander {
using internal::Dirname;
using internal::IsFile;
using internal::ThisLibrary;

Environment ParseEnvironment(const std::string& name) {
  if (name == "ground") return Environment::kGround;
  if (name == "water") return Environment::kWater;
  throw std::invalid_argument("unknown environment '" + name + "'; known: ground, water");
}
const char* EnvironmentName(Environment e) { return e == Environment::kGround ? "ground" : "water"; }

const std::vector<std::string>& IntegratorMethods() {
  static const std::vector<std::string> kMethods = {"semi_explicit_euler2", "semi_explicit_euler",
                                                    "rk_merson", "rk3", "cpodes", "verlet", "implicit_euler",
                                                    "implicit_multirate"};
  return kMethods;
}

bool IsImplicitMethod(const std::string& method) {
  return method == "implicit_euler" || method == "implicit_multirate";
}

std::string IntegratorMethodList() {
  std::string out;
  for (const auto& m : IntegratorMethods()) out += (out.empty() ? "" : ", ") + m;
  return out;
}

const std::vector<NumericKey>& TrialNumericKeys() {
  // The one declaration of every numeric trial key and its range (docs/config.md lists them).
  static const std::vector<NumericKey> kKeys = {
      {"trial.duration_s", "s", {0, kMaxTrialDurationS, true}},
      {"trial.seed", "", {0, 18446744073709551615.0, false, true}},  // read by AsUint64
      {"trial.stimulation_end_s", "s", {0, kMaxTrialDurationS}},
      {"trial.cycle_period_s", "s", {1e-3, 1e3}},
      {"trial.control_step_s", "s", {1e-5, 0.1}},
      {"simulation.accuracy", "", {1e-12, 0.5}},
      {"simulation.max_step_s", "s", {0, 0.1}},
      {"simulation.fixed_step_s", "s", {0, 0.1}},
      {"simulation.min_step_s", "s", {0, 1e-3}},
      {"simulation.max_steps_per_tick", "", {1, 1e9, false, true}},
      {"simulation.substeps_ground", "", {1, 1000, false, true}},  // implicit_* only
      {"simulation.substeps_water", "", {1, 1000, false, true}},   // implicit_* only
      {"telemetry.period_s", "s", {0, 1e3, true}},
  };
  return kKeys;
}

size_t MaxChannelPrefixLength() {
  size_t longest = 0;
  for (const char* c : {kChannelBodyState, kChannelMuscleActivation, kChannelFootContact, kChannelSampleExtra,
                        kChannelControllerState, kChannelTrialRecord, kChannelTrialManifest, kChannelTrialEnd})
    longest = std::max(longest, std::strlen(c));
  return kMaxLcmChannelLength - longest;
}

void ApplySetArguments(ConfigNode& root, const std::vector<std::string>& sets, const std::string& option) {
  for (const std::string& arg : sets) {
    const std::string source = option + " '" + arg + "'";
    auto kv = ParseSetArgument(arg, source);
    root.Set(kv.first, kv.second, source);
  }
}

namespace {

const NumberRange& TrialRange(const std::string& path) {
  for (const auto& k : TrialNumericKeys())
    if (k.path == path) return k.range;
  throw std::logic_error("trial key '" + path + "' has no declared range (TrialNumericKeys)");
}
const std::string& TrialUnit(const std::string& path) {
  for (const auto& k : TrialNumericKeys())
    if (k.path == path) return k.unit;
  throw std::logic_error("trial key '" + path + "' has no declared range (TrialNumericKeys)");
}

// A numeric key of `section`, checked against its declared range; an absent key takes
// `fallback` (written into the document, so --print-config shows it).
double Number(const ConfigNode& section, const std::string& key, double fallback) {
  const std::string path = section.path() + "." + key;
  const NumberRange& range = TrialRange(path);
  if (section.Has(key)) return section[key].AsNumber(range, TrialUnit(path));
  if (range.integer) return static_cast<double>(section.GetInt(key, static_cast<int64_t>(fallback)));
  return section.GetDouble(key, fallback);
}

bool ChannelPrefixChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// The folder a relative controller.plugin path is taken against (issue 13): the folder of the
// config file the value was written in, absolute; "" (the current directory) for a value set on
// the command line (--controller, --set: line 0) or written in text given in memory.
std::string PluginBaseDir(const ConfigNode& plugin) {
  if (plugin.line() <= 0 || !plugin.from_file()) return "";
  const std::string dir = Dirname(plugin.file());
  char buf[PATH_MAX];
  if (realpath(dir.c_str(), buf)) return buf;
  // The file was read a moment ago, so this is rare (its folder renamed meanwhile): keep the
  // folder as written, made absolute.
  if (!dir.empty() && dir[0] == '/') return dir;
  if (getcwd(buf, sizeof buf)) return std::string(buf) + "/" + dir;
  return dir;
}

TrialConfig FromRoot(ConfigNode root, const std::string& file, const std::vector<std::string>& sets) {
  ApplySetArguments(root, sets);
  TrialConfig c;
  c.root = root;
  c.file = file;
  // A model key in a trial (from the file or --set) is refused saying what it is and how the
  // model is changed instead (DESIGN 10b: a trial may not tune the model).
  for (const std::string& k : root.Keys())
    for (const char* model_key : {"body", "legs", "joint_stops", "muscles", "ground", "water"})
      if (k == model_key)
        root[k].Fail("key '" + k + "' is a model key (the model file, e.g. config/model/salamander.yaml), "
                     "not a trial key: a trial may not change the model; change the model with --model-set "
                     "KEY=VALUE (e.g. --model-set " + k + ".KEY=VALUE) or give a changed copy with --model FILE "
                     "(a variant is labelled by the hash of its values)");
  root.CheckKeys({"trial", "simulation", "telemetry", "controller"});
  if (!root.Has("trial")) root.Set("trial", "{}", file);
  ConfigNode trial = root["trial"];
  trial.CheckKeys({"environment", "duration_s", "seed", "perturb", "stimulation_end_s",
                   "cycle_period_s", "control_step_s"});
  const std::string env = trial.GetString("environment", "ground");
  try {
    c.sim.environment = ParseEnvironment(env);
  } catch (const std::invalid_argument& e) {
    trial["environment"].Fail(std::string("key 'trial.environment': ") + e.what());
  }
  c.duration_s = Number(trial, "duration_s", 10.0);
  if (trial.Has("seed")) {
    c.sim.seed = trial["seed"].AsUint64();
  } else {
    trial.GetInt("seed", 1);
    c.sim.seed = 1;
  }
  c.sim.perturb = trial.GetBool("perturb", true);
  if (trial.Has("stimulation_end_s")) c.stimulation_end_s = Number(trial, "stimulation_end_s", 0);
  if (trial.Has("cycle_period_s")) c.cycle_period_s = Number(trial, "cycle_period_s", 0);
  c.sim.control_step_s = Number(trial, "control_step_s", 1e-3);
  // A trial has at least one control tick (RunTrial rounds duration / control step).
  if (std::llround(c.duration_s / c.sim.control_step_s) < 1)
    trial["duration_s"].Fail("key 'trial.duration_s': " + trial["duration_s"].Text() +
                             " s is shorter than half a control step (" + trial["control_step_s"].Text() +
                             " s); expected at least one control step");

  if (!root.Has("simulation")) root.Set("simulation", "{}", file);
  ConfigNode sim = root["simulation"];
  sim.CheckKeys({"integrator", "accuracy", "max_step_s", "fixed_step_s", "min_step_s", "max_steps_per_tick",
                 "substeps_ground", "substeps_water"});
  c.sim.integrator.method = sim.GetString("integrator", c.sim.integrator.method);
  {
    const auto& known = IntegratorMethods();
    if (std::find(known.begin(), known.end(), c.sim.integrator.method) == known.end())
      sim["integrator"].Fail("key 'simulation.integrator': unknown integrator '" + c.sim.integrator.method + "'" +
                             DidYouMean(c.sim.integrator.method, known) + "; known: " + IntegratorMethodList());
  }
  // Each integrator has its own keys; another's are errors, and only the chosen one's defaults
  // are written into the resolved config (so --print-config reads back in).
  const bool implicit = IsImplicitMethod(c.sim.integrator.method);
  static const std::vector<std::string> kSimbodyKeys = {"accuracy", "max_step_s", "fixed_step_s", "min_step_s",
                                                        "max_steps_per_tick"};
  static const std::vector<std::string> kImplicitKeys = {"substeps_ground", "substeps_water"};
  for (const auto& key : implicit ? kSimbodyKeys : kImplicitKeys)
    if (sim.Has(key))
      sim[key].Fail("key 'simulation." + key + "' does not apply to integrator '" + c.sim.integrator.method +
                    "'; its keys are " +
                    (implicit ? std::string("substeps_ground, substeps_water")
                              : std::string("accuracy, max_step_s, fixed_step_s, min_step_s, max_steps_per_tick")));
  if (implicit) {
    c.sim.integrator.substeps_ground =
        static_cast<int>(Number(sim, "substeps_ground", c.sim.integrator.substeps_ground));
    c.sim.integrator.substeps_water = static_cast<int>(Number(sim, "substeps_water", c.sim.integrator.substeps_water));
  } else {
    c.sim.integrator.accuracy = Number(sim, "accuracy", c.sim.integrator.accuracy);
    c.sim.integrator.max_step_s = Number(sim, "max_step_s", 0.0);
    c.sim.integrator.fixed_step_s = Number(sim, "fixed_step_s", 0.0);
    if (c.sim.integrator.fixed_step_s > 0) {
      const double n = c.sim.control_step_s / c.sim.integrator.fixed_step_s;
      if (n < 1 - 1e-9 || std::abs(n - std::round(n)) > 1e-9)
        sim["fixed_step_s"].Fail("key 'simulation.fixed_step_s': " + sim["fixed_step_s"].Text() +
                                 " s does not divide the control step");
    }
    c.sim.integrator.min_step_s = Number(sim, "min_step_s", c.sim.integrator.min_step_s);
    c.sim.integrator.max_steps_per_tick =
        static_cast<int>(Number(sim, "max_steps_per_tick", c.sim.integrator.max_steps_per_tick));
  }

  if (!root.Has("telemetry")) root.Set("telemetry", "{}", file);
  ConfigNode tel = root["telemetry"];
  tel.CheckKeys({"period_s", "channel_prefix"});
  c.telemetry_period_s = Number(tel, "period_s", c.telemetry_period_s);
  const double ratio = c.telemetry_period_s / c.sim.control_step_s;
  if (!(ratio >= 1) || std::abs(ratio - std::round(ratio)) > 1e-9)
    tel["period_s"].Fail("key 'telemetry.period_s': " + tel["period_s"].Text() +
                         " s is not a whole number of control steps (" +
                         std::to_string(c.sim.control_step_s) + " s)");
  c.channel_prefix = tel.GetString("channel_prefix", c.channel_prefix);
  {
    const size_t max_len = MaxChannelPrefixLength();
    std::string shown = c.channel_prefix.size() > 80 ? c.channel_prefix.substr(0, 80) + "..." : c.channel_prefix;
    if (c.channel_prefix.size() > max_len)
      tel["channel_prefix"].Fail("key 'telemetry.channel_prefix': '" + shown + "' is " +
                                 std::to_string(c.channel_prefix.size()) + " characters; expected at most " +
                                 std::to_string(max_len) + " (LCM channel names have at most " +
                                 std::to_string(kMaxLcmChannelLength) + " characters, and the longest suffix is " +
                                 std::to_string(kMaxLcmChannelLength - max_len) + ")");
    for (char ch : c.channel_prefix)
      if (!ChannelPrefixChar(ch))
        tel["channel_prefix"].Fail("key 'telemetry.channel_prefix': '" + shown +
                                   "' has a character other than A-Z a-z 0-9 _");
  }

  if (!root.Has("controller")) root.Set("controller", "{plugin: tonic}", file);
  ConfigNode ctl = root["controller"];
  if (!ctl.IsMap()) ctl.Fail("key 'controller': expected a map with 'plugin'");
  c.controller = ctl.GetString("plugin", "tonic");
  c.controller_base_dir = PluginBaseDir(ctl["plugin"]);
  // The plugin's own section is controller.<name> (name = file stem for a path).
  std::string stem = c.controller;
  if (auto s = stem.rfind('/'); s != std::string::npos) stem = stem.substr(s + 1);
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".so") == 0) stem.resize(stem.size() - 3);
  for (const auto& key : ctl.Keys()) {
    if (key == "plugin") continue;
    if (key != stem)
      ctl[key].Fail("key 'controller." + key + "': the section for plugin '" + c.controller +
                    "' is 'controller." + stem + "'");
  }
  if (ctl.Has(stem)) {
    c.has_controller_section = true;
    c.controller_section = ctl[stem];
  }
  return c;
}

}  // namespace

TrialConfig LoadTrialConfig(const std::string& path, const std::vector<std::string>& sets) {
  return FromRoot(ConfigNode::LoadFile(path), path, sets);
}

TrialConfig LoadTrialConfigNode(ConfigNode root, const std::vector<std::string>& sets) {
  const std::string file = root.file();
  return FromRoot(root, file, sets);
}

TrialConfig LoadTrialConfigString(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& sets) {
  return FromRoot(ConfigNode::LoadString(text, source), source, sets);
}

namespace {

bool EndsWith(const std::string& s, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return s.size() > n && s.compare(s.size() - n, n, suffix) == 0;
}

// "walking.yaml" -> "walking" (a name written with its extension); anything else unchanged.
std::string StripYamlExtension(const std::string& spec) {
  if (EndsWith(spec, ".yaml")) return spec.substr(0, spec.size() - 5);
  if (EndsWith(spec, ".yml")) return spec.substr(0, spec.size() - 4);
  return spec;
}

// The first sentence of a config file's leading comment ("" if none).
std::string FirstSentence(const std::string& path) {
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line) && text.size() < 2000) {
    const auto p = line.find_first_not_of(" \t");
    if (p == std::string::npos || line[p] != '#') break;
    std::string body = line.substr(p + 1);
    const auto b = body.find_first_not_of(' ');
    if (b == std::string::npos) break;  // an empty comment line ends the paragraph
    text += (text.empty() ? "" : " ") + body.substr(b);
  }
  // A sentence ends at ". " before a capital letter ("et al. 2010" and "Fig. 6" do not end one).
  for (size_t dot = text.find(". "); dot != std::string::npos; dot = text.find(". ", dot + 1))
    if (dot + 2 < text.size() && std::isupper(static_cast<unsigned char>(text[dot + 2])))
      return text.substr(0, dot + 1);
  return text;
}

}  // namespace

bool IsConfigPath(const std::string& spec) {
  if (spec.rfind("/", 0) == 0 || spec.rfind("./", 0) == 0 || spec.rfind("../", 0) == 0) return true;
  // A file name with a folder (config/trials/walking.yaml); "walking.yaml" alone is a name.
  return spec.find('/') != std::string::npos && (EndsWith(spec, ".yaml") || EndsWith(spec, ".yml"));
}

std::vector<TrialConfigInfo> ListTrialConfigs() {
  std::vector<TrialConfigInfo> out;
  std::set<std::string> seen;
  for (const auto& d : ConfigSearchPath()) {
    std::vector<std::string> names;
    if (DIR* dir = opendir((d + "/trials").c_str())) {
      while (dirent* e = readdir(dir)) {
        const std::string n = e->d_name;
        if (EndsWith(n, ".yaml") && IsFile(d + "/trials/" + n)) names.push_back(n.substr(0, n.size() - 5));
      }
      closedir(dir);
    }
    std::sort(names.begin(), names.end());
    for (const auto& n : names) {
      if (!seen.insert(n).second) continue;  // the first folder's wins, as in the lookup
      const std::string path = d + "/trials/" + n + ".yaml";
      out.push_back({n, path, FirstSentence(path)});
    }
  }
  return out;
}

std::vector<std::string> ConfigSearchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("SALAMANDER_CONFIG_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.push_back(d);
  }
  for (const std::string& d : ProjectConfigDirs()) dirs.push_back(d);
  return dirs;
}

std::vector<std::string> ProjectConfigDirs() {
  std::vector<std::string> dirs;
  const std::string lib = ThisLibrary();
  const std::string src = SALAMANDER_SOURCE_CONFIG_DIR;
  // The source tree's config counts only for a library running from its build tree.
  if (!lib.empty() && Dirname(lib) == SALAMANDER_BUILD_LIB_DIR) dirs.push_back(src);
  if (!lib.empty()) dirs.push_back(Dirname(Dirname(lib)) + "/" + SALAMANDER_INSTALL_CONFIG_SUBDIR);
  return dirs;
}

std::string FindConfigFile(const std::string& spec, std::string* note) {
  if (spec.empty()) throw std::runtime_error("empty config name");
  if (IsConfigPath(spec)) {
    // Used as written; LoadFile reports what is wrong with it (missing, a directory, ...).
    return spec;
  }
  // A name is never looked up in the current directory: a file there must not replace the
  // project's config (a config can name a plugin to load). "walking.yaml" is the name walking.
  const std::string name = StripYamlExtension(spec);
  const std::string local = name + (EndsWith(spec, ".yml") ? ".yml" : ".yaml");
  std::vector<std::string> tried;
  for (const auto& d : ConfigSearchPath())
    for (const std::string& c : {d + "/" + name + ".yaml", d + "/trials/" + name + ".yaml"}) {
      if (IsFile(c)) {
        // A file of that name where the user stands is not used: say so, since it may be the
        // one they meant (a stat, never a read).
        if (note && IsFile(local))
          *note = "'" + spec + "' is the config name '" + name + "' (" + c + "); the file " + local +
                  " in the current directory is not used: write ./" + local + " for it";
        return c;
      }
      tried.push_back(c);
    }
  std::string t;
  for (const auto& x : tried) t += "\n  " + x;
  std::string known;
  std::vector<std::string> names;
  for (const auto& info : ListTrialConfigs()) {
    known += (known.empty() ? "" : ", ") + info.name;
    names.push_back(info.name);
  }
  throw std::runtime_error("config '" + spec + "' not found" + DidYouMean(name, names) + "; trial configs: " +
                           (known.empty() ? "none" : known) +
                           " (salamander-sim --list-configs); tried:" + t +
                           "\n(a name is looked up only in these folders; write a file in the current "
                           "directory as ./" + local + ")");
}

}  // namespace salamander
