// The plugin host (salamander/plugin_loader.hpp) against broken plugins (tests/broken_plugins):
// each is rejected with an error naming the plugin's path and what is wrong. Then a failing
// controller through the trial runner (status controller_failed, samples kept) and through
// salamander-sim (exit 2, the --log still readable).
#include <gtest/gtest.h>

#include "sim_runner.hpp"
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_api.h"
#include "salamander/plugin_loader.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

#ifndef SALAMANDER_BROKEN_PLUGIN_DIR
#error "SALAMANDER_BROKEN_PLUGIN_DIR must name the directory of the broken test plugins"
#endif

namespace {

using namespace salamander;

// The tests must see the build tree's plugins and configs only.
const bool kEnvCleared = [] {
  unsetenv("SALAMANDER_PLUGIN_PATH");
  unsetenv("SALAMANDER_CONFIG_PATH");
  return true;
}();

std::string Broken(const std::string& name) {
  return std::string(SALAMANDER_BROKEN_PLUGIN_DIR) + "/" + name + ".so";
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle)                                                  \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle)        \
                                              << "\nin\n  " << (haystack)

ControllerSetup ModelSetup() {
  ControllerSetup s;
  s.muscle_names = MuscleNames();
  s.joint_names = JointNames();
  s.control_step_s = 1e-3;
  s.seed = 1;
  return s;
}

Sensors SensorsAt(double t) {
  Sensors s;
  s.time_s = t;
  s.joint_angle_rad.assign(JointNames().size(), 0.0);
  s.joint_rate_rad_s.assign(JointNames().size(), 0.0);
  return s;
}

// Runs f, which must throw E; returns what() ("" if it did not throw E).
template <class E>
std::string What(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception type, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "nothing was thrown";
  return "";
}

std::string Load(const std::string& path) {
  return What<PluginError>([&] { PluginController c(path, nullptr, ModelSetup()); });
}

// --- loading ----------------------------------------------------------------------------------

TEST(PluginLoad, FileMissing) {
  const std::string path = std::string(SALAMANDER_BROKEN_PLUGIN_DIR) + "/does_not_exist.so";
  const std::string msg = What<PluginError>([&] { ResolvePlugin(path); });
  EXPECT_CONTAINS(msg, "'" + path + "'");
  EXPECT_CONTAINS(msg, "file not found");
  // Loading the path directly (no ResolvePlugin) names it too.
  const std::string direct = Load(path);
  EXPECT_CONTAINS(direct, "'" + path + "'");
  EXPECT_CONTAINS(direct, "cannot load");
}

TEST(PluginLoad, EntryPointMissing) {
  const std::string msg = Load(Broken("no_entry"));
  EXPECT_CONTAINS(msg, "'" + Broken("no_entry") + "'");
  EXPECT_CONTAINS(msg, "entry point 'salamander_plugin_entry' missing");
}

TEST(PluginLoad, WrongAbiVersion) {
  const std::string msg = Load(Broken("wrong_abi"));
  EXPECT_CONTAINS(msg, "'" + Broken("wrong_abi") + "'");
  EXPECT_CONTAINS(msg, "plugin ABI version 99");
  EXPECT_CONTAINS(msg, "this host expects " + std::to_string(SALAMANDER_PLUGIN_ABI_VERSION));
  // Describing it fails the same way.
  EXPECT_CONTAINS(What<PluginError>([&] { DescribePlugin(Broken("wrong_abi")); }), "plugin ABI version 99");
}

TEST(PluginLoad, StructTooShort) {
  const std::string msg = Load(Broken("short_struct"));
  EXPECT_CONTAINS(msg, "'" + Broken("short_struct") + "'");
  EXPECT_CONTAINS(msg, "function table is " + std::to_string(offsetof(salamander_plugin, telemetry)) +
                           " bytes, expected at least " + std::to_string(sizeof(salamander_plugin)));
}

