// The framing check of LCM logs (log_framing.hpp, docs/telemetry.md "Corrupt and cut-short
// logs") and ReadLog on damaged files: the issue's 60-byte file, every truncation of a log, bad
// sync words, event numbers and lengths in the middle, trailing bytes, and corrupt counts inside
// a message (which must not make the decoder allocate gigabytes).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string>
#include <vector>

#include "salamander/log_framing.hpp"
#include "salamander/telemetry.hpp"

namespace fs = std::filesystem;
using salamander::CheckLogFraming;
using salamander::LogFraming;
using salamander::LogVerdict;
using salamander::ReadLog;
using salamander::Sample;
using salamander::TelemetryError;
using salamander::TelemetryWriter;

namespace {

constexpr int kSamples = 5;

Sample MakeSample(int i) {
  Sample s;
  s.utime = i * 5000;
  s.time_s = i * 0.005;
  s.segments.resize(23);
  for (size_t k = 0; k < s.segments.size(); ++k) s.segments[k].position_m = {0.01 * k, 0.0, 0.01};
  s.joint_angle_rad.assign(26, 0.1 * i);
  s.joint_rate_rad_s.assign(26, 0.2);
  s.trunk_dorsal_z.assign(5, 1.0);
  s.activation.assign(52, 0.2);
  s.foot_down = {1, 0, 1, 0};
  return s;
}

fs::path OutDir() {
  const fs::path dir = fs::path(SALAMANDER_BINARY_DIR) / "tests" / "log_framing_out";
  fs::create_directories(dir);
  return dir;
}
fs::path OutFile(const std::string& suffix = ".lcmlog") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return OutDir() / (std::string(info->test_suite_name()) + "." + info->name() + suffix);
}

// A whole synthetic trial: record, kSamples samples (5 events each: body, activation, feet,
// extra, controller), end = 2 + 5 kSamples events.
std::string TrialBytes() {
  const fs::path path = OutFile(".trial.lcmlog");  // one per test: ctest runs them in parallel
  {
    TelemetryWriter w("", path.string(), "SAL_");
    salamander::TrialRecord r;
    r.config_text = "trial:\n  duration_s: 0.025\n";
    r.controller_name = "tonic";
    r.segment_names.assign(23, "seg");
    r.joint_names.assign(26, "joint");
    r.muscle_names.assign(52, "muscle");
    w.WriteRecord(r, 0);
    for (int i = 0; i < kSamples; ++i) w.WriteSample(MakeSample(i), {"frequency_Hz"}, {2.0});
    w.WriteEnd(kSamples * 5000, kSamples * 0.005, "ok", "");
  }
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
constexpr int64_t kTrialEvents = 2 + 5 * kSamples;

// Removes the file first: ext4 flushes a file truncated to 0 and rewritten on close (its
// auto_da_alloc heuristic), which made each rewrite cost milliseconds.
void Write(const fs::path& p, const std::string& bytes) {
  fs::remove(p);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << p;
}

uint32_t Be32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}
void PutBe32(std::string& b, size_t at, uint32_t v) {
  for (size_t i = 0; i < 4; ++i) b[at + i] = static_cast<char>(v >> (8 * (3 - i)));
}
void PutBe64(std::string& b, size_t at, uint64_t v) {
  for (size_t i = 0; i < 8; ++i) b[at + i] = static_cast<char>(v >> (8 * (7 - i)));
}

struct Event {
  size_t start, channel_len, data_len;
  std::string channel;
  size_t data() const { return start + 28 + channel_len; }
  size_t end() const { return data() + data_len; }
};
// The events of a well-formed log (the test's own parser, independent of the checker).
std::vector<Event> Events(const std::string& b) {
  std::vector<Event> ev;
  for (size_t pos = 0; pos < b.size();) {
    Event e{pos, Be32(b, pos + 20), Be32(b, pos + 24), ""};
    e.channel = b.substr(pos + 28, e.channel_len);
    ev.push_back(e);
    pos = e.end();
  }
  return ev;
}

void ExpectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

// Checks the verdict, the offset and the message, and that ReadLog agrees.
LogFraming ExpectCorrupt(const std::string& bytes, int64_t offset, int64_t event,
                         const std::string& what) {
  const fs::path p = OutFile();
  Write(p, bytes);
  const LogFraming f = CheckLogFraming(p.string());
  EXPECT_EQ(f.verdict, LogVerdict::kCorrupt) << f.message;
  EXPECT_EQ(f.offset, offset) << f.message;
  EXPECT_EQ(f.complete_events, event) << f.message;
  EXPECT_EQ(f.message, "log '" + p.string() + "' is corrupt at byte offset " +
                           std::to_string(offset) + " (event " + std::to_string(event) + "): " + what);
  try {
    ReadLog(p.string());
    ADD_FAILURE() << "ReadLog read a corrupt log: " << f.message;
  } catch (const TelemetryError& e) {
    EXPECT_EQ(std::string(e.what()), "telemetry: " + f.message);
  }
  return f;
}

