#include "salamander/trial.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "salamander/files.hpp"
#include "salamander/plugin_loader.hpp"
#include "body/body_plan.hpp"
#include "sim/snapshot_file.hpp"

namespace salamander {

const char* LibraryVersion() { return SALAMANDER_VERSION; }

const char* StatusName(TrialStatus s) {
  switch (s) {
    case TrialStatus::kOk: return "ok";
    case TrialStatus::kFell: return "fell";
    case TrialStatus::kDiverged: return "diverged";
    case TrialStatus::kControllerFailed: return "controller_failed";
    case TrialStatus::kInterrupted: return "interrupted";
    case TrialStatus::kTelemetryFailed: return "telemetry_failed";
  }
  return "?";
}

const std::vector<TrialStatus>& AllTrialStatuses() {
  static const std::vector<TrialStatus> all = {TrialStatus::kOk,          TrialStatus::kFell,
                                               TrialStatus::kDiverged,    TrialStatus::kControllerFailed,
                                               TrialStatus::kInterrupted, TrialStatus::kTelemetryFailed};
  return all;
}

bool ParseTrialStatus(const std::string& name, TrialStatus* out) {
  for (TrialStatus s : AllTrialStatuses())
    if (name == StatusName(s)) {
      if (out) *out = s;
      return true;
    }
  return false;
}

MetricsOptions TrialMetricsOptions(const TrialConfig& c, const ModelParams& model, double freq) {
  return TrialMetricsOptionsForPeriod(c, model, freq > 0 ? 1.0 / freq : 0.0);
}

MetricsOptions TrialMetricsOptionsForPeriod(const TrialConfig& c, const ModelParams& model, double period_s) {
  MetricsOptions o;
  o.cycle_period_s = c.cycle_period_s > 0 ? c.cycle_period_s : (period_s > 0 ? period_s : 0.0);
  o.on_ground = c.sim.environment == Environment::kGround;
  o.body_length_m = 0;
  for (const auto& seg : model.segments) o.body_length_m += seg.length_m;
  o.total_mass_kg = model.total_mass_kg();
  o.stimulation_end_s = c.stimulation_end_s;
  // The heading's minimum displacement is creep at the model's own v_t (docs/metrics.md).
  if (model.transition_velocity > 0) o.creep_speed_m_s = model.transition_velocity;
  return o;
}

namespace {

std::string FileName(const std::string& path) {
  const auto s = path.rfind('/');
  return s == std::string::npos ? path : path.substr(s + 1);
}

}  // namespace

TrialRecord MakeTrialRecord(const TrialConfig& config, const ModelParams& model, const Controller& controller) {
  TrialRecord rec;
  rec.config_text = config.root.Dump();
  rec.config_hash = HashText(rec.config_text);
  rec.controller_name = controller.name();
  if (const auto* plugin = dynamic_cast<const PluginController*>(&controller)) {
    rec.controller_path = FileName(plugin->path());  // no machine path in a log (issue 14)
    rec.controller_version = plugin->version();
  }
  rec.library_version = LibraryVersion();
  std::ostringstream ms;
  ms << "model " << FileName(model.source) << " (values " << ModelHash(model) << "): "
     << model.segments.size() << " segments, " << JointNames().size() << " joints, " << MuscleNames().size()
     << " muscles, total mass " << model.total_mass_kg() << " kg";
  rec.model_summary = ms.str();
  rec.seed = static_cast<int64_t>(config.sim.seed);
  rec.foot_down_threshold_N = model.foot_down_threshold_bw * model.total_mass_kg() * body::kGravity;
  rec.control_step_s = config.sim.control_step_s;
  rec.telemetry_period_s = config.telemetry_period_s;
  rec.segment_names = SegmentNames();
  rec.joint_names = JointNames();
  rec.muscle_names = MuscleNames();
  return rec;
}

TrialManifest MakeTrialManifest(const TrialConfig& config, const ModelParams& model, const Controller& controller) {
  TrialManifest m;
  m.library_version = LibraryVersion();
  m.trial_yaml = config.root.Dump();
  m.trial_hash = HashText(m.trial_yaml);
  m.model_hash = ModelHash(model);
  // The loaded document, if it still gives these values (a caller may have changed them in code).
  if (!model.yaml.empty()) {
    try {
      if (ModelHash(LoadModel(ConfigNode::LoadString(model.yaml, "model"))) == m.model_hash) m.model_yaml = model.yaml;
    } catch (const std::exception&) {
    }
  }
  m.model_file = FileName(model.source);
  m.controller_name = controller.name();
  m.controller_kind = "library";
  if (const auto* plugin = dynamic_cast<const PluginController*>(&controller)) {
    m.controller_kind = "plugin";
    m.controller_version = plugin->version();
    m.controller_file = FileName(plugin->path());
    m.plugin_abi = static_cast<int32_t>(plugin->abi_version());
    m.controller_params_yaml = plugin->ResolvedParamsYaml();
    m.controller_params_hash = HashText(m.controller_params_yaml);
  }
  m.seed = std::to_string(config.sim.seed);
  m.foot_down_threshold_N = model.foot_down_threshold_bw * model.total_mass_kg() * body::kGravity;
  m.control_step_s = config.sim.control_step_s;
  m.telemetry_period_s = config.telemetry_period_s;
  return m;
}

void TelemetryObserver::OnStart(const TrialRecord& record, const TrialManifest& manifest) {
  writer_->WriteRecord(record, 0);
  writer_->WriteManifest(manifest, 0);
}

void TelemetryObserver::OnSample(const Sample& s,
                                 const std::vector<std::pair<std::string, double>>& tel) {
  names_.clear();
  values_.clear();
  for (const auto& kv : tel) {
    names_.push_back(kv.first);
    values_.push_back(kv.second);
  }
  writer_->WriteSample(s, names_, values_);
}

void TelemetryObserver::OnEnd(const Sample& last, const std::string& status, const std::string& diag) {
  writer_->WriteEnd(last.utime, last.time_s, status, diag);
  writer_->Close();
}

struct Trial::Impl {
  Impl(const TrialConfig& c, const ModelParams& m, Controller& ctrl, TrialOptions o)
      : config(c), model(m), controller(ctrl), options(std::move(o)), sim(m, c.sim) {}

