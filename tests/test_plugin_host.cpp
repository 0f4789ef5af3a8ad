// The plugin host (salamander/plugin_loader.hpp) against broken plugins (tests/broken_plugins):
// each is rejected with an error naming the plugin's path and what is wrong. Then a failing
// controller through the trial runner (status controller_failed, samples kept) and through
// salamander-sim (exit 2, the --log still readable).
#include <gtest/gtest.h>

#include "config_catch.hpp"

#include "sim_runner.hpp"
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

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

using salamander::testing_util::What;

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
  EXPECT_CONTAINS(msg, "this host loads versions " + std::to_string(SALAMANDER_PLUGIN_ABI_VERSION_MIN) + " to " +
                           std::to_string(SALAMANDER_PLUGIN_ABI_VERSION));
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
  EXPECT_CONTAINS(msg, "unknown controller 'cgp' (did you mean 'cpg'?); known: cpg, prescribed, tonic");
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
  // The record names the plugin's file, not where it lives on this machine (issue 14).
  EXPECT_EQ(c.record.controller_path, "step_throws.so");
  ASSERT_TRUE(c.has_manifest);
  EXPECT_EQ(c.manifest.controller_file, "step_throws.so");
  EXPECT_EQ(c.manifest.controller_kind, "plugin");
  EXPECT_EQ(c.manifest.plugin_abi, 2);
  EXPECT_CONTAINS(c.manifest.controller_params_yaml, "fail_at_s: 0.05");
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
  EXPECT_CONTAINS(r.out, "unknown controller 'cgp' (did you mean 'cpg'?); known: cpg, prescribed, tonic");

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

// --- the plugin guard (issue 13): crashes, exit() and hangs inside plugin code -----------------

TEST(PluginSim, CrashesInsidePluginCodeAreNamedAndExit2) {
  const std::string path = Broken("step_crash");
  const struct {
    const char* how;
    const char* says;
  } cases[] = {{"segv", "the plugin crashed with SIGSEGV (invalid memory access) at address 0x0"},
               {"abort", "the plugin crashed with SIGABRT"},
               {"fpe", "the plugin crashed with SIGFPE"},
               {"ill", "the plugin crashed with SIGILL"},
               {"overflow", "the plugin crashed with SIGSEGV"},
               {"exit", "the plugin called exit(); the trial did not finish (exit 2)"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.how);
    const std::string log = WorkFile(std::string("crash_") + c.how + ".lcmlog");
    const std::string json = WorkFile(std::string("crash_") + c.how + ".json");
    const RunResult r = Sim("--config standing --duration 0.2 --quiet --controller " + Quote(path) +
                            " --set controller.step_crash.how=" + c.how +
                            " --set controller.step_crash.fail_at_s=0.05 --log " + Quote(log) +
                            " --summary-json " + Quote(json));
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_CONTAINS(r.out, "salamander-sim: controller plugin 'step_crash' (" + path + "), in step() at t=0.050000 s: ");
    EXPECT_CONTAINS(r.out, c.says);
    EXPECT_CONTAINS(r.out, "The log, if any, is readable up to its last event; no summary was written.");
    // The log holds every sample up to the crash (one per 5 ms: 0 ... 0.05 s), and no end.
    const LogContents l = ReadLog(log);
    EXPECT_TRUE(l.has_record);
    EXPECT_EQ(l.samples.size(), 11u);
    if (!l.samples.empty()) {
      EXPECT_EQ(l.samples.back().utime, 50000);
    }
    EXPECT_TRUE(l.end_status.empty()) << l.end_status;
    EXPECT_FALSE(std::filesystem::exists(json));
  }
}

TEST(PluginSim, HangingPluginCallsHitTheWatchdog) {
  RunResult r = Sim("--config standing --duration 0.2 --quiet --plugin-timeout 0.5 --controller " +
                    Quote(Broken("step_hangs")) + " --set controller.step_hangs.fail_at_s=0.05");
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_CONTAINS(r.out, "controller plugin 'step_hangs' (" + Broken("step_hangs") +
                             "), in step() at t=0.050000 s: the plugin did not return within 0.500000 s, the plugin "
                             "watchdog's limit (--plugin-timeout S; 0 = off)");
  r = Sim("--config standing --duration 0.2 --quiet --plugin-timeout 0.5 --controller " + Quote(Broken("create_hangs")));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_CONTAINS(r.out, "controller plugin 'create_hangs' (" + Broken("create_hangs") +
                             "), in create(): the plugin did not return within 0.500000 s");
  r = Sim("--config standing --duration 0.1 --plugin-timeout -1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "--plugin-timeout: expected seconds >= 0 (0 = no limit)");
}

// Starts salamander-sim with `args` (output to `out_path`), returns its pid.
pid_t SpawnSim(const std::vector<std::string>& args, const std::string& out_path) {
  std::vector<std::string> argv_s = {SALAMANDER_SIM_EXE};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, SALAMANDER_SIM_EXE, &fa, nullptr, argv.data(), ::environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// One SIGTERM (or SIGINT) ends the process within a second even while the plugin is stuck in
// step() with the watchdog off; the log stays readable.
TEST(PluginSim, OneSignalEndsARunWhosePluginHangs) {
  for (const int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig == SIGTERM ? "SIGTERM" : "SIGINT");
    const std::string log = WorkFile(std::string("hang_signal_") + std::to_string(sig) + ".lcmlog");
    const std::string out = WorkFile(std::string("hang_signal_") + std::to_string(sig) + ".out");
    const pid_t pid = SpawnSim({"--config", "standing", "--duration", "1", "--quiet", "--plugin-timeout", "0",
                                "--controller", Broken("step_hangs"), "--set", "controller.step_hangs.fail_at_s=0.05",
                                "--log", log},
                               out);
    ASSERT_GT(pid, 0);
    // Wait until the trial is stuck: the sample of t=0.05 s is in the log (and a little more).
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      std::error_code ec;
      try {
        if (std::filesystem::file_size(log, ec) > 0 && ReadLog(log).samples.size() >= 11) break;
      } catch (const TelemetryError&) {  // read while an event was half written: try again
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ASSERT_EQ(kill(pid, sig), 0);
    const auto k0 = std::chrono::steady_clock::now();
    int status = 0;
    pid_t done = 0;
    while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - k0 < std::chrono::seconds(20))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - k0).count();
    if (done == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      FAIL() << "still running 20 s after the signal";
    }
    std::printf("  exited %.3f s after the signal (the grace time is 0.75 s)\n", waited);
    EXPECT_LT(waited, 3.0);  // "within a second", with room for a loaded machine
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    const std::string text = ReadText(out);
    EXPECT_CONTAINS(text, std::string("salamander-sim: ") + (sig == SIGTERM ? "SIGTERM" : "SIGINT") +
                              ": the trial did not stop within 0.750000 s (controller plugin 'step_hangs' (" +
                              Broken("step_hangs") + "), in step() at t=0.050000 s for ");
    const LogContents l = ReadLog(log);
    EXPECT_EQ(l.samples.size(), 11u);
  }
}