TEST(PluginLoad, CreateFailsWithItsOwnMessage) {
  const std::string msg = Load(Broken("create_fails"));
  EXPECT_CONTAINS(msg, "'" + Broken("create_fails") + "'");
  EXPECT_CONTAINS(msg, "create failed: create_fails: cannot open gait table 'gaits/missing.csv'");
}

TEST(PluginLoad, UnknownNameListsTheKnownOnes) {
  const std::string msg = What<PluginError>([] { ResolvePlugin("cgp"); });
  EXPECT_CONTAINS(msg, "unknown controller 'cgp'; known: cpg, prescribed, tonic");
  // Broken test plugins are never known plugins.
  const std::vector<std::string> known = KnownPlugins();
  for (const char* name : {"cpg", "prescribed", "tonic"})
    EXPECT_NE(std::find(known.begin(), known.end(), name), known.end()) << name;
  for (const char* name : {"no_entry", "wrong_abi", "short_struct", "create_fails", "params", "step_throws",
                           "raw_throws", "step_error", "step_nan", "step_range", "step_count"}) {
    EXPECT_EQ(std::find(known.begin(), known.end(), name), known.end()) << name << " is a known plugin";
    EXPECT_FALSE(Contains(msg, name)) << msg;
  }
}

TEST(PluginLoad, WorkingPluginsLoad) {
  PluginController c(ResolvePlugin("tonic"), nullptr, ModelSetup());
  EXPECT_EQ(c.name(), "tonic");
  std::vector<double> act;
  c.Step(SensorsAt(0), act);
  EXPECT_EQ(act.size(), MuscleNames().size());
  PluginController p(Broken("params"), nullptr, ModelSetup());
  EXPECT_EQ(p.ResolvedParamsYaml(), "gain: 0.5\ncount: 3\nenabled: true\nmode: walk\nphases: [0, 0.5]\n");
}

// --- parameters (config section controller.params) --------------------------------------------

// A trial text whose controller section for the params plugin is `section` (lines 5 onward).
std::string TrialText(const std::string& section) {
  return "trial:\n"                                   // 1
         "  duration_s: 0.1\n"                        // 2
         "controller:\n"                              // 3
         "  plugin: " + Broken("params") + "\n" +     // 4
         "  params:\n" + section;                     // 5, then 6...
}

ConfigError ParamError(const std::string& section) {
  const TrialConfig cfg = LoadTrialConfigString(TrialText(section), "bad_trial.yaml");
  EXPECT_TRUE(cfg.has_controller_section);
  try {
    PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
  } catch (const ConfigError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got: " << e.what();
    return ConfigError("<other>", -1, e.what());
  }
  ADD_FAILURE() << "expected ConfigError, nothing was thrown";
  return ConfigError("<none>", -1, "");
}

TEST(PluginParams, ValidSectionIsAccepted) {
  const TrialConfig cfg = LoadTrialConfigString(
      TrialText("    gain: 0.25\n    count: 10\n    enabled: false\n    mode: swim\n    phases: [-1, 1, 0.5]\n"),
      "good_trial.yaml");
  PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
  EXPECT_EQ(c.ResolvedParamsYaml(), "gain: 0.25\ncount: 10\nenabled: false\nmode: swim\nphases: [-1, 1, 0.5]\n");
}

TEST(PluginParams, UnknownParameter) {
  const ConfigError e = ParamError("    gain: 0.5\n    gian: 0.3\n");
  EXPECT_EQ(e.file(), "bad_trial.yaml");
  EXPECT_EQ(e.line(), 7);
  EXPECT_CONTAINS(std::string(e.what()), "bad_trial.yaml:7: unknown parameter 'gian'");
  EXPECT_CONTAINS(std::string(e.what()), "'" + Broken("params") + "'");
  EXPECT_CONTAINS(std::string(e.what()), "declared: gain, count, enabled, mode, phases");
}

