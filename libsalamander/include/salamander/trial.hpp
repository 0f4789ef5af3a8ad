#pragma once
/// @file trial.hpp  One trial: config in, simulation + controller stepped in lock-step,
/// samples recorded and handed to observers, metrics out (DESIGN 8, 10, 10a).
#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/controller.hpp"
#include "salamander/metrics.hpp"
#include "salamander/model.hpp"
#include "salamander/sample.hpp"
#include "salamander/simulation.hpp"
#include "salamander/telemetry.hpp"

namespace salamander {

/// A trial file (config/trials/*.yaml) after --set overrides, with defaults filled in.
/// Trial files may set only trial settings and controller parameters (DESIGN 10b):
/// top-level keys trial, simulation, telemetry, controller.
struct TrialConfig {
  ConfigNode root;        ///< the resolved document (Dump() prints it)
  std::string file;
  SimulationSettings sim; ///< environment, control step, seed, integrator
  double duration_s = 10.0;
  double stimulation_end_s = -1;   ///< turning trials: metrics take the heading before it
  double cycle_period_s = 0;       ///< 0: from the controller's "frequency_Hz" telemetry
  double telemetry_period_s = 0.005;  ///< recorder and telemetry period (whole control steps)
  std::string channel_prefix = "SAL_";
  std::string controller;          ///< plugin name or path (controller.plugin), as written
  /// The folder a relative controller.plugin path is taken against (ResolveTrialPlugin): the
  /// absolute folder of the config file that holds the value; "" (the current directory) when
  /// the value came from the command line (--controller, --set) or from text in memory.
  std::string controller_base_dir;
  bool has_controller_section = false;
  ConfigNode controller_section;   ///< controller.<plugin name>, if present
};

/// The longest trial, in simulated seconds (trial.duration_s, --duration): 1e6 s (11.6 days;
/// 1e9 ticks at the default 1 ms control step). A trial has at least one control step.
inline constexpr double kMaxTrialDurationS = 1e6;
/// The longest LCM channel name (LCM_MAX_CHANNEL_NAME_LENGTH of lcm.h).
inline constexpr size_t kMaxLcmChannelLength = 63;

/// Every numeric key of a trial file with its unit and range: the one declaration the loader
/// checks every read against (trial.seed is read as a full unsigned 64-bit integer).
const std::vector<NumericKey>& TrialNumericKeys();
/// The longest telemetry.channel_prefix: kMaxLcmChannelLength minus the longest channel name
/// the telemetry appends (MUSCLE_ACTIVATION: 63 - 17 = 46).
size_t MaxChannelPrefixLength();

/// Applies "a.b=value" arguments of --set to `root` in order; messages name the argument
/// ("--set 'trial.seed=x': ...", or `option` instead of --set, e.g. --model-set). @throws ConfigError.
void ApplySetArguments(ConfigNode& root, const std::vector<std::string>& sets, const std::string& option = "--set");

/// Loads a trial file and applies `sets` ("a.b=value", in order).
/// @throws ConfigError with file:line (or "--set 'ARG'").
TrialConfig LoadTrialConfig(const std::string& path, const std::vector<std::string>& sets = {});
/// Same from an already loaded document (e.g. after edits by a tool).
TrialConfig LoadTrialConfigNode(ConfigNode root, const std::vector<std::string>& sets = {});
/// Same from text (tests).
TrialConfig LoadTrialConfigString(const std::string& text, const std::string& source,
                                  const std::vector<std::string>& sets = {});

/// True if `spec` of --config/--model is a path (used as written, relative to the current
/// directory): it is absolute, starts with "./" or "../", or has a folder and ends in ".yaml" or
/// ".yml" (config/trials/walking.yaml). Anything else is a name ("walking", "trials/walking",
/// "model/salamander"); "walking.yaml" is the name walking.
bool IsConfigPath(const std::string& spec);

/// The folders a config name is looked up in, in order: each of SALAMANDER_CONFIG_PATH
/// (colon-separated), the source tree's config/ (only when the library runs from its build
/// tree), <prefix>/share/salamander/config. Never the current directory.
std::vector<std::string> ConfigSearchPath();
/// The project's own config folders of ConfigSearchPath(), without SALAMANDER_CONFIG_PATH's
/// (where the paper's model, config/model/salamander.yaml, is looked for as the reference).
std::vector<std::string> ProjectConfigDirs();

/// Finds a config: a path (IsConfigPath) as written; a name as DIR/NAME.yaml, then
/// DIR/trials/NAME.yaml for each DIR of ConfigSearchPath(). @throws std::runtime_error listing
/// what was tried.
/// A name may carry its extension ("walking.yaml" = walking). If a file of that name sits in the
/// current directory (it is never used), `note` receives a sentence saying so.
std::string FindConfigFile(const std::string& name_or_path, std::string* note = nullptr);

/// A trial config found by name: its name, file, and the first sentence of its leading comment.
struct TrialConfigInfo {
  std::string name, path, summary;
};
/// Every trials/NAME.yaml in the config folders (ConfigSearchPath order; the first of a name
/// wins, as in FindConfigFile), sorted by name within a folder.
std::vector<TrialConfigInfo> ListTrialConfigs();

/// Receives the trial's record (once, before the first sample), every recorded sample (at the
/// telemetry period) and the trial's end.
class TrialObserver {
 public:
  virtual ~TrialObserver() = default;
  virtual void OnStart(const TrialRecord& record, const TrialManifest& manifest) {
    (void)record;
    (void)manifest;
  }
  virtual void OnSample(const Sample& sample,
                        const std::vector<std::pair<std::string, double>>& controller_values) = 0;
  virtual void OnEnd(const Sample& last, const std::string& status, const std::string& diagnosis) {
    (void)last;
    (void)status;
    (void)diagnosis;
  }
};

/// Writes the record and the manifest, streams every sample to a TelemetryWriter (LCM URL and/or
/// log file) and writes the trial end, then closes the writer so the log is complete however
/// the trial stopped.
class TelemetryObserver : public TrialObserver {
 public:
  explicit TelemetryObserver(TelemetryWriter* writer) : writer_(writer) {}
  void OnStart(const TrialRecord& record, const TrialManifest& manifest) override;
  void OnSample(const Sample& sample,
                const std::vector<std::pair<std::string, double>>& controller_values) override;
  void OnEnd(const Sample& last, const std::string& status, const std::string& diagnosis) override;

