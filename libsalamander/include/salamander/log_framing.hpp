#pragma once
/// @file log_framing.hpp  The framing check every log reader runs before it hands a file to
/// liblcm (docs/telemetry.md, "Corrupt and cut-short logs"). python/salamander/log.py
/// (check_framing) implements the same rules with the same messages.
///
/// An LCM event log is a sequence of events, each:
///   uint32 sync word 0xEDA1DA01, int64 event number, int64 timestamp, int32 channel length,
///   int32 data length, the channel's bytes, the data's bytes   (all big endian).
#include <cstdint>
#include <string>

namespace salamander {

/// Sync word that starts every LCM log event.
inline constexpr uint32_t kLogSyncWord = 0xEDA1DA01u;
/// Bytes of an event header: sync word, event number, timestamp, channel and data lengths.
inline constexpr int64_t kLogEventHeaderBytes = 4 + 8 + 8 + 4 + 4;
/// Longest channel name accepted, bytes (LCM itself allows 63).
inline constexpr int32_t kLogMaxChannelBytes = 256;
/// Largest event payload accepted, bytes (256 MiB; our largest message is a few kB).
inline constexpr int32_t kLogMaxDataBytes = 256 * 1024 * 1024;

/// What the framing check found.
enum class LogVerdict {
  kOk,        ///< every event whole, from the first byte to the last
  kCutShort,  ///< whole events, then one incomplete event at the end of the file (a killed writer)
  kCorrupt,   ///< bad framing before the end of the file: not a readable log
};

/// The framing of one log file. `message` is the sentence both readers report.
struct LogFraming {
  LogVerdict verdict = LogVerdict::kOk;
  int64_t complete_events = 0;  ///< whole, valid events from the start of the file
  int64_t file_bytes = 0;       ///< size of the file, bytes
  int64_t offset = 0;           ///< cut short: first byte of the incomplete event; corrupt: the bad field
  std::string what;             ///< what was wrong ("" when ok)
  std::string message;          ///< e.g. "log 'x.lcmlog' is corrupt at byte offset 60 (event 1): ..."
};

/// "ok", "cut_short" or "corrupt".
const char* LogVerdictName(LogVerdict v);

/// Reads only the event headers of the file at `path` (seeking over channels and payloads) and
/// checks, event by event: the sync word; the event number (events are numbered 0, 1, 2, ... in
/// file order, as liblcm's writer numbers them); channel length in 1..kLogMaxChannelBytes; data
/// length in 0..kLogMaxDataBytes; the channel's bytes printable ASCII (0x20..0x7E). A last event that runs past the end of the file, with every
/// field present so far valid (a sync-word prefix, a valid number, valid lengths), is "cut
/// short"; any other violation is "corrupt". An empty file is ok (no events).
/// A bad file is a verdict, not an exception. @throws TelemetryError (telemetry.hpp) naming the
/// path if the file cannot be opened or read.
LogFraming CheckLogFraming(const std::string& path);

}  // namespace salamander