  const TrialConfig config;
  const ModelParams model;
  Controller& controller;
  const TrialOptions options;
  Simulation sim;
  TrialResult r;
  std::vector<std::pair<std::string, double>> tel;
  ControllerGait gait;  // the controller's, at the last recorded sample
  bool telemetry_failed = false;  // an observer failed: the trial ends, what was recorded is kept
  bool ended = false;             // no more ticks (the status says why)
  bool finished = false;          // observers told, metrics computed
  double duration = 0;
  int64_t n_ticks = 0, period = 1, snapshot_tick = -1, progress_every = 1;
  std::vector<double> act;
  std::chrono::steady_clock::time_point wall0;
  double sim0 = 0;

  void SetStatus(TrialStatus st) {
    r.outcome = st;
    r.status = StatusName(st);
  }

  void Record() {
    r.samples.push_back(sim.CurrentSample());
    try {
      tel = controller.Telemetry();
      // The gait the controller declares (period for the metrics' cycles, a CPG's drive).
      gait = controller.Gait();
    } catch (const std::exception& e) {  // a plugin's telemetry() or gait() failed: the controller did
      tel.clear();
      gait = ControllerGait{};
      ended = true;
      if (r.outcome == TrialStatus::kOk) {
        SetStatus(TrialStatus::kControllerFailed);
        r.diagnosis = e.what();
      }
    }
    r.samples.back().gait_period_s = gait.period_s;
    r.samples.back().drive = gait.drive;
    r.samples.back().drive_threshold = gait.drive_threshold;
    if (telemetry_failed) return;
    try {
      for (auto* o : options.observers) o->OnSample(r.samples.back(), tel);
    } catch (const std::exception& e) {
      telemetry_failed = true;
      ended = true;
      SetStatus(TrialStatus::kTelemetryFailed);
      r.diagnosis = e.what();
    }
  }

  // Continues from a snapshot already read and checked against this run's identity
  // (snapshot::ReadFile, CheckIdentity): what remains to check needs the simulation.
  void Resume(snapshot::Contents snap) {
    const std::string& path = options.resume_path;
    try {
      sim.RestoreState(snap.state);
    } catch (const std::exception& e) {
      throw std::runtime_error("snapshot '" + path + "' is corrupt: state block: " + e.what());
    }
    snapshot::CheckSampleShape(snap.samples, sim.CurrentSample(), path);
    try {
      controller.RestoreState(snap.controller_state);
    } catch (const std::exception& e) {
      throw std::runtime_error("snapshot '" + path + "': controller '" + controller.name() +
                               "' refused its saved state: " + e.what());
    }
    r.samples = std::move(snap.samples);
    tel = controller.Telemetry();
    gait = controller.Gait();
    if (snapshot_tick >= 0 && snapshot_tick <= sim.tick())
      throw std::invalid_argument("snapshot time " + std::to_string(options.snapshot_at_s) +
                                  " s is not after the resumed time " + std::to_string(sim.time_s()) + " s");
  }