 private:
  TelemetryWriter* writer_;
  std::vector<std::string> names_;
  std::vector<double> values_;
};

struct TrialOptions {
  std::vector<TrialObserver*> observers;
  /// Polled once per tick; non-zero stops the trial after the current tick (status interrupted).
  const volatile std::sig_atomic_t* stop_flag = nullptr;
  /// Called about every 1% of the trial with (sim time, duration).
  std::function<void(double, double)> progress;
  double realtime_factor = 0;   ///< > 0: pace the trial at this multiple of wall time
  double snapshot_at_s = -1;    ///< write a snapshot when the trial reaches this time
  std::string snapshot_path;
  /// Continue from a snapshot instead of the initial state. Refused (std::runtime_error naming
  /// the file) when it is corrupt (checksum, sizes) or was taken with another trial config,
  /// model or controller (a plugin's name, version and resolved parameters; another
  /// Controller's name()).
  std::string resume_path;
};

/// How a trial ended. One enum with one string form (StatusName), used by the summary, the
/// log's TRIAL_END, the bindings (salamander.STATUSES), salamander.log and the docs.
enum class TrialStatus {
  kOk,                ///< "ok": ran to its duration
  kFell,              ///< "fell": a trunk segment tilted past 90 deg (a result: the software worked)
  kDiverged,          ///< "diverged": a numerical fault
  kControllerFailed,  ///< "controller_failed": the controller threw or returned bad activations
  kInterrupted,       ///< "interrupted": the stop flag (SIGINT/SIGTERM)
  kTelemetryFailed,   ///< "telemetry_failed": an observer (the log, LCM) failed
};
const char* StatusName(TrialStatus status);
/// Every status, ok first.
const std::vector<TrialStatus>& AllTrialStatuses();
/// The status called `name` (StatusName); false if there is none.
bool ParseTrialStatus(const std::string& name, TrialStatus* status);

struct TrialResult {
  TrialStatus outcome = TrialStatus::kOk;
  /// StatusName(outcome).
  std::string status = "ok";
  std::string diagnosis;
  double sim_time_s = 0;
  double wall_s = 0;
  double real_time_factor = 0;
  IntegratorStats integrator{};  ///< the trial's integrator work
  double controller_wall_s = 0;  ///< wall time inside the controller's Step() (sensors included)
  Metrics metrics{};
  bool has_metrics = false;
  std::vector<Sample> samples;
  double foot_down_threshold_N = 0;
  std::string sim_description;
};

/// One trial as an object: the simulation and the controller stepped in lock-step, one
/// control tick per Step(), samples recorded at the telemetry period and handed to the
/// observers, metrics at the end. RunTrial() is Trial(...).Run().
///
///   salamander::Trial trial(config, model, controller);
///   while (trial.Step()) { /* read trial.simulation(), trial.samples().back() */ }
///   const salamander::TrialResult& r = trial.Finish();
///
/// A failing trial never throws: a numerical fault, a fall, a controller failure, a failing
/// observer or the stop flag end it with a status and diagnosis, keeping what was recorded.
class Trial {
 public:
  /// Builds the simulation (and resumes from options.resume_path if given) and records the
  /// first sample. `controller` must outlive the trial. @throws std::invalid_argument for bad
  /// settings (duration, snapshot time), std::runtime_error for an unreadable snapshot.
  Trial(const TrialConfig& config, const ModelParams& model, Controller& controller, TrialOptions options = {});
  ~Trial();
  Trial(const Trial&) = delete;
  Trial& operator=(const Trial&) = delete;

