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

TrialResult RunTrial(const TrialConfig& config, const ModelParams& model, Controller& controller,
                     const TrialOptions& options) {
  TrialResult r;
  Simulation sim(model, config.sim);
  r.foot_down_threshold_N = sim.foot_down_threshold_N();
  r.sim_description = sim.Describe();
  const double dt = config.sim.control_step_s;
  const double duration = options.duration_override_s > 0 ? options.duration_override_s : config.duration_s;
  const int64_t n_ticks = static_cast<int64_t>(std::llround(duration / dt));
  const int64_t period = static_cast<int64_t>(std::llround(config.telemetry_period_s / dt));
  if (!(duration <= kMaxTrialDurationS) || n_ticks < 1) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "trial duration %g s: expected at least one control step (%g s) and at most %g s",
                  duration, dt, kMaxTrialDurationS);
    throw std::invalid_argument(buf);
  }
  if (options.snapshot_at_s >= 0 && !(options.snapshot_at_s <= duration + dt)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "snapshot time %g s is past the trial's end (%g s)", options.snapshot_at_s,
                  duration);
    throw std::invalid_argument(buf);
  }
  const int64_t snapshot_tick =
      options.snapshot_at_s >= 0 ? static_cast<int64_t>(std::llround(options.snapshot_at_s / dt)) : -1;
  if (snapshot_tick > n_ticks) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "snapshot time %g s is past the trial's end (%g s)", options.snapshot_at_s,
                  duration);
    throw std::invalid_argument(buf);
  }
  if (snapshot_tick >= 0 && options.snapshot_path.empty())
    throw std::invalid_argument("a snapshot time needs a snapshot file");
  if (snapshot_tick == 0)
    throw std::invalid_argument("snapshot time " + std::to_string(options.snapshot_at_s) +
                                " s is before the end of the first control step");

  std::vector<std::pair<std::string, double>> tel;
  // An observer that fails (a full disk, a vanished network) ends the trial with status
  // telemetry_failed; what was recorded is kept.
  bool telemetry_failed = false;
  auto record = [&]() {
    r.samples.push_back(sim.CurrentSample());
    tel = controller.Telemetry();
    // The gait period the metrics use: until plugin ABI 2 reports it, the controller's
    // "frequency_Hz" telemetry value (0: not reported). Drive and its threshold wait for ABI 2.
    const double f = FrequencyOf(tel);
    r.samples.back().gait_period_s = f > 0 ? 1.0 / f : 0.0;
    if (telemetry_failed) return;
    try {
      for (auto* o : options.observers) o->OnSample(r.samples.back(), tel);
    } catch (const std::exception& e) {
      telemetry_failed = true;
      r.status = "telemetry_failed";
      r.diagnosis = e.what();
    }
  };
  if (!options.resume_path.empty()) {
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
  } else {
    record();
  }

  std::vector<double> act(sim.num_muscles(), 0.0);
  const auto wall0 = std::chrono::steady_clock::now();
  const double sim0 = sim.time_s();
  const int64_t progress_every = std::max<int64_t>(1, n_ticks / 100);
  while (sim.tick() < n_ticks && !telemetry_failed) {
    if (options.stop_flag && *options.stop_flag) {
      r.status = "interrupted";
      r.diagnosis = "interrupted by a signal";
      break;
    }
    try {
      const auto c0 = std::chrono::steady_clock::now();
      controller.Step(sim.CurrentSensors(), act);
      r.controller_wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
      if (act.size() != sim.num_muscles())
        throw ControllerError("controller '" + controller.name() + "' returned " +
                              std::to_string(act.size()) + " activations, expected " +
                              std::to_string(sim.num_muscles()));
      for (size_t i = 0; i < act.size(); ++i)
        if (!(act[i] >= 0 && act[i] <= 1)) {
          char buf[200];
          std::snprintf(buf, sizeof buf, "controller '%s' returned activation %g for muscle '%s' at t=%.6f s; expected [0, 1]",
                        controller.name().c_str(), act[i], sim.muscle_names()[i].c_str(), sim.time_s());
          throw ControllerError(buf);
        }
      sim.SetActivations(act);
    } catch (const std::exception& e) {
      r.status = "controller_failed";
      r.diagnosis = e.what();
      if (r.diagnosis.find(" at t=") == std::string::npos) {
        char buf[64];
        std::snprintf(buf, sizeof buf, " at t=%.6f s", sim.time_s());
        r.diagnosis += buf;
      }
      break;
    }
    try {
      sim.Step();
    } catch (const DivergenceError& e) {
      r.status = "diverged";
      r.diagnosis = e.what();
      break;
    }
    if (!sim.fall().empty()) {
      r.status = "fell";
      r.diagnosis = sim.fall();
      break;
    }
    if (sim.tick() % period == 0) record();
    if (sim.tick() == snapshot_tick) {
      std::ostringstream out(std::ios::binary);
      out.write(kSnapshotMagic, static_cast<std::streamsize>(std::strlen(kSnapshotMagic)));
      PutBlock(out, HashText(config.root.Dump()));
      PutBlock(out, sim.SaveState());
      auto cs = controller.SaveState();
      PutBlock(out, std::string(cs.begin(), cs.end()));
      PutBlock(out, PackSamples(r.samples));
      WriteFileAtomically(options.snapshot_path, out.str(), "snapshot");
    }
    if (options.progress && sim.tick() % progress_every == 0) options.progress(sim.time_s(), duration);
    if (options.realtime_factor > 0) {
      const double target = (sim.time_s() - sim0) / options.realtime_factor;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (target > wall) std::this_thread::sleep_for(std::chrono::duration<double>(target - wall));
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.sim_time_s = sim.time_s();
  r.real_time_factor = r.wall_s > 0 ? (r.sim_time_s - sim0) / r.wall_s : 0;
  r.integrator = sim.integrator_stats();
  // The last state is always recorded, so the log ends where the trial ended.
  if (r.samples.empty() || r.samples.back().utime != static_cast<int64_t>(std::llround(sim.time_s() * 1e6)))
    record();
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
  return r;
}

}  // namespace salamander
