// Trial files: parsing, defaults, --set overrides and lookup by name. No Simbody here, so
// the config fuzzers can link it alone.
#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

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
                                                    "rk_merson", "rk3", "cpodes", "verlet", "implicit_euler"};
  return kMethods;
}

std::string IntegratorMethodList() {
  std::string out;
  for (const auto& m : IntegratorMethods()) out += (out.empty() ? "" : ", ") + m;
  return out;
}

namespace {


TrialConfig FromRoot(ConfigNode root, const std::string& file, const std::vector<std::string>& sets) {
  for (size_t i = 0; i < sets.size(); ++i) {
    const std::string source = "--set " + std::to_string(i + 1);
    auto kv = ParseSetArgument(sets[i], source);
    root.Set(kv.first, kv.second, source);
  }
  TrialConfig c;
  c.root = root;
  c.file = file;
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
  c.duration_s = trial.GetDouble("duration_s", 10.0);
  if (!(c.duration_s > 0)) trial["duration_s"].Fail("key 'trial.duration_s': expected a positive duration");
  const int64_t seed = trial.GetInt("seed", 1);
  if (seed < 0) trial["seed"].Fail("key 'trial.seed': expected a non-negative integer");
  c.sim.seed = static_cast<uint64_t>(seed);
  c.sim.perturb = trial.GetBool("perturb", true);
  if (trial.Has("stimulation_end_s")) c.stimulation_end_s = trial["stimulation_end_s"].AsDouble(0, 1e6);
  if (trial.Has("cycle_period_s")) c.cycle_period_s = trial["cycle_period_s"].AsDouble(1e-3, 1e3);
  c.sim.control_step_s = trial.Has("control_step_s") ? trial["control_step_s"].AsDouble(1e-5, 0.1)
                                                     : trial.GetDouble("control_step_s", 1e-3);

  if (!root.Has("simulation")) root.Set("simulation", "{}", file);
  ConfigNode sim = root["simulation"];
  sim.CheckKeys({"integrator", "accuracy", "max_step_s", "fixed_step_s", "min_step_s", "max_steps_per_tick",
                 "substeps_ground", "substeps_water"});
  c.sim.integrator.method = sim.GetString("integrator", c.sim.integrator.method);
  {
    const auto& known = IntegratorMethods();
    if (std::find(known.begin(), known.end(), c.sim.integrator.method) == known.end())
      sim["integrator"].Fail("key 'simulation.integrator': unknown integrator '" + c.sim.integrator.method +
                             "'; known: " + IntegratorMethodList());
  }
  // Each integrator has its own keys; another's are errors, and only the chosen one's defaults
  // are written into the resolved config (so --print-config reads back in).
  const bool implicit = c.sim.integrator.method == "implicit_euler";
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
    for (const auto& key : kImplicitKeys) {
      const int64_t n = sim.GetInt(key, key == "substeps_ground" ? c.sim.integrator.substeps_ground
                                                                  : c.sim.integrator.substeps_water);
      if (n < 1 || n > 1000)
        sim[key].Fail("key 'simulation." + key + "': " + sim[key].Text() +
                      " is not a whole number of sub-steps per control step in [1, 1000]");
      (key == "substeps_ground" ? c.sim.integrator.substeps_ground : c.sim.integrator.substeps_water) =
          static_cast<int>(n);
    }
  } else {
    c.sim.integrator.accuracy = sim.Has("accuracy") ? sim["accuracy"].AsDouble(1e-12, 0.5)
                                                    : sim.GetDouble("accuracy", c.sim.integrator.accuracy);
    c.sim.integrator.max_step_s = sim.GetDouble("max_step_s", 0.0);
    c.sim.integrator.fixed_step_s = sim.GetDouble("fixed_step_s", 0.0);
    if (c.sim.integrator.fixed_step_s > 0) {
      const double n = c.sim.control_step_s / c.sim.integrator.fixed_step_s;
      if (n < 1 - 1e-9 || std::abs(n - std::round(n)) > 1e-9)
        sim["fixed_step_s"].Fail("key 'simulation.fixed_step_s': " + sim["fixed_step_s"].Text() +
                                 " s does not divide the control step");
    }
    c.sim.integrator.min_step_s = sim.GetDouble("min_step_s", c.sim.integrator.min_step_s);
    c.sim.integrator.max_steps_per_tick =
        static_cast<int>(sim.GetInt("max_steps_per_tick", c.sim.integrator.max_steps_per_tick));
  }

  if (!root.Has("telemetry")) root.Set("telemetry", "{}", file);
  ConfigNode tel = root["telemetry"];
  tel.CheckKeys({"period_s", "channel_prefix"});
  c.telemetry_period_s = tel.GetDouble("period_s", c.telemetry_period_s);
  const double ratio = c.telemetry_period_s / c.sim.control_step_s;
  if (!(ratio >= 1) || std::abs(ratio - std::round(ratio)) > 1e-9)
    tel["period_s"].Fail("key 'telemetry.period_s': " + tel["period_s"].Text() +
                         " s is not a whole number of control steps (" +
                         std::to_string(c.sim.control_step_s) + " s)");
  c.channel_prefix = tel.GetString("channel_prefix", c.channel_prefix);

  if (!root.Has("controller")) root.Set("controller", "{plugin: tonic}", file);
  ConfigNode ctl = root["controller"];
  if (!ctl.IsMap()) ctl.Fail("key 'controller': expected a map with 'plugin'");
  c.controller = ctl.GetString("plugin", "tonic");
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

std::string FindConfigFile(const std::string& spec) {
  std::vector<std::string> tried;
  auto candidates = [&](const std::string& dir) {
    std::vector<std::string> c;
    const std::string base = dir.empty() ? spec : dir + "/" + spec;
    c.push_back(base);
    c.push_back(base + ".yaml");
    if (!dir.empty()) c.push_back(dir + "/trials/" + spec + ".yaml");
    return c;
  };
  std::vector<std::string> dirs = {""};
  if (const char* env = std::getenv("SALAMANDER_CONFIG_PATH")) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');)
      if (!d.empty()) dirs.push_back(d);
  }
  const std::string lib = ThisLibrary();
  const std::string src = SALAMANDER_SOURCE_CONFIG_DIR;
  // The source tree's config counts only for a library running from its build tree.
  if (!lib.empty() && Dirname(lib) == SALAMANDER_BUILD_LIB_DIR) dirs.push_back(src);
  if (!lib.empty()) dirs.push_back(Dirname(Dirname(lib)) + "/" + SALAMANDER_INSTALL_CONFIG_SUBDIR);
  for (const auto& d : dirs)
    for (const auto& c : candidates(d)) {
      if (IsFile(c)) return c;
      tried.push_back(c);
    }
  std::string t;
  for (const auto& x : tried) t += "\n  " + x;
  throw std::runtime_error("config '" + spec + "' not found; tried:" + t);
}

}  // namespace salamander