  /// One control tick with the controller's activations. Returns false once the trial has
  /// ended: its duration reached, or a status other than "ok" (then status() says why). Calls
  /// after the end do nothing and return false.
  bool Step();
  /// One control tick with these activations instead of the controller's (num_muscles()
  /// values in [0, 1], Simulation::muscle_names() order); the controller is not stepped.
  /// @throws ControllerError for a wrong size or a value out of range (the trial goes on).
  bool Step(const std::vector<double>& activations);
  /// Steps to the end, then Finish().
  const TrialResult& Run();
  /// Ends the trial where it is: records the last state, tells the observers the end (status,
  /// diagnosis), computes the metrics. Idempotent; Step() returns false afterwards. A Trial
  /// destroyed without Finish() tells its observers nothing (a log then has no TRIAL_END, as
  /// after a killed run).
  const TrialResult& Finish();

  bool done() const;
  /// "ok" while running and for a trial that reached its duration; else see TrialResult::status.
  const std::string& status() const;
  const std::string& diagnosis() const;
  /// The samples recorded so far (at the telemetry period; the first at the start).
  const std::vector<Sample>& samples() const;
  const Simulation& simulation() const;
  /// Control ticks of the whole trial (duration / control step).
  int64_t num_ticks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs a trial: Trial(config, model, controller, options).Run(). Never throws for a failing
/// trial: divergence and controller failures end it with a status and diagnosis, keeping what
/// was recorded. @throws for bad settings.
TrialResult RunTrial(const TrialConfig& config, const ModelParams& model, Controller& controller,
                     const TrialOptions& options = {});

/// Metrics options for a trial (cycle period, environment, body facts from the model
/// parameters) — the one definition used by the simulator and by log analysis.
MetricsOptions TrialMetricsOptions(const TrialConfig& config, const ModelParams& model,
                                   double controller_frequency_hz);
/// Same from the controller's declared gait period (ControllerGait::period_s; 0: none).
MetricsOptions TrialMetricsOptionsForPeriod(const TrialConfig& config, const ModelParams& model,
                                            double gait_period_s);

/// The record a log starts with (trial_record_t, frozen since 0.1): the resolved config, the
/// controller's name, plugin file name (no folder) and version, a model summary, seed,
/// foot-down threshold, periods and names. Trial sends it to its observers before the first
/// sample.
TrialRecord MakeTrialRecord(const TrialConfig& config, const ModelParams& model, const Controller& controller);
/// The complete record (trial_manifest_t): trial, model and plugin parameter texts and hashes.
/// The model text is the loaded document if it still gives the model's values, else empty.
TrialManifest MakeTrialManifest(const TrialConfig& config, const ModelParams& model, const Controller& controller);

/// The library's version (project(VERSION)).
const char* LibraryVersion();

}  // namespace salamander