TEST(PluginParams, IllTypedParameters) {
  struct Case {
    std::string section;
    int line;
    std::string param;
  };
  const std::vector<Case> cases = {
      {"    gain: fast\n", 6, "gain"},
      {"    count: 2.5\n", 6, "count"},
      {"    gain: 0.5\n    enabled: maybe\n", 7, "enabled"},
      {"    phases: 0.5\n", 6, "phases"},
      {"    phases: [0, x]\n", 6, "phases"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.section);
    const ConfigError e = ParamError(c.section);
    const std::string what = e.what();
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_CONTAINS(what, "bad_trial.yaml:" + std::to_string(c.line) + ":");
    EXPECT_CONTAINS(what, "parameter '" + c.param + "'");
    EXPECT_CONTAINS(what, "'" + Broken("params") + "'");
  }
}

TEST(PluginParams, OutOfRangeParameters) {
  struct Case {
    std::string section, expect;
    int line;
  };
  const std::vector<Case> cases = {
      {"    gain: 1.5\n", "parameter 'gain'", 6},
      {"    gain: -0.1\n", "parameter 'gain'", 6},
      {"    count: 11\n", "parameter 'count'", 6},
      {"    gain: 1\n    phases:\n      - 0\n      - 2\n", "parameter 'phases'", 9},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.section);
    const ConfigError e = ParamError(c.section);
    const std::string what = e.what();
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_CONTAINS(what, "bad_trial.yaml:" + std::to_string(c.line) + ":");
    EXPECT_CONTAINS(what, c.expect);
    EXPECT_CONTAINS(what, "out of range");
    EXPECT_CONTAINS(what, "'" + Broken("params") + "'");
  }
  EXPECT_CONTAINS(std::string(ParamError("    gain: 1.5\n").what()), "value 1.5 out of range; expected 0 to 1");
}

// --- failing steps ----------------------------------------------------------------------------

std::string StepError(const std::string& plugin, double t) {
  PluginController c(Broken(plugin), nullptr, ModelSetup());
  std::vector<double> act;
  return What<ControllerError>([&] { c.Step(SensorsAt(t), act); });
}

void ExpectNamesPathAndTime(const std::string& msg, const std::string& plugin) {
  EXPECT_CONTAINS(msg, "controller plugin '" + Broken(plugin) + "'");
  EXPECT_CONTAINS(msg, "at t=0.250000 s");
}

TEST(PluginStep, HelperPassesTheExceptionMessageThrough) {
  const std::string msg = StepError("step_throws", 0.25);
  ExpectNamesPathAndTime(msg, "step_throws");
  EXPECT_CONTAINS(msg, "step failed: step_throws: lost track of the gait phase");
}

TEST(PluginStep, RawTableThrowingIsGuarded) {
  const std::string msg = StepError("raw_throws", 0.25);
  ExpectNamesPathAndTime(msg, "raw_throws");
  EXPECT_CONTAINS(msg, "threw an exception across the C boundary");
  EXPECT_CONTAINS(msg, "raw_throws: lookup table index out of bounds");
}

TEST(PluginStep, ErrorCodeWithMessage) {
  const std::string msg = StepError("step_error", 0.25);
  ExpectNamesPathAndTime(msg, "step_error");
  EXPECT_CONTAINS(msg, "step failed: step_error: joint sensor 'lf_elbow' out of calibration");
}

TEST(PluginStep, NaN) {
  const std::string msg = StepError("step_nan", 0.25);
  ExpectNamesPathAndTime(msg, "step_nan");
  EXPECT_CONTAINS(msg, "NaN");
  EXPECT_CONTAINS(msg, "'" + MuscleNames().at(3) + "'");
}

TEST(PluginStep, OutOfRangeActivation) {
  const std::string msg = StepError("step_range", 0.25);
  ExpectNamesPathAndTime(msg, "step_range");
  EXPECT_CONTAINS(msg, "activation 1.5 for muscle '" + MuscleNames().at(0) + "'");
  EXPECT_CONTAINS(msg, "[0, 1]");
}