// Issue 13: a plugin reporting 2^60 telemetry values or a 2^60-byte state gave a raw allocation
// error (exit 1) naming nothing; now it is the plugin's failure, by name.
TEST(PluginHost, AbsurdCountsAreThePluginsFailure) {
  PluginController c(Broken("huge_counts"), nullptr, ModelSetup());
  EXPECT_CONTAINS(What<ControllerError>([&] { c.Telemetry(); }),
                  "controller plugin '" + Broken("huge_counts") +
                      "': telemetry() reports 1152921504606846976 values; a plugin may report at most 4096");
  EXPECT_CONTAINS(What<ControllerError>([&] { c.SaveState(); }),
                  "state_size() reports 1152921504606846976 bytes; a controller's state may have at most 67108864");
  const RunResult r = Sim("--config standing --duration 0.1 --quiet --controller " + Quote(Broken("huge_counts")));
  EXPECT_EQ(r.rc, 2) << r.out;
  EXPECT_CONTAINS(r.out, "controller_failed");
  EXPECT_CONTAINS(r.out, "telemetry() reports 1152921504606846976 values");
  // A snapshot asks for the state: the same failure, by name, and no snapshot file.
  const std::string snap = WorkFile("huge_state.snapshot");
  const RunResult s = Sim("--config standing --duration 0.1 --quiet --controller " + Quote(Broken("huge_state")) +
                          " --snapshot-at 0.05 --snapshot " + Quote(snap));
  EXPECT_EQ(s.rc, 2) << s.out;
  EXPECT_CONTAINS(s.out, "controller_failed");
  EXPECT_CONTAINS(s.out, "controller plugin '" + Broken("huge_state") +
                             "': state_size() reports 1152921504606846976 bytes; a controller's state may have at most");
  EXPECT_FALSE(std::filesystem::exists(snap));
}

// --- plugin ABI 2 (issue 14): the gait declared, ABI-1 plugins still loaded ----------------------

TEST(PluginAbi, Abi1PluginsStillLoadAndRun) {
  const TrialConfig cfg = LoadTrialConfigString(
      "trial: {environment: ground, duration_s: 0.1, seed: 1}\ncontroller:\n  plugin: " + Broken("abi1") + "\n",
      "abi1.yaml");
  const ModelParams model = LoadModelFile(FindConfigFile("model/salamander"));
  PluginController c(ResolveTrialPlugin(cfg), nullptr, ModelSetup());
  EXPECT_EQ(c.abi_version(), 1u);
  EXPECT_EQ(c.name(), "abi1");
  // Its gait period comes from its "frequency_Hz" telemetry value, the ABI-1 convention.
  EXPECT_EQ(c.Gait().period_s, 1.0 / 1.25);
  // It runs: its step() refuses sensors in any layout but ABI 1's.
  const TrialResult r = RunTrial(cfg, model, c);
  EXPECT_EQ(r.status, "ok") << r.diagnosis;
  ASSERT_EQ(r.samples.size(), 21u);
  for (const Sample& s : r.samples) EXPECT_EQ(s.gait_period_s, 0.8);
}

TEST(PluginAbi, Abi2PluginsDeclareTheirGait) {
  const ModelParams model = LoadModelFile(FindConfigFile("model/salamander"));
  {
    const TrialConfig cfg = LoadTrialConfig(FindConfigFile("walking"), {"trial.duration_s=0.02"});
    PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
    EXPECT_EQ(c.abi_version(), 2u);
    const ControllerGait g = c.Gait();
    EXPECT_EQ(g.period_s, 0.5);  // the paper's 2 Hz
    EXPECT_EQ(g.drive, 0.0);
    const TrialResult r = RunTrial(cfg, model, c);
    EXPECT_EQ(r.samples.back().gait_period_s, 0.5);
  }
  {
    const TrialConfig cfg = LoadTrialConfig(FindConfigFile("cpg-walking"), {"trial.duration_s=0.02"});
    PluginController c(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
    const TrialResult r = RunTrial(cfg, model, c);
    ASSERT_EQ(r.status, "ok") << r.diagnosis;
    const Sample& s = r.samples.back();
    EXPECT_GT(s.drive, 0.0);
    EXPECT_EQ(s.drive_threshold, 3.0);  // limb_d_high's default: above it the limbs stop
    EXPECT_LT(s.drive, s.drive_threshold);  // walking
    EXPECT_GT(s.gait_period_s, 0.0);
  }
}

}  // namespace