TEST(LogFraming, WholeLogIsOk) {
  const fs::path p = OutFile();
  Write(p, TrialBytes());
  const LogFraming f = CheckLogFraming(p.string());
  EXPECT_EQ(f.verdict, LogVerdict::kOk);
  EXPECT_EQ(f.complete_events, kTrialEvents);
  EXPECT_EQ(f.message, "log '" + p.string() + "': ok, " + std::to_string(kTrialEvents) + " events");
  const auto log = ReadLog(p.string());
  EXPECT_EQ(log.framing.verdict, LogVerdict::kOk);
  EXPECT_EQ(log.samples.size(), static_cast<size_t>(kSamples));
  EXPECT_EQ(log.end_status, "ok");
}

TEST(LogFraming, EmptyFileIsOkWithNoEvent) {
  const fs::path p = OutFile();
  Write(p, "");
  const LogFraming f = CheckLogFraming(p.string());
  EXPECT_EQ(f.verdict, LogVerdict::kOk);
  EXPECT_EQ(f.complete_events, 0);
  EXPECT_TRUE(ReadLog(p.string()).samples.empty());
}

TEST(LogFraming, MissingFileThrowsNamingIt) {
  try {
    CheckLogFraming("/nonexistent/x.lcmlog");
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    ExpectContains(e.what(), "/nonexistent/x.lcmlog");
  }
}

// The crash: 60 bytes, a first event whose data length field is 0x7FFFFFFF (liblcm
// 1.3.1 and the lcm wheel crash with SIGSEGV on it).
TEST(LogFraming, SixtyByteFileWithCorruptLengthIsCorrupt) {
  std::string b = TrialBytes().substr(0, 60);
  PutBe32(b, 24, 0x7FFFFFFF);
  ExpectCorrupt(b, 24, 0, "data length 2147483647, expected 0 to 268435456");
}

TEST(LogFraming, EveryTruncationIsCutShortAfterTheLastWholeEvent) {
  const std::string whole = TrialBytes();
  const std::vector<Event> ev = Events(whole);
  ASSERT_EQ(static_cast<int64_t>(ev.size()), kTrialEvents);
  const fs::path p = OutFile();
  size_t whole_events = 0;  // events ending at or before the cut
  for (size_t cut = 0; cut <= whole.size(); ++cut) {
    while (whole_events < ev.size() && ev[whole_events].end() <= cut) ++whole_events;
    Write(p, whole.substr(0, cut));
    const LogFraming f = CheckLogFraming(p.string());
    const bool boundary = cut == 0 || (whole_events > 0 && ev[whole_events - 1].end() == cut);
    ASSERT_EQ(f.verdict, boundary ? LogVerdict::kOk : LogVerdict::kCutShort)
        << "cut at " << cut << ": " << f.message;
    ASSERT_EQ(f.complete_events, static_cast<int64_t>(whole_events)) << f.message;
    const salamander::LogContents c = ReadLog(p.string());
    size_t read = 0;
    for (const auto& kv : c.channel_counts) read += kv.second;
    ASSERT_EQ(read, whole_events) << "cut at " << cut;
    if (!boundary) {
      ASSERT_EQ(f.offset, static_cast<int64_t>(whole_events > 0 ? ev[whole_events - 1].end() : 0));
      const std::string n = std::to_string(static_cast<int64_t>(whole_events) - 1);
      if (whole_events == 0) {
        ExpectContains(f.message, "is cut short before its first event");
      } else {
        ExpectContains(f.message, "log '" + p.string() + "' is cut short after event " + n + ": event " +
                                      std::to_string(whole_events) + " at byte offset " +
                                      std::to_string(f.offset) + " is incomplete (the file ends after ");
        ExpectContains(f.message, "; read up to event " + n);
      }
      EXPECT_EQ(c.framing.message, f.message);
    }
  }
  // One message spelled out: cut 3 bytes into the header of the last event.
  Write(p, whole.substr(0, ev.back().start + 3));
  EXPECT_EQ(CheckLogFraming(p.string()).message,
            "log '" + p.string() + "' is cut short after event 25: event 26 at byte offset " +
                std::to_string(ev.back().start) +
                " is incomplete (the file ends after 3 bytes, inside its 28-byte header); read up "
                "to event 25");
}