  void WriteSnapshot(const std::vector<uint8_t>& controller_state) {
    WriteFileAtomically(options.snapshot_path,
                        snapshot::Encode(snapshot::IdentityOf(config, model, controller), sim.SaveState(),
                                         controller_state, r.samples),
                        "snapshot");
  }

  // Checks activations (from the controller or the caller) and applies them.
  void Apply(const std::vector<double>& a, const std::string& who) {
    if (a.size() != sim.num_muscles())
      throw ControllerError(who + " returned " + std::to_string(a.size()) + " activations, expected " +
                            std::to_string(sim.num_muscles()));
    for (size_t i = 0; i < a.size(); ++i)
      if (!(a[i] >= 0 && a[i] <= 1)) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s returned activation %g for muscle '%s' at t=%.6f s; expected [0, 1]",
                      who.c_str(), a[i], sim.muscle_names()[i].c_str(), sim.time_s());
        throw ControllerError(buf);
      }
    sim.SetActivations(a);
  }

  // One tick with the activations `given`, or the controller's when null.
  bool Tick(const std::vector<double>* given) {
    if (ended) return false;
    if (sim.tick() >= n_ticks) {
      ended = true;
      return false;
    }
    if (options.stop_flag && *options.stop_flag) {
      SetStatus(TrialStatus::kInterrupted);
      r.diagnosis = "interrupted by a signal";
      ended = true;
      return false;
    }
    if (given) {
      Apply(*given, "Trial::Step");  // the caller's error: thrown, the trial goes on
    } else {
      try {
        const auto c0 = std::chrono::steady_clock::now();
        controller.Step(sim.CurrentSensors(), act);
        r.controller_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        Apply(act, "controller '" + controller.name() + "'");
      } catch (const std::exception& e) {
        SetStatus(TrialStatus::kControllerFailed);
        r.diagnosis = e.what();
        if (r.diagnosis.find(" at t=") == std::string::npos) {
          char buf[64];
          std::snprintf(buf, sizeof buf, " at t=%.6f s", sim.time_s());
          r.diagnosis += buf;
        }
        ended = true;
        return false;
      }
    }
    try {
      sim.Step();
    } catch (const DivergenceError& e) {
      SetStatus(TrialStatus::kDiverged);
      r.diagnosis = e.what();
      ended = true;
      return false;
    }
    if (!sim.fall().empty()) {
      SetStatus(TrialStatus::kFell);
      r.diagnosis = sim.fall();
      ended = true;
      return false;
    }
    if (sim.tick() % period == 0) Record();
    if (sim.tick() == snapshot_tick) {
      std::vector<uint8_t> state;
      try {
        state = controller.SaveState();
      } catch (const std::exception& e) {  // the controller's failure (exit 2), not bad input
        SetStatus(TrialStatus::kControllerFailed);
        r.diagnosis = e.what();
        ended = true;
        return false;
      }
      WriteSnapshot(state);
    }
    if (options.progress && sim.tick() % progress_every == 0) options.progress(sim.time_s(), duration);
    if (options.realtime_factor > 0) {
      const double target = (sim.time_s() - sim0) / options.realtime_factor;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (target > wall) std::this_thread::sleep_for(std::chrono::duration<double>(target - wall));
    }
    if (telemetry_failed) return false;
    if (sim.tick() >= n_ticks) ended = true;
    return !ended;
  }

  void Finish() {
    if (finished) return;
    finished = true;
    ended = true;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r.sim_time_s = sim.time_s();
    r.real_time_factor = r.wall_s > 0 ? (r.sim_time_s - sim0) / r.wall_s : 0;
    r.integrator = sim.integrator_stats();
    // The last state is always recorded, so the log ends where the trial ended.
    if (r.samples.empty() || r.samples.back().utime != static_cast<int64_t>(std::llround(sim.time_s() * 1e6)))
      Record();
    for (auto* o : options.observers) {
      try {
        o->OnEnd(r.samples.back(), r.status, r.diagnosis);
      } catch (const std::exception& e) {
        if (r.outcome == TrialStatus::kOk) {
          SetStatus(TrialStatus::kTelemetryFailed);
          r.diagnosis = e.what();
        }
      }
    }
    try {
      r.metrics = ComputeMetrics(r.samples, TrialMetricsOptionsForPeriod(config, model, gait.period_s));
      r.has_metrics = true;
    } catch (const std::exception&) {
      r.has_metrics = false;
    }
  }
};

