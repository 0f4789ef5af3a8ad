#pragma once
/// @file telemetry.hpp  Trial telemetry over LCM: publish samples live and/or write an LCM log,
/// and read such a log back into Samples (docs/telemetry.md).
///
/// Channels (prefix default "SAL_"):
///   <prefix>TRIAL_RECORD       salamander::trial_record_t      once, before the first sample
///   <prefix>BODY_STATE         salamander::body_state_t        every sample
///   <prefix>MUSCLE_ACTIVATION  salamander::muscle_activation_t every sample
///   <prefix>FOOT_CONTACT       salamander::foot_contact_t      every sample
///   <prefix>SAMPLE_EXTRA       salamander::sample_extra_t      every sample (since 0.2)
///   <prefix>CONTROLLER_STATE   salamander::controller_state_t  every sample
///   <prefix>TRIAL_END          salamander::trial_end_t         once, when the trial stops
/// Every message carries utime = simulated microseconds; a sample's five messages share it.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "salamander/log_framing.hpp"
#include "salamander/sample.hpp"

namespace lcm {
class LCM;
class LogFile;
}  // namespace lcm

namespace salamander {

/// Channel names, without the prefix.
inline constexpr const char* kChannelBodyState = "BODY_STATE";
inline constexpr const char* kChannelMuscleActivation = "MUSCLE_ACTIVATION";
inline constexpr const char* kChannelFootContact = "FOOT_CONTACT";
inline constexpr const char* kChannelControllerState = "CONTROLLER_STATE";
inline constexpr const char* kChannelSampleExtra = "SAMPLE_EXTRA";
inline constexpr const char* kChannelTrialRecord = "TRIAL_RECORD";
inline constexpr const char* kChannelTrialManifest = "TRIAL_MANIFEST";
inline constexpr const char* kChannelTrialEnd = "TRIAL_END";
inline constexpr const char* kDefaultChannelPrefix = "SAL_";

/// What is needed to reproduce and interpret a trial; sent once as <prefix>TRIAL_RECORD.
struct TrialRecord {
  std::string config_text;         ///< the resolved configuration, YAML
  std::string config_hash;         ///< hash of config_text
  std::string controller_name;     ///< controller plugin name
  std::string controller_path;     ///< file the plugin was loaded from
  std::string controller_version;  ///< plugin version string
  std::string library_version;     ///< libsalamander version
  std::string model_summary;       ///< human-readable model summary
  int64_t seed = 0;                ///< random seed
  double foot_down_threshold_N = 0;  ///< Sample::foot_down is foot_force_N > this, N
  double control_step_s = 0;         ///< controller period, s
  double telemetry_period_s = 0;     ///< period between samples, s
  std::vector<std::string> segment_names;  ///< order of Sample::segments
  std::vector<std::string> joint_names;    ///< order of Sample::joint_angle_rad / joint_rate_rad_s
  std::vector<std::string> muscle_names;   ///< order of Sample::activation
};

/// The complete record of a trial (0.2; LCM trial_manifest_t on <prefix>TRIAL_MANIFEST, right
/// after the TRIAL_RECORD): the trial, model and controller parameter texts with their hashes,
/// and no machine path. salamander-analyze takes the model from it.
struct TrialManifest {
  std::string library_version;
  std::string trial_yaml, trial_hash;
  std::string model_yaml;   ///< ModelParams::yaml; "" if the values were changed in code
  std::string model_hash;   ///< ModelHash()
  std::string model_file;   ///< file name, no folder
  std::string controller_name, controller_kind, controller_version, controller_file;
  int32_t plugin_abi = 0;
  std::string controller_params_yaml, controller_params_hash;
  std::string seed;         ///< decimal
  double foot_down_threshold_N = 0, control_step_s = 0, telemetry_period_s = 0;
};

/// Any telemetry failure: LCM or log cannot be created/written, malformed or unreadable log.
/// The message names the URL, path or channel concerned.
class TelemetryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Publishes samples to an LCM URL (udpm://, file://...?mode=w, memq://) and/or writes an
/// lcm::LogFile directly. Not thread-safe: one writer per trial, called from the trial's thread.
class TelemetryWriter {
 public:
  /// @param url      any LCM URL, or empty for no publishing.
  /// @param log_path if non-empty, also write every message through lcm::LogFile with the event
  ///                 timestamp = simulated µs, so identical trials give bit-identical files.
  ///                 An existing file is overwritten.
  /// @param prefix   channel prefix (default "SAL_").
  /// @throws TelemetryError naming the URL/path when LCM cannot be created (lcm.good() false)
  ///         or the log cannot be opened for writing.
  TelemetryWriter(const std::string& url, const std::string& log_path,
                  const std::string& prefix = kDefaultChannelPrefix);
  /// Closes (see Close()); never throws.
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  /// Each Write* call writes all its messages to the log, flushes it, and publishes them; a
  /// publish failure (e.g. udpm:// network gone) throws only after that, so the log stays whole.

  /// Sends <prefix>TRIAL_RECORD. @throws TelemetryError on a publish/write failure or if closed.
  void WriteRecord(const TrialRecord& record, int64_t utime);
  /// Sends <prefix>TRIAL_MANIFEST. @throws TelemetryError as WriteRecord.
  void WriteManifest(const TrialManifest& manifest, int64_t utime);
  /// Sends <prefix>BODY_STATE, MUSCLE_ACTIVATION, FOOT_CONTACT and CONTROLLER_STATE, all with
  /// utime = sample.utime. controller_names and controller_values must have the same size.
  /// @throws TelemetryError on a size mismatch, a publish/write failure, or if closed.
  void WriteSample(const Sample& sample, const std::vector<std::string>& controller_names,
                   const std::vector<double>& controller_values);
  /// Sends <prefix>TRIAL_END. status: "ok", "fell", "diverged", "controller_failed" or "interrupted".
  void WriteEnd(int64_t utime, double time_s, const std::string& status,
                const std::string& diagnosis);
  /// Flushes and closes the log and the LCM instance. Idempotent (a second call does nothing).
  /// Every Write* call already flushes the log, so the log stays readable however the writer
  /// stops (up to the last call). @throws TelemetryError if the final flush fails.
  void Close();

  bool closed() const { return closed_; }
  const std::string& url() const { return url_; }
  const std::string& log_path() const { return log_path_; }
  const std::string& prefix() const { return prefix_; }
  /// The LCM instance publishing to url (nullptr without url or after Close()). Useful to
  /// subscribe on the same memq:// instance, whose messages never leave that instance.
  lcm::LCM* lcm_instance() { return lcm_.get(); }

 private:
  void Emit(const char* channel, const void* data, size_t size, int64_t utime);
  template <class Msg>
  void EmitMessage(const char* channel, const Msg& msg);
  void CheckOpen(const char* what);  // throws if closed; starts a Write* call
  void Finish();  // flush the log, then report a publish failure of this call

  std::string url_, log_path_, prefix_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::unique_ptr<lcm::LogFile> log_;
  std::vector<uint8_t> buffer_;
  std::string publish_error_;
  bool closed_ = false;
};

/// A log read back. samples[i] and controller_values[i] belong to the same instant.
struct LogContents {
  TrialRecord record;                  ///< from <prefix>TRIAL_RECORD (default if absent)
  bool has_record = false;             ///< a TRIAL_RECORD was found
  TrialManifest manifest;              ///< from <prefix>TRIAL_MANIFEST (0.2; default if absent)
  bool has_manifest = false;           ///< a TRIAL_MANIFEST was found (a log written by 0.2 or later)
  std::vector<Sample> samples;         ///< one per distinct utime of the sample channels, by utime
  std::string end_status;              ///< TRIAL_END status; empty if the log has no TRIAL_END
  std::string end_diagnosis;           ///< TRIAL_END diagnosis
  double end_time_s = 0;               ///< TRIAL_END time_s (0 if absent)
  int64_t end_utime = 0;               ///< TRIAL_END utime (0 if absent)
  std::map<std::string, size_t> channel_counts;  ///< events per channel (all channels in the log)
  std::vector<std::vector<std::pair<std::string, double>>> controller_values;  ///< per sample
  /// The framing check of the file (log_framing.hpp): kOk, or kCutShort when the writer was
  /// killed mid-event (the contents are then every event up to framing.complete_events, and
  /// framing.message is the warning to show: "log '...' is cut short after event N: ...").
  LogFraming framing;
};

/// Reads a log written by TelemetryWriter (or by lcm-logger from a live stream) back into
/// samples: every double equals the one written. Sample::foot_down, foot_force_N,
/// foot_position_m and activation come from the FOOT_CONTACT / MUSCLE_ACTIVATION messages of the
/// same utime, the body contact, immersion, gait period and drive from SAMPLE_EXTRA (left empty
/// and 0 for a log written before 0.2, which has none). Channels not starting with prefix are only counted. The file's framing is checked
/// first (CheckLogFraming): a log cut short (a killed writer's incomplete last event) is read up
/// to its last whole event and says so in LogContents::framing; a corrupt one is an error.
/// @throws TelemetryError naming the path if it cannot be opened, its framing is corrupt (names
///         the byte offset, the event and what was wrong), a message cannot be decoded (names
///         channel and event number), or the log holds more than one TRIAL_RECORD.
LogContents ReadLog(const std::string& path, const std::string& prefix = kDefaultChannelPrefix);

}  // namespace salamander
