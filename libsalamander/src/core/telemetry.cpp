/// @file telemetry.cpp  TelemetryWriter and ReadLog (docs/telemetry.md).
#include "salamander/telemetry.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include <lcm/lcm-cpp.hpp>

#include "salamander/body_state_t.hpp"
#include "salamander/controller_state_t.hpp"
#include "salamander/foot_contact_t.hpp"
#include "salamander/sample_extra_t.hpp"
#include "salamander/muscle_activation_t.hpp"
#include "salamander/trial_end_t.hpp"
#include "salamander/trial_manifest_t.hpp"
#include "salamander/trial_record_t.hpp"

namespace salamander {
namespace {

int32_t Count(size_t n, const char* what) {
  if (n > static_cast<size_t>(INT32_MAX)) {
    throw TelemetryError(std::string("telemetry: too many ") + what + " for one LCM message");
  }
  return static_cast<int32_t>(n);
}

std::string ErrnoText(int err) { return err != 0 ? std::strerror(err) : "unknown error"; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// TelemetryWriter

TelemetryWriter::TelemetryWriter(const std::string& url, const std::string& log_path,
                                 const std::string& prefix)
    : url_(url), log_path_(log_path), prefix_(prefix) {
  if (!url_.empty()) {
    lcm_ = std::make_unique<lcm::LCM>(url_);
    if (!lcm_->good()) {
      lcm_.reset();
      throw TelemetryError("telemetry: cannot create LCM for URL '" + url_ +
                           "' (unknown provider, malformed URL, or the provider failed to start)");
    }
  }
  if (!log_path_.empty()) {
    errno = 0;
    log_ = std::make_unique<lcm::LogFile>(log_path_, "w");
    if (!log_->good()) {
      const int err = errno;
      log_.reset();
      lcm_.reset();
      throw TelemetryError("telemetry: cannot open log '" + log_path_ +
                           "' for writing: " + ErrnoText(err));
    }
  }
}

TelemetryWriter::~TelemetryWriter() {
  try {
    Close();
  } catch (...) {
    // A destructor must not throw; every Write* call already flushed the log.
  }
}

void TelemetryWriter::CheckOpen(const char* what) {
  publish_error_.clear();
  if (closed_) {
    throw TelemetryError(std::string("telemetry: ") + what + " after Close() (url '" + url_ +
                         "', log '" + log_path_ + "')");
  }
}

void TelemetryWriter::Emit(const char* channel, const void* data, size_t size, int64_t utime) {
  const std::string full = prefix_ + channel;
  // The log first: a publish failure (network) must not cost the log its event.
  if (log_) {
    lcm::LogEvent event{};
    event.eventnum = 0;  // numbered by the eventlog
    event.timestamp = utime;
    event.channel = full;
    event.datalen = static_cast<int32_t>(size);
    event.data = const_cast<void*>(data);
    if (log_->writeEvent(&event) != 0) {
      const int err = errno;
      throw TelemetryError("telemetry: writing " + full + " to log '" + log_path_ +
                           "' failed: " + ErrnoText(err));
    }
  }
  // A publish failure is reported by Finish(), after the whole call has been logged.
  if (lcm_ && lcm_->publish(full, data, static_cast<unsigned int>(size)) != 0 &&
      publish_error_.empty()) {
    publish_error_ = "telemetry: publishing " + full + " to '" + url_ + "' failed";
  }
}

template <class Msg>
void TelemetryWriter::EmitMessage(const char* channel, const Msg& msg) {
  const int size = msg.getEncodedSize();
  buffer_.resize(static_cast<size_t>(size));
  if (msg.encode(buffer_.data(), 0, size) != size) {
    throw TelemetryError(std::string("telemetry: cannot encode ") + prefix_ + channel);
  }
  Emit(channel, buffer_.data(), buffer_.size(), msg.utime);
}

void TelemetryWriter::Finish() {
  if (log_ && std::fflush(log_->getFilePtr()) != 0) {
    const int err = errno;
    throw TelemetryError("telemetry: flushing log '" + log_path_ + "' failed: " + ErrnoText(err));
  }
  if (!publish_error_.empty()) {
    std::string error;
    error.swap(publish_error_);
    throw TelemetryError(error);
  }
}

void TelemetryWriter::WriteRecord(const TrialRecord& r, int64_t utime) {
  CheckOpen("WriteRecord");
  trial_record_t m;
  m.utime = utime;
  m.config_text = r.config_text;
  m.config_hash = r.config_hash;
  m.controller_name = r.controller_name;
  m.controller_path = r.controller_path;
  m.controller_version = r.controller_version;
  m.seed = r.seed;
  m.library_version = r.library_version;
  m.model_summary = r.model_summary;
  m.foot_down_threshold_N = r.foot_down_threshold_N;
  m.control_step_s = r.control_step_s;
  m.telemetry_period_s = r.telemetry_period_s;
  m.num_segments = Count(r.segment_names.size(), "segment names");
  m.segment_name = r.segment_names;
  m.num_joints = Count(r.joint_names.size(), "joint names");
  m.joint_name = r.joint_names;
  m.num_muscles = Count(r.muscle_names.size(), "muscle names");
  m.muscle_name = r.muscle_names;
  EmitMessage(kChannelTrialRecord, m);
  Finish();
}

void TelemetryWriter::WriteManifest(const TrialManifest& r, int64_t utime) {
  CheckOpen("WriteManifest");
  trial_manifest_t m;
  m.utime = utime;
  m.library_version = r.library_version;
  m.trial_yaml = r.trial_yaml;
  m.trial_hash = r.trial_hash;
  m.model_yaml = r.model_yaml;
  m.model_hash = r.model_hash;
  m.model_file = r.model_file;
  m.controller_name = r.controller_name;
  m.controller_kind = r.controller_kind;
  m.controller_version = r.controller_version;
  m.controller_file = r.controller_file;
  m.plugin_abi = r.plugin_abi;
  m.controller_params_yaml = r.controller_params_yaml;
  m.controller_params_hash = r.controller_params_hash;
  m.seed = r.seed;
  m.foot_down_threshold_N = r.foot_down_threshold_N;
  m.control_step_s = r.control_step_s;
  m.telemetry_period_s = r.telemetry_period_s;
  EmitMessage(kChannelTrialManifest, m);
  Finish();
}

void TelemetryWriter::WriteSample(const Sample& s, const std::vector<std::string>& controller_names,
                                  const std::vector<double>& controller_values) {
  CheckOpen("WriteSample");
  if (controller_names.size() != controller_values.size()) {
    throw TelemetryError("telemetry: WriteSample got " + std::to_string(controller_names.size()) +
                         " controller names but " + std::to_string(controller_values.size()) +
                         " values");
  }
  if (s.joint_rate_rad_s.size() != s.joint_angle_rad.size()) {
    throw TelemetryError("telemetry: WriteSample got " + std::to_string(s.joint_angle_rad.size()) +
                         " joint angles but " + std::to_string(s.joint_rate_rad_s.size()) +
                         " joint rates");
  }

  body_state_t b;
  b.utime = s.utime;
  b.time_s = s.time_s;
  b.num_segments = Count(s.segments.size(), "segments");
  b.position_m.reserve(s.segments.size());
  b.quaternion.reserve(s.segments.size());
  for (const SegmentPose& p : s.segments) {
    b.position_m.emplace_back(p.position_m.begin(), p.position_m.end());
    b.quaternion.emplace_back(p.quaternion.begin(), p.quaternion.end());
  }
  b.num_joints = Count(s.joint_angle_rad.size(), "joints");
  b.joint_angle_rad = s.joint_angle_rad;
  b.joint_rate_rad_s = s.joint_rate_rad_s;
  std::copy(s.com_m.begin(), s.com_m.end(), b.com_m);
  std::copy(s.com_velocity_m_s.begin(), s.com_velocity_m_s.end(), b.com_velocity_m_s);
  b.heading_rad = s.heading_rad;
  b.num_trunk = Count(s.trunk_dorsal_z.size(), "trunk segments");
  b.trunk_dorsal_z = s.trunk_dorsal_z;
  b.lowest_body_z_m = s.lowest_body_z_m;
  b.muscle_work_J = s.muscle_work_J;
  b.kinetic_energy_J = s.kinetic_energy_J;
  EmitMessage(kChannelBodyState, b);

  muscle_activation_t a;
  a.utime = s.utime;
  a.num_muscles = Count(s.activation.size(), "muscles");
  a.activation = s.activation;
  EmitMessage(kChannelMuscleActivation, a);

  foot_contact_t f;
  f.utime = s.utime;
  for (int i = 0; i < kNumLimbs; ++i) {
    f.down[i] = s.foot_down[i] ? 1 : 0;
    f.normal_force_N[i] = s.foot_force_N[i];
    for (int k = 0; k < 3; ++k) f.position_m[i][k] = s.foot_position_m[i][k];
  }
  EmitMessage(kChannelFootContact, f);

  sample_extra_t x;
  x.utime = s.utime;
  const size_t n_axial = s.body_contact_force_N.size();
  if (s.body_touching.size() != n_axial || s.immersion.size() != n_axial) {
    throw TelemetryError("telemetry: WriteSample got " + std::to_string(n_axial) + " body contact forces, " +
                         std::to_string(s.body_touching.size()) + " touching flags and " +
                         std::to_string(s.immersion.size()) + " immersion shares; expected one of each per axial segment");
  }
  x.num_segments = Count(n_axial, "axial segments");
  x.body_contact_force_N = s.body_contact_force_N;
  x.body_touching.reserve(n_axial);
  for (uint8_t t : s.body_touching) x.body_touching.push_back(t ? 1 : 0);
  x.immersion = s.immersion;
  x.gait_period_s = s.gait_period_s;
  x.drive = s.drive;
  x.drive_threshold = s.drive_threshold;
  EmitMessage(kChannelSampleExtra, x);

  controller_state_t c;
  c.utime = s.utime;
  c.num_values = Count(controller_values.size(), "controller values");
  c.name = controller_names;
  c.value = controller_values;
  EmitMessage(kChannelControllerState, c);

  Finish();
}

void TelemetryWriter::WriteEnd(int64_t utime, double time_s, const std::string& status,
                               const std::string& diagnosis) {
  CheckOpen("WriteEnd");
  trial_end_t e;
  e.utime = utime;
  e.time_s = time_s;
  e.status = status;
  e.diagnosis = diagnosis;
  EmitMessage(kChannelTrialEnd, e);
  Finish();
}

void TelemetryWriter::Close() {
  if (closed_) return;
  closed_ = true;
  std::string error;
  if (log_) {
    if (std::fflush(log_->getFilePtr()) != 0) {
      error = "telemetry: flushing log '" + log_path_ + "' failed: " + ErrnoText(errno);
    }
    log_.reset();  // fclose
  }
  lcm_.reset();
  if (!error.empty()) throw TelemetryError(error);
}

// ---------------------------------------------------------------------------------------------
// ReadLog

namespace {

// Walks the variable-length fields of an encoded message (after its 8-byte fingerprint) and
// checks that every count and string length fits in the bytes left, so that the generated
// decoder never sizes a vector from a count the payload cannot hold: one flipped byte of a count
// would otherwise ask for gigabytes before the decoder notices the short buffer. The layouts are
// those of lcmtypes/*.lcm, frozen within a major version.
class CountWalk {
 public:
  CountWalk(const void* data, int32_t size)
      : p_(static_cast<const unsigned char*>(data)), left_(size) {
    Skip(8);
  }
  void Skip(int64_t n) {
    if (!ok_ || n < 0 || n > left_) {
      ok_ = false;
      return;
    }
    p_ += n;
    left_ -= n;
  }
  /// An int32 count of elements of at least min_bytes each; 0 (and not ok) if it cannot fit.
  int64_t Count(int64_t min_bytes) {
    const int64_t n = Int32();
    if (!ok_ || n < 0 || n * min_bytes > left_) {
      ok_ = false;
      return 0;
    }
    return n;
  }
  /// An LCM string: int32 length including the terminating NUL, then the bytes.
  void String() {
    const int64_t len = Int32();
    if (!ok_ || len < 1) {
      ok_ = false;
      return;
    }
    Skip(len);
  }
  void Strings(int64_t n) {
    for (int64_t i = 0; i < n && ok_; ++i) String();
  }
  bool ok() const { return ok_; }

 private:
  int64_t Int32() {
    if (!ok_ || left_ < 4) {
      ok_ = false;
      return 0;
    }
    const uint32_t v = (uint32_t{p_[0]} << 24) | (uint32_t{p_[1]} << 16) |
                       (uint32_t{p_[2]} << 8) | uint32_t{p_[3]};
    Skip(4);
    return static_cast<int32_t>(v);
  }
  const unsigned char* p_;
  int64_t left_;
  bool ok_ = true;
};

bool CountsFit(const body_state_t*, CountWalk& w) {
  w.Skip(16);                       // utime, time_s
  w.Skip(w.Count(7 * 8) * 7 * 8);   // position_m[S][3], quaternion[S][4]
  w.Skip(w.Count(2 * 8) * 2 * 8);   // joint_angle_rad[J], joint_rate_rad_s[J]
  w.Skip(7 * 8);                    // com_m, com_velocity_m_s, heading_rad
  w.Skip(w.Count(8) * 8);           // trunk_dorsal_z[T]
  return w.ok();
}
bool CountsFit(const muscle_activation_t*, CountWalk& w) {
  w.Skip(8);
  w.Skip(w.Count(8) * 8);
  return w.ok();
}
bool CountsFit(const foot_contact_t*, CountWalk& w) { return w.ok(); }  // fixed size
bool CountsFit(const sample_extra_t*, CountWalk& w) {
  w.Skip(8);
  w.Skip(w.Count(8 + 1 + 8) * (8 + 1 + 8));  // body_contact_force_N, body_touching, immersion
  return w.ok();
}
bool CountsFit(const controller_state_t*, CountWalk& w) {
  w.Skip(8);
  const int64_t k = w.Count(5 + 8);  // a string of at least 5 bytes and a double each
  w.Strings(k);
  w.Skip(k * 8);
  return w.ok();
}
bool CountsFit(const trial_end_t*, CountWalk& w) {
  w.Skip(16);
  w.Strings(2);
  return w.ok();
}
bool CountsFit(const trial_manifest_t*, CountWalk& w) {
  w.Skip(8);
  w.Strings(10);  // library_version .. controller_file
  w.Skip(4);      // plugin_abi
  w.Strings(3);   // controller_params_yaml, controller_params_hash, seed
  w.Skip(24);     // foot_down_threshold_N, control_step_s, telemetry_period_s
  return w.ok();
}
bool CountsFit(const trial_record_t*, CountWalk& w) {
  w.Skip(8);
  w.Strings(5);  // config_text .. controller_version
  w.Skip(8);     // seed
  w.Strings(2);  // library_version, model_summary
  w.Skip(24);    // foot_down_threshold_N, control_step_s, telemetry_period_s
  for (int i = 0; i < 3 && w.ok(); ++i) w.Strings(w.Count(5));  // segment, joint, muscle names
  return w.ok();
}

template <class Msg>
Msg Decode(const lcm::LogEvent& ev, const std::string& path) {
  Msg m;
  bool ok = false;
  CountWalk walk(ev.data, ev.datalen);
  if (CountsFit(static_cast<const Msg*>(nullptr), walk)) {
    try {
      ok = m.decode(ev.data, 0, ev.datalen) == ev.datalen;
    } catch (const std::exception&) {  // e.g. std::length_error from a corrupt string length
      ok = false;
    }
  }
  if (!ok) {
    throw TelemetryError("telemetry: log '" + path + "': event " + std::to_string(ev.eventnum) +
                         " on channel " + ev.channel + " is not a valid " +
                         Msg::getTypeName() + " (wrong type or corrupt)");
  }
  return m;
}

}  // namespace

LogContents ReadLog(const std::string& path, const std::string& prefix) {
  // liblcm trusts the lengths in the file: check the framing first (log_framing.hpp), and hand
  // it only the whole events.
  LogFraming framing = CheckLogFraming(path);
  if (framing.verdict == LogVerdict::kCorrupt) throw TelemetryError("telemetry: " + framing.message);
  errno = 0;
  lcm::LogFile log(path, "r");
  if (!log.good()) {
    throw TelemetryError("telemetry: cannot open log '" + path + "': " + ErrnoText(errno));
  }
  const std::string ch_body = prefix + kChannelBodyState;
  const std::string ch_act = prefix + kChannelMuscleActivation;
  const std::string ch_foot = prefix + kChannelFootContact;
  const std::string ch_ctrl = prefix + kChannelControllerState;
  const std::string ch_extra = prefix + kChannelSampleExtra;
  const std::string ch_record = prefix + kChannelTrialRecord;
  const std::string ch_manifest = prefix + kChannelTrialManifest;
  const std::string ch_end = prefix + kChannelTrialEnd;

  std::vector<Sample> samples;
  std::vector<std::vector<std::pair<std::string, double>>> ctrl;
  std::vector<uint8_t> has_body;
  std::unordered_map<int64_t, size_t> index_of;  // utime -> latest sample with that utime
  auto sample_for = [&](int64_t utime, bool is_body) -> size_t {
    auto it = index_of.find(utime);
    // A second BODY_STATE with a utime already seen starts a new sample.
    if (it != index_of.end() && !(is_body && has_body[it->second])) return it->second;
    samples.emplace_back();
    samples.back().utime = utime;
    ctrl.emplace_back();
    has_body.push_back(0);
    index_of[utime] = samples.size() - 1;
    return samples.size() - 1;
  };

  LogContents out;
  out.framing = std::move(framing);
  int64_t events_read = 0;
  while (events_read < out.framing.complete_events) {
    const lcm::LogEvent* ev = log.readNextEvent();
    if (ev == nullptr) {  // the file changed since the check
      throw TelemetryError("telemetry: log '" + path + "' ended after " +
                           std::to_string(events_read) + " events; its framing check counted " +
                           std::to_string(out.framing.complete_events));
    }
    ++events_read;
    ++out.channel_counts[ev->channel];
    const std::string& ch = ev->channel;
    if (ch.compare(0, prefix.size(), prefix) != 0) continue;
    if (ch == ch_body) {
      const auto m = Decode<body_state_t>(*ev, path);
      const size_t i = sample_for(m.utime, true);
      has_body[i] = 1;
      Sample& s = samples[i];
      s.time_s = m.time_s;
      s.segments.resize(static_cast<size_t>(m.num_segments));
      for (size_t k = 0; k < s.segments.size(); ++k) {
        std::copy(m.position_m[k].begin(), m.position_m[k].end(), s.segments[k].position_m.begin());
        std::copy(m.quaternion[k].begin(), m.quaternion[k].end(), s.segments[k].quaternion.begin());
      }
      s.joint_angle_rad = m.joint_angle_rad;
      s.joint_rate_rad_s = m.joint_rate_rad_s;
      std::copy(m.com_m, m.com_m + 3, s.com_m.begin());
      std::copy(m.com_velocity_m_s, m.com_velocity_m_s + 3, s.com_velocity_m_s.begin());
      s.heading_rad = m.heading_rad;
      s.trunk_dorsal_z = m.trunk_dorsal_z;
      s.lowest_body_z_m = m.lowest_body_z_m;
      s.muscle_work_J = m.muscle_work_J;
      s.kinetic_energy_J = m.kinetic_energy_J;
    } else if (ch == ch_act) {
      const auto m = Decode<muscle_activation_t>(*ev, path);
      const size_t i = sample_for(m.utime, false);
      samples[i].activation = m.activation;
    } else if (ch == ch_foot) {
      const auto m = Decode<foot_contact_t>(*ev, path);
      const size_t i = sample_for(m.utime, false);
      Sample& s = samples[i];
      for (int k = 0; k < kNumLimbs; ++k) {
        s.foot_down[k] = m.down[k] ? 1 : 0;
        s.foot_force_N[k] = m.normal_force_N[k];
        for (int d = 0; d < 3; ++d) s.foot_position_m[k][d] = m.position_m[k][d];
      }
    } else if (ch == ch_extra) {
      const auto m = Decode<sample_extra_t>(*ev, path);
      Sample& s = samples[sample_for(m.utime, false)];
      s.body_contact_force_N = m.body_contact_force_N;
      s.body_touching.assign(m.body_touching.begin(), m.body_touching.end());
      for (uint8_t& t : s.body_touching) t = t ? 1 : 0;
      s.immersion = m.immersion;
      s.gait_period_s = m.gait_period_s;
      s.drive = m.drive;
      s.drive_threshold = m.drive_threshold;
    } else if (ch == ch_ctrl) {
      const auto m = Decode<controller_state_t>(*ev, path);
      const size_t i = sample_for(m.utime, false);
      auto& values = ctrl[i];
      values.clear();
      for (size_t k = 0; k < m.value.size(); ++k) values.emplace_back(m.name[k], m.value[k]);
    } else if (ch == ch_record) {
      if (out.has_record) {
        throw TelemetryError("telemetry: log '" + path + "' holds more than one " + ch_record +
                             " (several trials in one log); split it or use one log per trial");
      }
      const auto m = Decode<trial_record_t>(*ev, path);
      TrialRecord& r = out.record;
      r.config_text = m.config_text;
      r.config_hash = m.config_hash;
      r.controller_name = m.controller_name;
      r.controller_path = m.controller_path;
      r.controller_version = m.controller_version;
      r.library_version = m.library_version;
      r.model_summary = m.model_summary;
      r.seed = m.seed;
      r.foot_down_threshold_N = m.foot_down_threshold_N;
      r.control_step_s = m.control_step_s;
      r.telemetry_period_s = m.telemetry_period_s;
      r.segment_names = m.segment_name;
      r.joint_names = m.joint_name;
      r.muscle_names = m.muscle_name;
      out.has_record = true;
    } else if (ch == ch_manifest) {
      if (out.has_manifest) {
        throw TelemetryError("telemetry: log '" + path + "' holds more than one " + ch_manifest +
                             " (several trials in one log); split it or use one log per trial");
      }
      const auto m = Decode<trial_manifest_t>(*ev, path);
      TrialManifest& r = out.manifest;
      r.library_version = m.library_version;
      r.trial_yaml = m.trial_yaml;
      r.trial_hash = m.trial_hash;
      r.model_yaml = m.model_yaml;
      r.model_hash = m.model_hash;
      r.model_file = m.model_file;
      r.controller_name = m.controller_name;
      r.controller_kind = m.controller_kind;
      r.controller_version = m.controller_version;
      r.controller_file = m.controller_file;
      r.plugin_abi = m.plugin_abi;
      r.controller_params_yaml = m.controller_params_yaml;
      r.controller_params_hash = m.controller_params_hash;
      r.seed = m.seed;
      r.foot_down_threshold_N = m.foot_down_threshold_N;
      r.control_step_s = m.control_step_s;
      r.telemetry_period_s = m.telemetry_period_s;
      out.has_manifest = true;
    } else if (ch == ch_end) {
      const auto m = Decode<trial_end_t>(*ev, path);
      out.end_utime = m.utime;
      out.end_time_s = m.time_s;
      out.end_status = m.status;
      out.end_diagnosis = m.diagnosis;
    }
  }

  // Order by utime (a no-op for TelemetryWriter logs; a live stream may interleave).
  std::vector<size_t> order(samples.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return samples[a].utime < samples[b].utime; });
  out.samples.reserve(samples.size());
  out.controller_values.reserve(samples.size());
  for (size_t i : order) {
    out.samples.push_back(std::move(samples[i]));
    out.controller_values.push_back(std::move(ctrl[i]));
  }
  return out;
}

}  // namespace salamander