Trial::Trial(const TrialConfig& config, const ModelParams& model, Controller& controller, TrialOptions options) {
  // A snapshot to resume is read and checked (checksum, bounds, identity) before the
  // simulation is built: a refused one costs a file read.
  snapshot::Contents resumed;
  if (!options.resume_path.empty()) {
    resumed = snapshot::ReadFile(options.resume_path);
    snapshot::CheckIdentity(resumed.identity, snapshot::IdentityOf(config, model, controller), options.resume_path);
  }
  impl_ = std::make_unique<Impl>(config, model, controller, std::move(options));
  Impl& m = *impl_;
  const TrialOptions& o = m.options;
  m.r.foot_down_threshold_N = m.sim.foot_down_threshold_N();
  m.r.sim_description = m.sim.Describe();
  const double dt = config.sim.control_step_s;
  m.duration = config.duration_s;
  m.n_ticks = static_cast<int64_t>(std::llround(m.duration / dt));
  m.period = static_cast<int64_t>(std::llround(config.telemetry_period_s / dt));
  if (!(m.duration <= kMaxTrialDurationS) || m.n_ticks < 1) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "trial duration %g s: expected at least one control step (%g s) and at most %g s",
                  m.duration, dt, kMaxTrialDurationS);
    throw std::invalid_argument(buf);
  }
  if (o.snapshot_at_s >= 0 && !(o.snapshot_at_s <= m.duration + dt)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "snapshot time %g s is past the trial's end (%g s)", o.snapshot_at_s, m.duration);
    throw std::invalid_argument(buf);
  }
  m.snapshot_tick = o.snapshot_at_s >= 0 ? static_cast<int64_t>(std::llround(o.snapshot_at_s / dt)) : -1;
  if (m.snapshot_tick >= 0 && o.snapshot_path.empty())
    throw std::invalid_argument("a snapshot time needs a snapshot file");
  if (m.snapshot_tick == 0)
    throw std::invalid_argument("snapshot time " + std::to_string(o.snapshot_at_s) +
                                " s is before the end of the first control step");
  // The record goes first, before the first sample (a resumed trial's log starts with it too).
  {
    const TrialRecord record = MakeTrialRecord(config, model, controller);
    const TrialManifest manifest = MakeTrialManifest(config, model, controller);
    for (auto* obs : o.observers) obs->OnStart(record, manifest);
  }
  if (!o.resume_path.empty())
    m.Resume(std::move(resumed));
  else
    m.Record();
  m.act.assign(m.sim.num_muscles(), 0.0);
  m.wall0 = std::chrono::steady_clock::now();
  m.sim0 = m.sim.time_s();
  m.progress_every = std::max<int64_t>(1, m.n_ticks / 100);
  if (m.sim.tick() >= m.n_ticks) m.ended = true;
}

Trial::~Trial() = default;

bool Trial::Step() { return impl_->Tick(nullptr); }
bool Trial::Step(const std::vector<double>& activations) { return impl_->Tick(&activations); }

const TrialResult& Trial::Run() {
  while (impl_->Tick(nullptr)) {
  }
  return Finish();
}

const TrialResult& Trial::Finish() {
  impl_->Finish();
  return impl_->r;
}

bool Trial::done() const { return impl_->ended; }
const std::string& Trial::status() const { return impl_->r.status; }
const std::string& Trial::diagnosis() const { return impl_->r.diagnosis; }
const std::vector<Sample>& Trial::samples() const { return impl_->r.samples; }
const Simulation& Trial::simulation() const { return impl_->sim; }
int64_t Trial::num_ticks() const { return impl_->n_ticks; }

TrialResult RunTrial(const TrialConfig& config, const ModelParams& model, Controller& controller,
                     const TrialOptions& options) {
  Trial trial(config, model, controller, options);
  return trial.Run();
}

}  // namespace salamander