TEST(LogFraming, CutShortLogKeepsItsSamples) {
  const std::string whole = TrialBytes();
  const std::vector<Event> ev = Events(whole);
  const fs::path p = OutFile();
  // Into the data of the last sample's FOOT_CONTACT (events: record, 5 per sample, end).
  const Event& foot = ev[1 + 5 * (kSamples - 1) + 2];
  ASSERT_EQ(foot.channel, "SAL_FOOT_CONTACT");
  Write(p, whole.substr(0, foot.data() + 10));
  const auto c = ReadLog(p.string());
  EXPECT_EQ(c.framing.verdict, LogVerdict::kCutShort);
  EXPECT_EQ(c.framing.complete_events, 1 + 5 * (kSamples - 1) + 2);
  ASSERT_EQ(c.samples.size(), static_cast<size_t>(kSamples));
  EXPECT_TRUE(c.has_record);
  EXPECT_EQ(c.end_status, "");
  EXPECT_EQ(c.samples.back().joint_angle_rad, MakeSample(kSamples - 1).joint_angle_rad);
  ExpectContains(c.framing.message,
                 "is cut short after event " + std::to_string(c.framing.complete_events - 1));
}

TEST(LogFraming, BadSyncWordInTheMiddleIsCorrupt) {
  std::string b = TrialBytes();
  const Event e = Events(b)[7];
  PutBe32(b, e.start, 0x12345678);
  ExpectCorrupt(b, static_cast<int64_t>(e.start), 7, "bad sync word 0x12345678, expected 0xEDA1DA01");
}

TEST(LogFraming, WrongEventNumberIsCorrupt) {
  std::string b = TrialBytes();
  const Event e = Events(b)[5];
  PutBe64(b, e.start + 4, 9);
  ExpectCorrupt(b, static_cast<int64_t>(e.start + 4), 5,
                "event number 9, expected 5 (events are numbered 0, 1, 2, ... in file order)");
}

TEST(LogFraming, ChannelLengthOutOfBoundsIsCorrupt) {
  for (const int32_t bad : {0, -1, 257, 1 << 30}) {
    std::string b = TrialBytes();
    const Event e = Events(b)[3];
    PutBe32(b, e.start + 20, static_cast<uint32_t>(bad));
    ExpectCorrupt(b, static_cast<int64_t>(e.start + 20), 3,
                  "channel length " + std::to_string(bad) + ", expected 1 to 256");
  }
}

// The lcm wheel raises UnicodeDecodeError on a channel that is not UTF-8; a flipped byte in a
// channel name is corruption for both readers.
TEST(LogFraming, ChannelByteNotPrintableIsCorrupt) {
  std::string b = TrialBytes();
  const Event e = Events(b)[6];
  b[e.start + 28 + 4] = static_cast<char>(0xC6);
  ExpectCorrupt(b, static_cast<int64_t>(e.start + 28 + 4), 6,
                "channel byte 0xC6 at position 4 is not printable ASCII (0x20 to 0x7E)");
  // Cut inside a channel whose bytes so far are fine: cut short.
  const std::string whole = TrialBytes();
  const fs::path p = OutFile();
  Write(p, whole.substr(0, e.start + 28 + 4));
  EXPECT_EQ(CheckLogFraming(p.string()).verdict, LogVerdict::kCutShort);
}

TEST(LogFraming, DataLengthOutOfBoundsIsCorrupt) {
  for (const int32_t bad : {-1, -2147483647 - 1, 268435457}) {
    std::string b = TrialBytes();
    const Event e = Events(b)[2];
    PutBe32(b, e.start + 24, static_cast<uint32_t>(bad));
    ExpectCorrupt(b, static_cast<int64_t>(e.start + 24), 2,
                  "data length " + std::to_string(bad) + ", expected 0 to 268435456");
  }
}

// A wrong but plausible length in the middle puts the next event in the wrong place: corrupt
// there, not cut short.
TEST(LogFraming, PlausibleWrongLengthInTheMiddleIsCorrupt) {
  std::string b = TrialBytes();
  const std::vector<Event> ev = Events(b);
  PutBe32(b, ev[4].start + 24, static_cast<uint32_t>(ev[4].data_len + 1));
  const fs::path p = OutFile();
  Write(p, b);
  const LogFraming f = CheckLogFraming(p.string());
  EXPECT_EQ(f.verdict, LogVerdict::kCorrupt) << f.message;
  EXPECT_EQ(f.offset, static_cast<int64_t>(ev[4].end() + 1));
  EXPECT_EQ(f.complete_events, 5);
  EXPECT_THROW(ReadLog(p.string()), TelemetryError);
}

