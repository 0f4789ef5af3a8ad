#include "salamander/trial.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "salamander/files.hpp"
#include "salamander/plugin_loader.hpp"

namespace salamander {

const char* LibraryVersion() { return SALAMANDER_VERSION; }

namespace {

// Binary snapshot: magic, then length-prefixed blocks.
void PutBlock(std::ostream& o, const std::string& bytes) {
  const uint64_t n = bytes.size();
  o.write(reinterpret_cast<const char*>(&n), sizeof n);
  o.write(bytes.data(), static_cast<std::streamsize>(n));
}
std::string GetBlock(std::istream& in, const std::string& path) {
  uint64_t n = 0;
  in.read(reinterpret_cast<char*>(&n), sizeof n);
  if (!in || n > (1ull << 32)) throw std::runtime_error("snapshot '" + path + "' is truncated or corrupt");
  std::string s(n, '\0');
  in.read(&s[0], static_cast<std::streamsize>(n));
  if (!in) throw std::runtime_error("snapshot '" + path + "' is truncated");
  return s;
}

template <class T>
void Put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T Get(const std::string& in, size_t& pos) {
  if (pos + sizeof(T) > in.size()) throw std::runtime_error("snapshot samples truncated");
  T v;
  std::memcpy(&v, in.data() + pos, sizeof v);
  pos += sizeof v;
  return v;
}
void PutVec(std::string& out, const std::vector<double>& v) {
  Put<uint64_t>(out, v.size());
  for (double d : v) Put(out, d);
}
std::vector<double> GetVec(const std::string& in, size_t& pos) {
  const uint64_t n = Get<uint64_t>(in, pos);
  if (n > in.size()) throw std::runtime_error("snapshot samples corrupt");
  std::vector<double> v(n);
  for (auto& d : v) d = Get<double>(in, pos);
  return v;
}

std::string PackSamples(const std::vector<Sample>& samples) {
  std::string out;
  Put<uint64_t>(out, samples.size());
  for (const Sample& s : samples) {
    Put(out, s.utime);
    Put(out, s.time_s);
    Put<uint64_t>(out, s.segments.size());
    for (const auto& p : s.segments) {
      for (double d : p.position_m) Put(out, d);
      for (double d : p.quaternion) Put(out, d);
    }
    PutVec(out, s.joint_angle_rad);
    PutVec(out, s.joint_rate_rad_s);
    for (double d : s.com_m) Put(out, d);
    for (double d : s.com_velocity_m_s) Put(out, d);
    Put(out, s.heading_rad);
    PutVec(out, s.trunk_dorsal_z);
    Put(out, s.lowest_body_z_m);
    for (double d : s.foot_force_N) Put(out, d);
    for (const auto& p : s.foot_position_m)
      for (double d : p) Put(out, d);
    for (uint8_t b : s.foot_down) Put(out, b);
    PutVec(out, s.activation);
    Put(out, s.muscle_work_J);
    Put(out, s.kinetic_energy_J);
    PutVec(out, s.body_contact_force_N);
    Put<uint64_t>(out, s.body_touching.size());
    for (uint8_t t : s.body_touching) Put(out, t);
    PutVec(out, s.immersion);
    Put(out, s.gait_period_s);
    Put(out, s.drive);
    Put(out, s.drive_threshold);
  }
  return out;
}

std::vector<Sample> UnpackSamples(const std::string& in) {
  size_t pos = 0;
  const uint64_t n = Get<uint64_t>(in, pos);
  std::vector<Sample> out;
  for (uint64_t i = 0; i < n; ++i) {
    Sample s;
    s.utime = Get<int64_t>(in, pos);
    s.time_s = Get<double>(in, pos);
    s.segments.resize(Get<uint64_t>(in, pos));
    for (auto& p : s.segments) {
      for (double& d : p.position_m) d = Get<double>(in, pos);
      for (double& d : p.quaternion) d = Get<double>(in, pos);
    }
    s.joint_angle_rad = GetVec(in, pos);
    s.joint_rate_rad_s = GetVec(in, pos);
    for (double& d : s.com_m) d = Get<double>(in, pos);
    for (double& d : s.com_velocity_m_s) d = Get<double>(in, pos);
    s.heading_rad = Get<double>(in, pos);
    s.trunk_dorsal_z = GetVec(in, pos);
    s.lowest_body_z_m = Get<double>(in, pos);
    for (double& d : s.foot_force_N) d = Get<double>(in, pos);
    for (auto& p : s.foot_position_m)
      for (double& d : p) d = Get<double>(in, pos);
    for (uint8_t& b : s.foot_down) b = Get<uint8_t>(in, pos);
    s.activation = GetVec(in, pos);
    s.muscle_work_J = Get<double>(in, pos);
    s.kinetic_energy_J = Get<double>(in, pos);
    s.body_contact_force_N = GetVec(in, pos);
    const uint64_t touching = Get<uint64_t>(in, pos);
    if (touching > in.size()) throw std::runtime_error("snapshot samples corrupt");
    s.body_touching.resize(touching);
    for (uint8_t& t : s.body_touching) t = Get<uint8_t>(in, pos);
    s.immersion = GetVec(in, pos);
    s.gait_period_s = Get<double>(in, pos);
    s.drive = Get<double>(in, pos);
    s.drive_threshold = Get<double>(in, pos);
    out.push_back(std::move(s));
  }
  return out;
}

// Format 2 (0.2): the samples carry the sample_extra_t fields. Format 1 (0.1) is refused by name.
// 0.2 is unreleased: the format may still grow within it (DESIGN 17: one bump for 0.2).
constexpr const char* kSnapshotMagic = "salamander-snapshot-2";
constexpr const char* kSnapshotMagicV1 = "salamander-snapshot-1";

double FrequencyOf(const std::vector<std::pair<std::string, double>>& tel) {
  for (const auto& kv : tel)
    if (kv.first == "frequency_Hz") return kv.second;
  return 0;
}

}  // namespace

MetricsOptions TrialMetricsOptions(const TrialConfig& c, const ModelParams& model, double freq) {
  MetricsOptions o;
  o.cycle_period_s = c.cycle_period_s > 0 ? c.cycle_period_s : (freq > 0 ? 1.0 / freq : 0.0);
  o.on_ground = c.sim.environment == Environment::kGround;
  o.body_length_m = 0;
  for (const auto& seg : model.segments) o.body_length_m += seg.length_m;
  o.total_mass_kg = model.total_mass_kg();
  o.stimulation_end_s = c.stimulation_end_s;
  return o;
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
  bool telemetry_failed = false;  // an observer failed: the trial ends, what was recorded is kept
  bool ended = false;             // no more ticks (the status says why)
  bool finished = false;          // observers told, metrics computed
  double duration = 0;
  int64_t n_ticks = 0, period = 1, snapshot_tick = -1, progress_every = 1;
  std::vector<double> act;
  std::chrono::steady_clock::time_point wall0;
  double sim0 = 0;

  void Record() {
    r.samples.push_back(sim.CurrentSample());
    try {
      tel = controller.Telemetry();
    } catch (const std::exception& e) {  // a plugin's telemetry() failed: the controller did
      tel.clear();
      ended = true;
      if (r.status == "ok") {
        r.status = "controller_failed";
        r.diagnosis = e.what();
      }
    }
    // The gait period the metrics use: until plugin ABI 2 reports it, the controller's
    // "frequency_Hz" telemetry value (0: not reported). Drive and its threshold wait for ABI 2.
    const double f = FrequencyOf(tel);
    r.samples.back().gait_period_s = f > 0 ? 1.0 / f : 0.0;
    if (telemetry_failed) return;
    try {
      for (auto* o : options.observers) o->OnSample(r.samples.back(), tel);
    } catch (const std::exception& e) {
      telemetry_failed = true;
      ended = true;
      r.status = "telemetry_failed";
      r.diagnosis = e.what();
    }
  }

  void Resume() {
    std::ifstream in(options.resume_path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open snapshot '" + options.resume_path + "'");
    std::string magic(std::strlen(kSnapshotMagic), '\0');
    in.read(&magic[0], static_cast<std::streamsize>(magic.size()));
    if (magic == kSnapshotMagicV1)
      throw std::runtime_error("snapshot '" + options.resume_path + "' has format 1 (salamander 0.1); salamander " +
                               std::string(LibraryVersion()) + " reads format 2: rerun the trial with --snapshot "
                               "to make a new one");
    if (magic != kSnapshotMagic)
      throw std::runtime_error("'" + options.resume_path + "' is not a salamander snapshot");
    const std::string hash = GetBlock(in, options.resume_path);
    if (hash != HashText(config.root.Dump()))
      throw std::runtime_error("snapshot '" + options.resume_path +
                               "' was taken with another config (hash " + hash + ")");
    sim.RestoreState(GetBlock(in, options.resume_path));
    const std::string cs = GetBlock(in, options.resume_path);
    controller.RestoreState(std::vector<uint8_t>(cs.begin(), cs.end()));
    r.samples = UnpackSamples(GetBlock(in, options.resume_path));
    tel = controller.Telemetry();
    if (snapshot_tick >= 0 && snapshot_tick <= sim.tick())
      throw std::invalid_argument("snapshot time " + std::to_string(options.snapshot_at_s) +
                                  " s is not after the resumed time " + std::to_string(sim.time_s()) + " s");
  }

  void WriteSnapshot() {
    std::ostringstream out(std::ios::binary);
    out.write(kSnapshotMagic, static_cast<std::streamsize>(std::strlen(kSnapshotMagic)));
    PutBlock(out, HashText(config.root.Dump()));
    PutBlock(out, sim.SaveState());
    auto cs = controller.SaveState();
    PutBlock(out, std::string(cs.begin(), cs.end()));
    PutBlock(out, PackSamples(r.samples));
    WriteFileAtomically(options.snapshot_path, out.str(), "snapshot");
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
      r.status = "interrupted";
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
        r.status = "controller_failed";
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
      r.status = "diverged";
      r.diagnosis = e.what();
      ended = true;
      return false;
    }
    if (!sim.fall().empty()) {
      r.status = "fell";
      r.diagnosis = sim.fall();
      ended = true;
      return false;
    }
    if (sim.tick() % period == 0) Record();
    if (sim.tick() == snapshot_tick) WriteSnapshot();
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
        if (r.status == "ok") {
          r.status = "telemetry_failed";
          r.diagnosis = e.what();
        }
      }
    }
    try {
      r.metrics = ComputeMetrics(r.samples, TrialMetricsOptions(config, model, FrequencyOf(tel)));
      r.has_metrics = true;
    } catch (const std::exception&) {
      r.has_metrics = false;
    }
  }
};

Trial::Trial(const TrialConfig& config, const ModelParams& model, Controller& controller, TrialOptions options)
    : impl_(std::make_unique<Impl>(config, model, controller, std::move(options))) {
  Impl& m = *impl_;
  const TrialOptions& o = m.options;
  m.r.foot_down_threshold_N = m.sim.foot_down_threshold_N();
  m.r.sim_description = m.sim.Describe();
  const double dt = config.sim.control_step_s;
  m.duration = o.duration_override_s > 0 ? o.duration_override_s : config.duration_s;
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
  if (!o.resume_path.empty())
    m.Resume();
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