TEST(PluginStep, WrongCount) {
  const std::string msg = StepError("step_count", 0.25);
  ExpectNamesPathAndTime(msg, "step_count");
  const size_t n = MuscleNames().size();
  EXPECT_CONTAINS(msg, "wrote " + std::to_string(n - 1) + " activations, expected " + std::to_string(n));
}

TEST(PluginStep, FailAtIsRespected) {
  // Before fail_at_s every broken step plugin behaves.
  const TrialConfig cfg = LoadTrialConfigString(
      "controller:\n  plugin: " + Broken("step_nan") + "\n  step_nan: {fail_at_s: 0.3}\n", "t.yaml");
  PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
  std::vector<double> act;
  c.Step(SensorsAt(0.25), act);
  ASSERT_EQ(act.size(), MuscleNames().size());
  for (size_t i = 0; i < act.size(); ++i) EXPECT_TRUE(act[i] == 0.0 || act[i] == 0.2) << MuscleNames()[i];
  EXPECT_CONTAINS(What<ControllerError>([&] { c.Step(SensorsAt(0.3), act); }), "at t=0.300000 s");
}

// --- through the trial runner -----------------------------------------------------------------

std::string StepThrowsTrial(double fail_at_s, double duration_s) {
  return "trial: {environment: ground, duration_s: " + std::to_string(duration_s) + ", seed: 1}\n" +
         "controller:\n  plugin: " + Broken("step_throws") + "\n  step_throws: {fail_at_s: " +
         std::to_string(fail_at_s) + "}\n";
}

TEST(PluginTrial, FailingStepStopsTheTrialKeepingTheSamples) {
  const TrialConfig cfg = LoadTrialConfigString(StepThrowsTrial(0.05, 0.2), "fail.yaml");
  const ModelParams model = LoadModelFile(FindConfigFile("model/salamander"));
  ControllerSetup setup = ModelSetup();
  setup.control_step_s = cfg.sim.control_step_s;
  PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, setup);
  const TrialResult r = RunTrial(cfg, model, c);
  EXPECT_EQ(r.status, "controller_failed");
  EXPECT_CONTAINS(r.diagnosis, "controller plugin '" + Broken("step_throws") + "'");
  EXPECT_CONTAINS(r.diagnosis, "step_throws: lost track of the gait phase");
  EXPECT_CONTAINS(r.diagnosis, "at t=0.050000 s");
  EXPECT_EQ(std::llround(r.sim_time_s * 1e6), 50000);
  ASSERT_FALSE(r.samples.empty());
  // Samples every 5 ms from 0 to the failure, the last one at the failure time.
  EXPECT_EQ(r.samples.size(), 11u);
  EXPECT_EQ(r.samples.front().utime, 0);
  EXPECT_EQ(r.samples.back().utime, 50000);
  EXPECT_DOUBLE_EQ(r.samples.back().time_s, 0.05);
}

// --- through salamander-sim -------------------------------------------------------------------

using salamander::testing_util::Quote;
using salamander::testing_util::RunResult;
using salamander::testing_util::Sim;
using salamander::testing_util::WorkFile;

TEST(PluginSim, FailingControllerExits2AndTheLogStaysReadable) {
  const std::string log = WorkFile("controller_failed.lcmlog");
  const std::string json = WorkFile("controller_failed.json");
  const RunResult r = Sim("--config standing --duration 0.2 --quiet --controller " + Quote(Broken("step_throws")) +
                    " --set controller.step_throws.fail_at_s=0.05 --log " + Quote(log) +
                    " --summary-json " + Quote(json));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_CONTAINS(r.out, "controller_failed");
  EXPECT_CONTAINS(r.out, "controller plugin '" + Broken("step_throws") + "'");
  EXPECT_CONTAINS(r.out, "at t=0.050000 s");

  const LogContents c = ReadLog(log);
  EXPECT_TRUE(c.has_record);
  EXPECT_EQ(c.record.controller_path, Broken("step_throws"));
  EXPECT_EQ(c.end_status, "controller_failed");
  EXPECT_CONTAINS(c.end_diagnosis, Broken("step_throws"));
  EXPECT_CONTAINS(c.end_diagnosis, "at t=0.050000 s");
  ASSERT_FALSE(c.samples.empty());
  EXPECT_EQ(c.samples.size(), 11u);
  EXPECT_EQ(c.samples.front().utime, 0);
  EXPECT_EQ(c.samples.back().utime, 50000);
  EXPECT_EQ(c.end_utime, 50000);

  std::ifstream in(json);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_CONTAINS(text, "\"status\": \"controller_failed\"");
}