TEST(LogFraming, TrailingBytes) {
  const std::string whole = TrialBytes();
  const int64_t end = static_cast<int64_t>(whole.size());
  // Not an event: corrupt at the old end of the file.
  ExpectCorrupt(whole + "junk", end, kTrialEvents, "bad sync word 0x6A756E6B, expected 0xEDA1DA01");
  ExpectCorrupt(whole + "\x12", end, kTrialEvents,
                "sync word starts 0x12 (the file ends after 1 of its 4 bytes), expected 0xEDA1DA01");
  // The start of a sync word, or of the right event number: the next event was being written.
  for (const std::string& tail : {std::string("\xED\xA1"), std::string("\xED\xA1\xDA\x01\x00\x00", 6)}) {
    const fs::path p = OutFile();
    Write(p, whole + tail);
    const LogFraming f = CheckLogFraming(p.string());
    EXPECT_EQ(f.verdict, LogVerdict::kCutShort) << f.message;
    EXPECT_EQ(f.complete_events, kTrialEvents);
  }
  // A partial event number that cannot be this event's number is corrupt.
  ExpectCorrupt(whole + std::string("\xED\xA1\xDA\x01\x00\x07", 6), end + 4, kTrialEvents,
                "event number starts 0x0007 (the file ends after 2 of its 8 bytes), expected 27 "
                "(events are numbered 0, 1, 2, ... in file order)");
}

// Counts inside a message are checked against its length before the generated decoder sizes
// its vectors: a corrupt count is a clear error, at once, not a multi-gigabyte allocation.
TEST(LogFraming, CorruptCountInsideAMessageIsAnErrorNotAnAllocation) {
  const std::string whole = TrialBytes();
  const std::vector<Event> ev = Events(whole);
  struct Case {
    size_t event;
    size_t offset;  // in the payload: 8 fingerprint bytes, then the fields
    uint32_t value;
    const char* type;
  };
  const Case cases[] = {
      {1, 8 + 16, 0x00FFFFFFu, "body_state_t"},        // num_segments: 16 M
      {1, 8 + 16, 0x7FFFFFFFu, "body_state_t"},
      {1, 8 + 16, 0xFFFFFFFFu, "body_state_t"},        // -1
      {2, 8 + 8, 0x0FFFFFFFu, "muscle_activation_t"},  // num_muscles
      {4, 8 + 8, 0x7FFFFFFFu, "sample_extra_t"},       // num_segments
      {4, 8 + 8, 0x00FFFFFFu, "sample_extra_t"},
      {5, 8 + 8, 0x7FFFFFFFu, "controller_state_t"},   // num_values
      {5, 8 + 12, 0u, "controller_state_t"},           // first name: length 0
      {0, 8 + 8, 0x7FFFFFF0u, "trial_record_t"},       // config_text length
      {ev.size() - 1, 8 + 16, 0xFFFFFFFFu, "trial_end_t"},  // status length -1
  };
  ASSERT_EQ(ev[1].channel, "SAL_BODY_STATE");
  ASSERT_EQ(ev[2].channel, "SAL_MUSCLE_ACTIVATION");
  ASSERT_EQ(ev[4].channel, "SAL_SAMPLE_EXTRA");
  ASSERT_EQ(ev[5].channel, "SAL_CONTROLLER_STATE");
  ASSERT_EQ(ev[0].channel, "SAL_TRIAL_RECORD");
  ASSERT_EQ(ev.back().channel, "SAL_TRIAL_END");
  for (const Case& c : cases) {
    std::string b = whole;
    PutBe32(b, ev[c.event].data() + c.offset, c.value);
    const fs::path p = OutFile();
    Write(p, b);
    EXPECT_EQ(CheckLogFraming(p.string()).verdict, LogVerdict::kOk);  // the framing is fine
    const auto t0 = std::chrono::steady_clock::now();
    try {
      ReadLog(p.string());
      ADD_FAILURE() << "no exception for " << c.type << " value " << c.value;
    } catch (const TelemetryError& e) {
      ExpectContains(e.what(), p.string());
      ExpectContains(e.what(), "event " + std::to_string(c.event) + " on channel " + ev[c.event].channel +
                                   " is not a valid " + std::string(c.type));
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
}

}  // namespace
