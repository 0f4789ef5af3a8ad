#include "sim_app.hpp"

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/files.hpp"
#include "salamander/metrics.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_guard.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"
#include "salamander/trial_spec.hpp"

namespace salamander::tools {
namespace {

// Set by the first SIGINT/SIGTERM (the plugin guard's handler); the trial polls it every tick.
volatile std::sig_atomic_t g_stop = 0;

const char* kHelp = R"(usage: salamander-sim --config FILE|NAME [options]

Runs one trial of the salamander model and prints a summary.

  --config FILE|NAME     trial file (a path: absolute, ./ or ../, or a folder and .yaml), or a
                         name looked up in the config folders below (e.g. walking, walking.yaml)
  --model FILE|NAME      model file or name (default: model/salamander, the paper's)
  --model-set KEY=VALUE  override a key of the model by its dotted path, e.g.
                         --model-set ground.foot_friction=0.5 (repeatable): a model variant,
                         labelled in the summary ("model": its hash, "model_variant": the
                         number of values that differ from the paper's model) and the log
  --controller NAME|PATH controller plugin; replaces the config's controller section
                         (its parameters take their defaults unless --set gives them)
  --set KEY=VALUE        override a key of the trial file by its dotted path, e.g.
                         --set controller.prescribed.frequency_Hz=1.5 (repeatable)
  --duration S           simulated seconds (overrides trial.duration_s): at least one control
                         step, at most 1e6 s
  --seed N               seed (overrides trial.seed): an integer from 0 to 2^64-1
  --summary-json FILE    write the summary as JSON (stable keys)
  --timing-json FILE     write the wall-clock figures as JSON: trial wall time, time inside
                         the controller, integrator steps, attempts and realizations
  --lcm-url URL          publish telemetry to an LCM URL (udpm://, file://...?mode=w, memq://)
  --log FILE             write an LCM log directly (event time = simulated microseconds)
  --realtime R           pace the trial at R x wall time (for live viewing)
  --snapshot-at T        at simulated time T (within the trial) write a snapshot to --snapshot FILE
  --snapshot FILE
  --resume FILE          continue a trial from a snapshot (same config, model and controller)
  --print-config         print the resolved config (trial, plugin parameters, model) and exit
  --list-plugins         list the controller plugins found, with the search path
  --list-configs         list the trial configs found by name, each with its first sentence
  --describe-plugin NAME|PATH  print a plugin's declared parameters (name, type, unit,
                         default, range) as a Markdown table
  --plugin-timeout S     the longest one call into the controller plugin may take (default
                         10 s; 0 = no limit): past it the run ends with a diagnosis, exit 2
  --quiet                no progress bar and no summary table
  --help, --version

Plugins (--controller, --describe-plugin, a trial's controller.plugin) are a path or a name.
A value with a '/' is a path: an absolute one is used as is; a relative one given on the
command line (--controller ./x.so, --set controller.plugin=sub/x.so) is taken against the
current directory, one written in a config file (plugin: ./x.so, sub/x.so, ../x.so) against
the folder of that config file, wherever salamander-sim runs. A value without '/' is a name,
looked up as DIR/NAME.so in these folders in order, first match wins: each folder of
SALAMANDER_PLUGIN_PATH (colon-separated; each must be absolute, a relative entry is an error),
the build tree's plugins (only when running from the build tree),
<prefix>/lib/salamander/plugins. A name is never looked up in the current directory, and x.so
without a slash is the name x: write ./x.so for a file there. When a plugin found in
SALAMANDER_PLUGIN_PATH hides a built-in one of the same name, a note on stderr says so (and
--list-plugins marks it). Nothing is loaded before these checks pass; the plugin's declared
parameters are checked on loading (exit 1 if malformed), and its texts are printed with
control characters escaped (\xNN).

Configs (--config, --model): a config or model given by name (no leading /,
./ or ../, no folder with .yaml or .yml; e.g. walking, walking.yaml, trials/walking) is
looked up as DIR/NAME.yaml, then DIR/trials/NAME.yaml, in these folders in order: each folder
of SALAMANDER_CONFIG_PATH (colon-separated), the source tree's config/ (only when running from
the build tree), <prefix>/share/salamander/config. Never in the current directory: write a
file there as ./NAME.yaml. Both lists of folders, as this installation sees them, are printed
at the end of --help.

Files: outputs (--log, a file:// --lcm-url with mode=w or a, --summary-json, --timing-json,
--snapshot) are checked before the trial runs: their directories must exist and be writable,
no two may be the same file, and none may be an input (--config, --model, --resume, the
plugin); /dev/null and other character devices are exempt. JSON and snapshot files are
written to a temporary file and renamed; the log is written in place. A write error of any
output is an error (exit 1).

Snapshots: --resume restores what --snapshot saved (time, q, u, held activations, heading,
muscle work, the integrator's predicted next step, the controller's state, the samples so far).
With semi_explicit_euler2 (the default), rk3, rk_merson and verlet the resumed trial is
bit-identical to the uninterrupted one. With cpodes (internal BDF history that is not saved)
and with the cpg plugin's default CVODE mode (restart_each_tick: false) it agrees only to the
integrators' accuracy.
A snapshot taken with another trial config, model or controller (plugin name, version,
parameters), or a damaged or cut-short file (size field and checksum), is refused naming
what differs (exit 1).

Plugin crashes: a plugin that crashes (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT), calls exit()
or hangs inside one of its calls ends the run with a message naming the plugin, its path, the
call and the simulated time, and exit 2; the log is readable up to its last event, no summary
is written. One SIGINT or SIGTERM stops the trial at the next tick (summary and log complete);
if the plugin does not return within 0.75 s the process leaves anyway; a second signal leaves
at once.

Exit codes: 0 ok, or fell (a trunk segment tilted past 90 degrees: the animal fell over, the
trial stops there; a result, not a fault); 1 bad input (config, flags, plugin); 2 the trial
diverged or the controller failed, crashed, exited or hung; 130/143 interrupted by SIGINT/SIGTERM.
)";

struct Args {
  std::string config, model = "model/salamander", controller, summary_json, timing_json, lcm_url, log,
                      snapshot, resume;
  std::vector<std::string> sets, model_sets;
  std::string duration, seed;  // as given; checked by the config loader against the key table
  double realtime = 0, snapshot_at = -1, plugin_timeout = kDefaultPluginCallTimeoutS;
  bool print_config = false, list_plugins = false, list_configs = false, quiet = false;
  std::string describe_plugin;
};

// The options --help lists (each line's leading "  --name"), for suggestions.
std::vector<std::string> HelpOptions(const char* help) {
  std::vector<std::string> out;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("  --", 0) == 0) out.push_back(line.substr(2, line.find(' ', 2) - 2));
  return out;
}

[[noreturn]] void Usage(const std::string& msg) {
  throw std::invalid_argument(msg + " (see salamander-sim --help)");
}

// The log an LCM file:// URL writes ("file:///x.lcmlog?mode=w" or mode=a), else "".
std::string LcmUrlLogPath(const std::string& url) {
  if (url.rfind("file://", 0) != 0) return "";
  const auto q = url.find('?');
  const std::string path = url.substr(7, q == std::string::npos ? std::string::npos : q - 7);
  const std::string query = q == std::string::npos ? "" : url.substr(q + 1);
  const bool writes = ("&" + query + "&").find("&mode=w") != std::string::npos ||
                      ("&" + query + "&").find("&mode=a") != std::string::npos;
  return writes ? path : "";
}

std::string FormatG(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double ParseNumber(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(d)) Usage(flag + ": expected a number, found '" + v + "'");
  return d;
}

Args Parse(int argc, char** argv, bool* done) {
  Args a;
  *done = false;
  for (int i = 1; i < argc; ++i) {
    std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage(f + " needs a value");
      return argv[++i];
    };
    if (f == "--help" || f == "-h") {
      std::cout << kHelp << "\nConfig folders searched for a name, in order (this installation):\n";
      for (const auto& d : ConfigSearchPath()) std::cout << "  " << d << "\n";
      std::cout << "Plugin folders searched for a name, in order (this installation):\n";
      try {
        for (const auto& d : PluginSearchPath()) std::cout << "  " << d << "\n";
      } catch (const PluginError& e) {
        std::cout << "  (none: " << e.what() << ")\n";
      }
      *done = true;
      return a;
    } else if (f == "--version") {
      std::cout << "salamander-sim " << LibraryVersion() << "\n";
      *done = true;
      return a;
    } else if (f == "--config") a.config = value();
    else if (f == "--model") a.model = value();
    else if (f == "--controller") a.controller = value();
    else if (f == "--set") a.sets.push_back(value());
    else if (f == "--model-set") a.model_sets.push_back(value());
    else if (f == "--duration") a.duration = value();
    else if (f == "--seed") a.seed = value();
    else if (f == "--summary-json") a.summary_json = value();
    else if (f == "--timing-json") a.timing_json = value();
    else if (f == "--lcm-url") a.lcm_url = value();
    else if (f == "--log") a.log = value();
    else if (f == "--realtime") {
      a.realtime = ParseNumber(f, value());
      if (!(a.realtime > 0)) Usage("--realtime: expected a positive factor");
    } else if (f == "--snapshot-at") {
      a.snapshot_at = ParseNumber(f, value());
      if (a.snapshot_at < 0) Usage("--snapshot-at: expected a time >= 0 s within the trial");
    }
    else if (f == "--snapshot") a.snapshot = value();
    else if (f == "--resume") a.resume = value();
    else if (f == "--print-config") a.print_config = true;
    else if (f == "--list-plugins") a.list_plugins = true;
    else if (f == "--list-configs") a.list_configs = true;
    else if (f == "--describe-plugin") a.describe_plugin = value();
    else if (f == "--plugin-timeout") {
      a.plugin_timeout = ParseNumber(f, value());
      if (a.plugin_timeout < 0) Usage("--plugin-timeout: expected seconds >= 0 (0 = no limit)");
    } else if (f == "--quiet") a.quiet = true;
    else Usage("unknown option '" + f + "'" + DidYouMean(f, HelpOptions(kHelp)));
  }
  if (a.snapshot_at >= 0 && a.snapshot.empty()) Usage("--snapshot-at needs --snapshot FILE");
  if (!a.snapshot.empty() && a.snapshot_at < 0) Usage("--snapshot needs --snapshot-at T");
  return a;
}

// The metrics part of the text summary. A metric that could not be measured prints its reason
// (Metrics::undefined) instead of nan; in water the gait lines say they do not apply.
void PrintMetricsText(const Metrics& m) {
  if (std::isfinite(m.speed_m_s))
    std::printf("distance %.4f m; speed %.4f m/s = %.3f body lengths/s (window %.2f-%.2f s, %d cycles)\n",
                m.distance_m, m.speed_m_s, m.speed_bl_s, m.window_start_s, m.window_end_s, m.num_cycles);
  else
    std::printf("distance %s; speed %s\n", MetricText(m, "distance_m", m.distance_m, "%.4f m").c_str(),
                MetricText(m, "speed_m_s", m.speed_m_s, "%.4f m/s").c_str());  // the reason names the window
  std::printf("heading change %s; upright %s; forward %s\n",
              MetricText(m, "heading_change_deg", m.heading_change_deg, "%.1f deg").c_str(),
              m.upright ? "yes" : "no", m.forward ? "yes" : "no");
  std::printf("%s", GaitLinesText(m).c_str());
  std::printf("muscle work %s; cost of transport %s\n", MetricText(m, "muscle_work_J", m.muscle_work_J, "%.4g J").c_str(),
              MetricText(m, "cost_of_transport", m.cost_of_transport, "%.4g").c_str());
}

void PrintSummary(const TrialResult& r, const Metrics& m) {
  std::printf("status: %s%s%s\n", r.status.c_str(), r.diagnosis.empty() ? "" : " — ", r.diagnosis.c_str());
  std::printf("simulated %.3f s in %.3f s wall: real-time factor %.2f (%lld integrator steps)\n",
              r.sim_time_s, r.wall_s, r.real_time_factor, static_cast<long long>(r.integrator.steps));
  std::printf("integrator work: %lld steps attempted (%lld failed the error test), %lld realizations\n",
              static_cast<long long>(r.integrator.attempts),
              static_cast<long long>(r.integrator.error_test_failures),
              static_cast<long long>(r.integrator.realizations));
  if (!r.samples.empty()) {
    const Sample& f = r.samples.back();
    std::printf("final state: t %.3f s; COM (%.4f, %.4f, %.4f) m; heading %.1f deg; belly clearance %.2f mm;"
                " feet down %d%d%d%d (lf rf lh rh); KE %.3g J\n",
                f.time_s, f.com_m[0], f.com_m[1], f.com_m[2], f.heading_rad * 180 / M_PI,
                f.lowest_body_z_m * 1e3, f.foot_down[0], f.foot_down[1], f.foot_down[2], f.foot_down[3],
                f.kinetic_energy_J);
  }
  if (!r.has_metrics) return;
  PrintMetricsText(m);
}

int Run(int argc, char** argv) {
  bool done = false;
  Args a = Parse(argc, argv, &done);
  if (done) return 0;
  // From here on plugin code may run (even --describe-plugin runs its constructors): crashes,
  // exit() and hangs inside it are reported, and a signal stops the trial cleanly (the trial
  // polls the flag every tick) or, within the grace time, the process.
  PluginGuardOptions guard;
  guard.call_timeout_s = a.plugin_timeout;
  guard.stop_flag = &g_stop;
  guard.program = "salamander-sim";
  InstallPluginGuard(guard);
  if (a.list_configs) {
    const auto configs = ListTrialConfigs();
    size_t w = 0;
    for (const auto& c : configs) w = std::max(w, c.name.size());
    for (const auto& c : configs)
      std::printf("%-*s  %s\n", static_cast<int>(w), c.name.c_str(), c.summary.c_str());
    std::printf("(folders searched, in order:");
    for (const auto& d : ConfigSearchPath()) std::printf(" %s", d.c_str());
    std::printf(")\n");
    return 0;
  }
  if (a.list_plugins) {
    const std::vector<std::string> dirs = PluginSearchPath();
    const std::vector<std::string> builtin = BuiltinPluginDirs();
    std::cout << "search path (a name is never looked up in the current directory):\n";
    for (size_t i = 0; i < dirs.size(); ++i)
      std::cout << "  " << dirs[i] << (i + builtin.size() < dirs.size() ? "  (SALAMANDER_PLUGIN_PATH)" : "")
                << "\n";
    std::cout << "plugins:\n";
    for (const auto& n : KnownPlugins()) {
      PluginNote note;
      const std::string path = ResolvePlugin(n, "", &note);
      std::cout << "  " << SanitizePluginText(n.c_str()) << "  (" << path << ")";
      if (!note.shadowed.empty()) std::cout << "  [from SALAMANDER_PLUGIN_PATH; shadows the built-in " << note.shadowed << "]";
      std::cout << "\n";
    }
    return 0;
  }
  if (!a.describe_plugin.empty()) {
    PluginNote note;
    const std::string path = ResolvePlugin(a.describe_plugin, "", &note);
    if (!note.text.empty()) std::fprintf(stderr, "note: %s\n", note.text.c_str());
    std::string name, version, description;
    const auto params = DescribePlugin(path, &name, &version, &description);
    // The section is named by the file's stem (the name a trial gives), whatever the table says.
    std::string section = path.substr(path.rfind('/') + 1);
    if (section.size() > 3 && section.compare(section.size() - 3, 3, ".so") == 0) section.resize(section.size() - 3);
    std::cout << "Parameters of plugin '" << name << "' " << version << " (" << path << "), section controller."
              << SanitizePluginText(section.c_str()) << ":\n";
    if (!description.empty()) std::cout << description << "\n";
    std::cout << "\n| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto& p : params) {
      std::cout << "| `" << p.name << "` | " << p.type << " | " << (p.unit.empty() ? "—" : p.unit) << " | `"
                << p.default_value << "` | ";
      if (p.type == "double" || p.type == "int" || p.type == "list")
        std::cout << p.min << " … " << p.max;
      else
        std::cout << "—";
      std::cout << " | " << p.doc << " |\n";
    }
    return 0;
  }
  if (a.config.empty()) Usage("--config is required");
  // --controller replaces the controller section (parameters at defaults unless --set gives
  // them), then --set in order, then --duration and --seed, all checked like the file's keys.
  TrialSpec spec;
  spec.config = a.config;
  spec.model = a.model;
  spec.controller = a.controller;
  spec.sets = a.sets;
  spec.model_sets = a.model_sets;
  spec.duration_s = a.duration;
  spec.seed = a.seed;
  const ResolvedTrial trial = ResolveTrial(spec);
  for (const auto& n : trial.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  const TrialConfig& cfg = trial.config;
  const std::string& config_path = trial.config_path;
  if (a.snapshot_at >= 0) {
    const double dt = cfg.sim.control_step_s;
    // (Compared in seconds first, so that a huge T never reaches llround.)
    const bool past = !(a.snapshot_at <= cfg.duration_s + dt) ||
                      std::llround(a.snapshot_at / dt) > std::llround(cfg.duration_s / dt);
    char buf[256];
    if (past) {
      std::snprintf(buf, sizeof buf, "--snapshot-at %s s is past the trial's end (trial.duration_s %s s)",
                    FormatG(a.snapshot_at).c_str(), FormatG(cfg.duration_s).c_str());
      Usage(buf);
    }
    if (std::llround(a.snapshot_at / dt) < 1) {
      std::snprintf(buf, sizeof buf, "--snapshot-at %s s is before the end of the first control step (%s s)",
                    FormatG(a.snapshot_at).c_str(), FormatG(dt).c_str());
      Usage(buf);
    }
  }
  const std::string& model_path = trial.model_path;
  const ModelParams& model = trial.model;
  PluginNote plugin_note;
  const std::string plugin_path = ResolveTrialPlugin(cfg, &plugin_note);
  if (!plugin_note.text.empty()) std::fprintf(stderr, "note: %s\n", plugin_note.text.c_str());
  if (!a.print_config)
    CheckRunFiles({{"--config", config_path}, {"--model", model_path}, {"--resume", a.resume},
                   {"controller plugin", plugin_path}},
                  {{"--log", a.log, true}, {"--lcm-url", LcmUrlLogPath(a.lcm_url), true},
                   {"--summary-json", a.summary_json}, {"--timing-json", a.timing_json}, {"--snapshot", a.snapshot}});

  PluginController controller(plugin_path, cfg.has_controller_section ? &cfg.controller_section : nullptr,
                              ControllerSetupFor(cfg));

  const std::string resolved = cfg.root.Dump();
  if (a.print_config) {
    std::cout << "# trial: " << config_path << "\n" << resolved;
    std::cout << "# controller '" << controller.name() << "' from " << plugin_path
              << ", parameters with defaults:\n";
    std::istringstream ps(controller.ResolvedParamsYaml());
    for (std::string line; std::getline(ps, line);) std::cout << "#   " << line << "\n";
    std::cout << "# model: " << model_path << ", " << ModelLabel(trial.model_identity) << "\n";
    if (a.model_sets.empty()) {
      std::ifstream mf(model_path);
      for (std::string line; std::getline(mf, line);) std::cout << "#   " << line << "\n";
    } else {
      std::istringstream mf(model.yaml);  // the file with the --model-set values
      for (std::string line; std::getline(mf, line);) std::cout << "#   " << line << "\n";
    }
    return 0;
  }
  if (!a.quiet) std::fprintf(stderr, "controller: %s (%s)\n", controller.name().c_str(), plugin_path.c_str());

  std::unique_ptr<TelemetryWriter> writer;
  std::unique_ptr<TelemetryObserver> tel_obs;
  if (!a.lcm_url.empty() || !a.log.empty()) {
    writer = std::make_unique<TelemetryWriter>(a.lcm_url, a.log, cfg.channel_prefix);
    tel_obs = std::make_unique<TelemetryObserver>(writer.get());
  }

  TrialOptions opt;
  if (tel_obs) opt.observers.push_back(tel_obs.get());
  opt.stop_flag = &g_stop;
  opt.realtime_factor = a.realtime;
  opt.snapshot_at_s = a.snapshot_at;
  opt.snapshot_path = a.snapshot;
  opt.resume_path = a.resume;
  const bool tty = !a.quiet && isatty(STDERR_FILENO);
  if (tty)
    opt.progress = [](double t, double T) {
      const int w = 40, n = static_cast<int>(w * t / T);
      std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t=%.2f s", n, "========================================",
                   w - n, "", 100 * t / T, t);
      std::fflush(stderr);
    };
  TrialResult r = RunTrial(cfg, model, controller, opt);
  if (tty) std::fprintf(stderr, "\n");
  if (!a.quiet) {
    std::printf("trial: %s (controller %s, seed %llu)\n%s", config_path.c_str(), controller.name().c_str(),
                static_cast<unsigned long long>(cfg.sim.seed), r.sim_description.c_str());
    PrintSummary(r, r.metrics);
    if (!trial.model_identity.changes.empty() || !trial.model_identity.compared)
      std::printf("model: %s\n", ModelLabel(trial.model_identity).c_str());
  } else if (r.status != "ok") {
    std::fprintf(stderr, "salamander-sim: %s: %s\n", r.status.c_str(), r.diagnosis.c_str());
  }
  if (!a.summary_json.empty()) {
    Metrics m = r.metrics;
    if (!r.has_metrics) m = Metrics{};
    WriteFileAtomically(a.summary_json,
                        WithModelKeys(MetricsToJson(m, r.sim_time_s, r.status, r.real_time_factor), trial.model_identity) + "\n",
                        "--summary-json");
  }
  if (!a.timing_json.empty()) {
    char buf[1024];
    const double ticks = r.sim_time_s / cfg.sim.control_step_s;
    const int n = std::snprintf(buf, sizeof buf,
                  "{\n  \"sim_time_s\": %.17g,\n  \"trial_wall_s\": %.17g,\n  \"real_time_factor\": %.17g,\n"
                  "  \"controller_wall_s\": %.17g,\n  \"controller_share\": %.17g,\n"
                  "  \"controller_us_per_tick\": %.17g,\n  \"integrator_steps\": %lld,\n"
                  "  \"integrator_attempts\": %lld,\n  \"integrator_error_test_failures\": %lld,\n"
                  "  \"realizations\": %lld\n}\n",
                  r.sim_time_s, r.wall_s, r.real_time_factor, r.controller_wall_s,
                  r.wall_s > 0 ? r.controller_wall_s / r.wall_s : 0.0,
                  ticks > 0 ? 1e6 * r.controller_wall_s / ticks : 0.0,
                  static_cast<long long>(r.integrator.steps), static_cast<long long>(r.integrator.attempts),
                  static_cast<long long>(r.integrator.error_test_failures),
                  static_cast<long long>(r.integrator.realizations));
    if (n < 0 || n >= static_cast<int>(sizeof buf)) throw std::logic_error("timing JSON buffer too small");
    WriteFileAtomically(a.timing_json, buf, "--timing-json");
  }
  if (r.status == "interrupted") return 128 + (PluginGuardStopSignal() ? PluginGuardStopSignal() : SIGINT);
  if (r.status == "fell") return 0;  // the animal fell; the software worked (docs/metrics.md)
  if (r.status != "ok") {
    if (a.quiet) return 2;
    std::fprintf(stderr, "salamander-sim: trial stopped: %s\n", r.diagnosis.c_str());
    return 2;
  }
  return 0;
}

}  // namespace

int RunSimApp(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "salamander-sim: config error: %s\n", e.Report().c_str());
  } catch (const PluginError& e) {
    std::fprintf(stderr, "salamander-sim: %s\n", e.what());
  } catch (const TelemetryError& e) {
    std::fprintf(stderr, "salamander-sim: telemetry: %s\n", e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "salamander-sim: %s\n", e.what());
  }
  return 1;
}

}  // namespace salamander::tools