// Issue 13: a truncated plugin killed the host with SIGBUS inside dlopen(); a plugin throwing
// from telemetry() or destroy() called std::terminate.
TEST(PluginSim, TruncatedPluginIsRefusedNotASigbus) {
  const std::string tonic = std::string(SALAMANDER_BUILD_PLUGIN_DIR) + "/tonic.so";
  std::ifstream in(tonic, std::ios::binary);
  ASSERT_TRUE(in) << tonic;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 20000u);
  const std::string cut = WorkFile("truncated_tonic.so");
  for (const size_t keep : {size_t{3000}, bytes.size() / 2, bytes.size() - 100}) {
    {
      std::ofstream out(cut, std::ios::binary | std::ios::trunc);
      out.write(bytes.data(), static_cast<std::streamsize>(keep));
    }
    const std::string msg = Load(cut);
    EXPECT_CONTAINS(msg, "controller plugin '" + cut + "'");
    EXPECT_CONTAINS(msg, "the file is truncated or corrupt: it is " + std::to_string(keep) + " bytes");
    EXPECT_CONTAINS(msg, "rebuild or reinstall the plugin");
    EXPECT_CONTAINS(What<PluginError>([&] { DescribePlugin(cut); }), "truncated");
  }
  // The same through salamander-sim, --describe-plugin included: exit 1 with the message.
  for (const std::string& args : {"--config standing --duration 0.1 --controller " + Quote(cut),
                                  "--describe-plugin " + Quote(cut)}) {
    const RunResult r = Sim(args);
    EXPECT_EQ(r.rc, 1) << args << "\n" << r.out;
    EXPECT_CONTAINS(r.out, "the file is truncated or corrupt");
  }
}

TEST(PluginSim, ThrowingTelemetryAndDestroyAreGuarded) {
  const std::string log = WorkFile("telemetry_throws.lcmlog");
  const RunResult r = Sim("--config standing --duration 0.1 --quiet --controller " + Quote(Broken("telemetry_throws")) +
                          " --log " + Quote(log));
  // telemetry() is called for the first sample: the trial ends there as the controller's failure.
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_CONTAINS(r.out, "controller_failed");
  EXPECT_CONTAINS(r.out, "controller plugin '" + Broken("telemetry_throws") +
                             "': telemetry() threw an exception across the C boundary: telemetry_throws: no such channel");
  // destroy() threw after the summary: reported, not std::terminate.
  EXPECT_CONTAINS(r.out, "destroy() threw an exception across the C boundary: telemetry_throws: destroy failed");
  const LogContents c = ReadLog(log);
  EXPECT_EQ(c.end_status, "controller_failed");
}

TEST(PluginSim, BadPluginsExit1) {
  RunResult r = Sim("--config standing --duration 0.1 --controller cgp");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown controller 'cgp'; known: cpg, prescribed, tonic");

  r = Sim("--config standing --duration 0.1 --controller " + Quote(Broken("missing")));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "'" + Broken("missing") + "': file not found");

  r = Sim("--config standing --duration 0.1 --controller " + Quote(Broken("wrong_abi")));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "plugin ABI version 99");

  r = Sim("--config standing --duration 0.1 --controller " + Quote(Broken("params")) +
          " --set controller.params.gain=2");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'controller.params.gain=2': parameter 'gain'");
  EXPECT_CONTAINS(r.out, "parameter 'gain'");
  EXPECT_CONTAINS(r.out, "out of range");
  EXPECT_CONTAINS(r.out, Broken("params"));
}

}  // namespace
