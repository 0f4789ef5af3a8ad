// Telemetry: LCM log write/read round trip (bit-exact), bit-identical files, memq:// and
// file:// round trips, construction errors, readability after Close()/destruction/truncation,
// and the log the Python test (tests/python/test_log.py) reads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "salamander/body_state_t.hpp"
#include "salamander/controller_state_t.hpp"
#include "salamander/foot_contact_t.hpp"
#include "salamander/muscle_activation_t.hpp"
#include "salamander/trial_end_t.hpp"
#include "salamander/trial_record_t.hpp"
#include "salamander/telemetry.hpp"

namespace fs = std::filesystem;
using salamander::ReadLog;
using salamander::Sample;
using salamander::TelemetryError;
using salamander::TelemetryWriter;
using salamander::TrialRecord;

namespace {

// Sizes of the synthetic animal (the shapes tests/python/test_log.py expects).
constexpr int kSegments = 23, kJoints = 26, kMuscles = 36, kTrunk = 5, kCtrl = 5, kSamples = 40;
constexpr int64_t kStepUs = 10000;

// Value of one synthetic field. tests/python/test_log.py computes the same expression in the
// same order, so both languages get the same double.
double V(int i, int field, int a, int b) { return field + i * 0.001 + a * 0.1 + b * 0.01; }

Sample MakeSample(int i) {
  Sample s;
  s.utime = i * kStepUs;
  s.time_s = i * 0.01;
  s.segments.resize(kSegments);
  for (int k = 0; k < kSegments; ++k) {
    for (int d = 0; d < 3; ++d) s.segments[k].position_m[d] = V(i, 1, k, d);
    for (int d = 0; d < 4; ++d) s.segments[k].quaternion[d] = V(i, 2, k, d);
  }
  for (int j = 0; j < kJoints; ++j) {
    s.joint_angle_rad.push_back(V(i, 3, j, 0));
    s.joint_rate_rad_s.push_back(V(i, 4, j, 0));
  }
  for (int d = 0; d < 3; ++d) {
    s.com_m[d] = V(i, 5, d, 0);
    s.com_velocity_m_s[d] = V(i, 6, d, 0);
  }
  s.heading_rad = V(i, 7, 0, 0);
  for (int k = 0; k < kTrunk; ++k) s.trunk_dorsal_z.push_back(V(i, 8, k, 0));
  s.lowest_body_z_m = V(i, 9, 0, 0);
  s.muscle_work_J = V(i, 10, 0, 0);
  s.kinetic_energy_J = V(i, 11, 0, 0);
  for (int f = 0; f < 4; ++f) {
    s.foot_force_N[f] = V(i, 12, f, 0);
    for (int d = 0; d < 3; ++d) s.foot_position_m[f][d] = V(i, 13, f, d);
    s.foot_down[f] = (i + f) % 3 == 0 ? 1 : 0;
  }
  for (int m = 0; m < kMuscles; ++m) s.activation.push_back(V(i, 14, m, 0));
  for (int k = 0; k < 15; ++k) {
    s.body_contact_force_N.push_back(V(i, 16, k, 0));
    s.body_touching.push_back((i + k) % 4 == 0 ? 1 : 0);
    s.immersion.push_back(V(i, 17, k, 0));
  }
  s.gait_period_s = V(i, 18, 0, 0);
  s.drive = V(i, 19, 0, 0);
  s.drive_threshold = V(i, 20, 0, 0);
  return s;
}

std::vector<std::string> ControllerNames() {
  std::vector<std::string> n;
  for (int k = 0; k < kCtrl; ++k) n.push_back("phase_" + std::to_string(k) + "_rad");
  return n;
}
std::vector<double> ControllerValues(int i) {
  std::vector<double> v;
  for (int k = 0; k < kCtrl; ++k) v.push_back(V(i, 15, k, 0));
  return v;
}

TrialRecord MakeRecord() {
  TrialRecord r;
  r.config_text = "model:\n  name: pleurodeles\n  mass_kg: 0.0125  # \xc2\xb5-check\ncontroller: cpg\n";
  r.config_hash = "0123456789abcdef";
  r.controller_name = "cpg";
  r.controller_path = "/usr/lib/salamander/plugins/libsalamander_cpg.so";
  r.controller_version = "1.2.3";
  r.library_version = "0.1.0";
  r.model_summary = "15 body segments, 8 limb segments, 26 joints, 36 muscles";
  r.seed = 1234567890123LL;
  r.foot_down_threshold_N = 0.001;
  r.control_step_s = 0.001;
  r.telemetry_period_s = 0.01;
  for (int k = 0; k < kSegments; ++k) r.segment_names.push_back("seg" + std::to_string(k));
  for (int k = 0; k < kJoints; ++k) r.joint_names.push_back("joint" + std::to_string(k));
  for (int k = 0; k < kMuscles; ++k) r.muscle_names.push_back("muscle" + std::to_string(k));
  return r;
}

// Writes the standard synthetic trial: record, kSamples samples, end.
void WriteTrial(TelemetryWriter& w, int n = kSamples, bool end = true) {
  w.WriteRecord(MakeRecord(), 0);
  for (int i = 0; i < n; ++i) w.WriteSample(MakeSample(i), ControllerNames(), ControllerValues(i));
  if (end) w.WriteEnd(n * kStepUs, n * 0.01, "ok", "");
}

fs::path OutDir() {
  const fs::path dir = fs::path(SALAMANDER_BINARY_DIR) / "tests" / "telemetry_out";
  fs::create_directories(dir);
  return dir;
}
fs::path OutFile(const std::string& suffix = ".lcmlog") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p = OutDir() / (std::string(info->test_suite_name()) + "." + info->name() + suffix);
  fs::remove(p);
  return p;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Bitwise equality of doubles (distinguishes -0.0, NaN payloads).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

#define EXPECT_SAME(a, b) EXPECT_TRUE(Same((a), (b))) << #a << " = " << (a) << " vs " << (b)

template <class A, class B>
void ExpectSameRange(const A& a, const B& b, const char* what) {
  ASSERT_EQ(std::size(a), std::size(b)) << what;
  for (size_t k = 0; k < std::size(a); ++k) {
    EXPECT_TRUE(Same(a[k], b[k])) << what << "[" << k << "] " << a[k] << " vs " << b[k];
  }
}

void ExpectSameSample(const Sample& a, const Sample& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_SAME(a.time_s, b.time_s);
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (size_t k = 0; k < a.segments.size(); ++k) {
    ExpectSameRange(a.segments[k].position_m, b.segments[k].position_m, "position_m");
    ExpectSameRange(a.segments[k].quaternion, b.segments[k].quaternion, "quaternion");
  }
  ExpectSameRange(a.joint_angle_rad, b.joint_angle_rad, "joint_angle_rad");
  ExpectSameRange(a.joint_rate_rad_s, b.joint_rate_rad_s, "joint_rate_rad_s");
  ExpectSameRange(a.com_m, b.com_m, "com_m");
  ExpectSameRange(a.com_velocity_m_s, b.com_velocity_m_s, "com_velocity_m_s");
  EXPECT_SAME(a.heading_rad, b.heading_rad);
  ExpectSameRange(a.trunk_dorsal_z, b.trunk_dorsal_z, "trunk_dorsal_z");
  EXPECT_SAME(a.lowest_body_z_m, b.lowest_body_z_m);
  ExpectSameRange(a.foot_force_N, b.foot_force_N, "foot_force_N");
  for (int f = 0; f < 4; ++f) ExpectSameRange(a.foot_position_m[f], b.foot_position_m[f], "foot_position_m");
  EXPECT_EQ(a.foot_down, b.foot_down);
  ExpectSameRange(a.activation, b.activation, "activation");
  EXPECT_SAME(a.muscle_work_J, b.muscle_work_J);
  EXPECT_SAME(a.kinetic_energy_J, b.kinetic_energy_J);
  ExpectSameRange(a.body_contact_force_N, b.body_contact_force_N, "body_contact_force_N");
  EXPECT_EQ(a.body_touching, b.body_touching);
  ExpectSameRange(a.immersion, b.immersion, "immersion");
  EXPECT_SAME(a.gait_period_s, b.gait_period_s);
  EXPECT_SAME(a.drive, b.drive);
  EXPECT_SAME(a.drive_threshold, b.drive_threshold);
}

void ExpectSameRecord(const TrialRecord& a, const TrialRecord& b) {
  EXPECT_EQ(a.config_text, b.config_text);
  EXPECT_EQ(a.config_hash, b.config_hash);
  EXPECT_EQ(a.controller_name, b.controller_name);
  EXPECT_EQ(a.controller_path, b.controller_path);
  EXPECT_EQ(a.controller_version, b.controller_version);
  EXPECT_EQ(a.library_version, b.library_version);
  EXPECT_EQ(a.model_summary, b.model_summary);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_SAME(a.foot_down_threshold_N, b.foot_down_threshold_N);
  EXPECT_SAME(a.control_step_s, b.control_step_s);
  EXPECT_SAME(a.telemetry_period_s, b.telemetry_period_s);
  EXPECT_EQ(a.segment_names, b.segment_names);
  EXPECT_EQ(a.joint_names, b.joint_names);
  EXPECT_EQ(a.muscle_names, b.muscle_names);
}

void ExpectStandardTrial(const salamander::LogContents& log, int n = kSamples, bool end = true) {
  EXPECT_TRUE(log.has_record);
  ExpectSameRecord(log.record, MakeRecord());
  ASSERT_EQ(log.samples.size(), static_cast<size_t>(n));
  ASSERT_EQ(log.controller_values.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    ExpectSameSample(log.samples[i], MakeSample(i));
    const auto names = ControllerNames();
    const auto values = ControllerValues(i);
    ASSERT_EQ(log.controller_values[i].size(), names.size());
    for (size_t k = 0; k < names.size(); ++k) {
      EXPECT_EQ(log.controller_values[i][k].first, names[k]);
      EXPECT_SAME(log.controller_values[i][k].second, values[k]);
    }
  }
  if (end) {
    EXPECT_EQ(log.end_status, "ok");
    EXPECT_EQ(log.end_diagnosis, "");
    EXPECT_SAME(log.end_time_s, n * 0.01);
    EXPECT_EQ(log.end_utime, n * kStepUs);
  } else {
    EXPECT_EQ(log.end_status, "");
  }
}

}  // namespace

TEST(Telemetry, LogRoundTripIsExact) {
  const fs::path path = OutFile();
  {
    TelemetryWriter w("", path.string(), "SAL_");
    WriteTrial(w);
    w.Close();
  }
  const auto log = ReadLog(path.string());
  ExpectStandardTrial(log);
  const std::map<std::string, size_t> counts = {
      {"SAL_TRIAL_RECORD", 1}, {"SAL_BODY_STATE", kSamples}, {"SAL_MUSCLE_ACTIVATION", kSamples},
      {"SAL_FOOT_CONTACT", kSamples}, {"SAL_SAMPLE_EXTRA", kSamples}, {"SAL_CONTROLLER_STATE", kSamples},
      {"SAL_TRIAL_END", 1}};
  EXPECT_EQ(log.channel_counts, counts);
}

TEST(Telemetry, LogWithoutSampleExtraReadsAsOneWrittenBefore02) {
  // A 0.1 log has no SAMPLE_EXTRA: make one by copying a log without those events.
  const fs::path whole = OutFile(".whole.lcmlog"), old = OutFile();
  {
    TelemetryWriter w("", whole.string(), "SAL_");
    WriteTrial(w);
  }
  {
    lcm::LogFile in(whole.string(), "r"), out(old.string(), "w");
    ASSERT_TRUE(in.good() && out.good());
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel == "SAL_SAMPLE_EXTRA") continue;
      lcm::LogEvent copy = *ev;
      ASSERT_EQ(out.writeEvent(&copy), 0);
    }
  }
  const auto log = ReadLog(old.string());
  EXPECT_EQ(log.channel_counts.count("SAL_SAMPLE_EXTRA"), 0u);
  ASSERT_EQ(log.samples.size(), static_cast<size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) {
    const Sample& s = log.samples[static_cast<size_t>(i)];
    EXPECT_TRUE(s.body_contact_force_N.empty() && s.body_touching.empty() && s.immersion.empty());
    EXPECT_EQ(s.gait_period_s, 0.0);
    // Everything else as written.
    Sample expected = MakeSample(i);
    expected.body_contact_force_N.clear();
    expected.body_touching.clear();
    expected.immersion.clear();
    expected.gait_period_s = expected.drive = expected.drive_threshold = 0;
    ExpectSameSample(s, expected);
  }
}

TEST(Telemetry, SpecialDoublesSurviveBitForBit) {
  Sample s = MakeSample(3);
  const double specials[] = {-0.0,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(),
                             std::nextafter(1.0, 2.0),
                             0.1 + 0.2};
  for (size_t k = 0; k < std::size(specials); ++k) s.joint_angle_rad[k] = specials[k];
  s.heading_rad = 1e-300;
  s.com_m = {-0.0, 6.02214076e23, -1.0 / 3.0};
  s.activation.clear();       // zero-length arrays
  s.trunk_dorsal_z.clear();
  const fs::path path = OutFile();
  {
    TelemetryWriter w("", path.string(), "SAL_");
    w.WriteSample(s, {}, {});
  }
  const auto log = ReadLog(path.string());
  ASSERT_EQ(log.samples.size(), 1u);
  ExpectSameSample(log.samples[0], s);
  EXPECT_TRUE(log.controller_values[0].empty());
  EXPECT_FALSE(log.has_record);
  EXPECT_EQ(log.end_status, "");
}

TEST(Telemetry, IdenticalWritesGiveBitIdenticalFiles) {
  const fs::path a = OutFile(".a.lcmlog"), b = OutFile(".b.lcmlog");
  for (const fs::path& p : {a, b}) {
    TelemetryWriter w("", p.string(), "SAL_");
    WriteTrial(w);
  }
  const std::string ba = Bytes(a), bb = Bytes(b);
  ASSERT_GT(ba.size(), 10000u);
  EXPECT_TRUE(ba == bb) << "logs differ: " << a << " " << b;

  // Event timestamps are the simulated µs.
  lcm::LogFile log(a.string(), "r");
  ASSERT_TRUE(log.good());
  int bodies = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel == "SAL_BODY_STATE") {
      EXPECT_EQ(ev->timestamp, bodies * kStepUs);
      ++bodies;
    }
  }
  EXPECT_EQ(bodies, kSamples);
}

// Note for sanitizer builds: GCC 12's -fsanitize=vptr reports a bad dynamic type, then faults,
// in the pointer-to-member call of LCM 1.3.1's subscription callbacks (lcm-cpp-impl.hpp), also
// without any salamander code; use -fno-sanitize=vptr. ASan and valgrind are clean.
struct MemqHandler {
  std::map<std::string, int> received;
  std::vector<salamander::body_state_t> bodies;
  std::vector<salamander::foot_contact_t> feet;
  template <class Msg>
  void Count(const lcm::ReceiveBuffer*, const std::string& channel, const Msg*) {
    ++received[channel];
  }
  void Body(const lcm::ReceiveBuffer*, const std::string& channel, const salamander::body_state_t* m) {
    ++received[channel];
    bodies.push_back(*m);
  }
  void Foot(const lcm::ReceiveBuffer*, const std::string& channel, const salamander::foot_contact_t* m) {
    ++received[channel];
    feet.push_back(*m);
  }
};

TEST(Telemetry, MemqPublishSubscribeRoundTrip) {
  TelemetryWriter w("memq://", "", "SAL_");
  ASSERT_NE(w.lcm_instance(), nullptr);
  MemqHandler handler;
  auto& received = handler.received;
  auto& bodies = handler.bodies;
  auto& feet = handler.feet;
  lcm::LCM& lc = *w.lcm_instance();
  lc.subscribe("SAL_TRIAL_RECORD", &MemqHandler::Count<salamander::trial_record_t>, &handler);
  lc.subscribe("SAL_BODY_STATE", &MemqHandler::Body, &handler);
  lc.subscribe("SAL_MUSCLE_ACTIVATION", &MemqHandler::Count<salamander::muscle_activation_t>,
               &handler);
  lc.subscribe("SAL_FOOT_CONTACT", &MemqHandler::Foot, &handler);
  lc.subscribe("SAL_CONTROLLER_STATE", &MemqHandler::Count<salamander::controller_state_t>,
               &handler);
  lc.subscribe("SAL_TRIAL_END", &MemqHandler::Count<salamander::trial_end_t>, &handler);

  constexpr int n = 5;
  WriteTrial(w, n);
  const int expected = 2 + 4 * n;
  int got = 0;
  while (got < expected && lc.handleTimeout(1000) > 0) {
    got = 0;
    for (const auto& kv : received) got += kv.second;
  }
  EXPECT_EQ(received["SAL_TRIAL_RECORD"], 1);
  EXPECT_EQ(received["SAL_BODY_STATE"], n);
  EXPECT_EQ(received["SAL_MUSCLE_ACTIVATION"], n);
  EXPECT_EQ(received["SAL_FOOT_CONTACT"], n);
  EXPECT_EQ(received["SAL_CONTROLLER_STATE"], n);
  EXPECT_EQ(received["SAL_TRIAL_END"], 1);
  ASSERT_EQ(bodies.size(), static_cast<size_t>(n));
  ASSERT_EQ(feet.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Sample s = MakeSample(i);
    const auto& b = bodies[i];
    EXPECT_EQ(b.utime, s.utime);
    EXPECT_SAME(b.time_s, s.time_s);
    ASSERT_EQ(b.num_segments, kSegments);
    ExpectSameRange(b.position_m[7], s.segments[7].position_m, "position_m");
    ExpectSameRange(b.quaternion[kSegments - 1], s.segments[kSegments - 1].quaternion, "quaternion");
    ExpectSameRange(b.joint_angle_rad, s.joint_angle_rad, "joint_angle_rad");
    ExpectSameRange(b.com_m, s.com_m, "com_m");
    EXPECT_SAME(b.kinetic_energy_J, s.kinetic_energy_J);
    for (int f = 0; f < 4; ++f) {
      EXPECT_EQ(feet[i].down[f] != 0, s.foot_down[f] != 0);
      EXPECT_SAME(feet[i].normal_force_N[f], s.foot_force_N[f]);
    }
  }
}

TEST(Telemetry, LcmFileProviderLogReadsBack) {
  // The file:// provider stands in for lcm-logger recording a live stream: wall-clock event
  // timestamps, same messages. ReadLog goes by the messages' utime.
  const fs::path path = OutFile();
  {
    TelemetryWriter w("file://" + path.string() + "?mode=w", "", "SAL_");
    WriteTrial(w);
  }
  ExpectStandardTrial(ReadLog(path.string()));
}

TEST(Telemetry, UrlAndLogTogether) {
  const fs::path path = OutFile();
  {
    TelemetryWriter w("memq://", path.string(), "SAL_");
    WriteTrial(w, 3);
  }
  ExpectStandardTrial(ReadLog(path.string()), 3);
}

TEST(Telemetry, MalformedUrlThrowsAtConstruction) {
  try {
    TelemetryWriter w("bogus://x", "", "SAL_");
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("bogus://x"), std::string::npos) << e.what();
  }
}

TEST(Telemetry, UnwritableLogPathThrowsAtConstruction) {
  try {
    TelemetryWriter w("", "/nonexistent/dir/x.log", "SAL_");
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.log"), std::string::npos) << e.what();
  }
  // Also when a valid URL comes with it.
  EXPECT_THROW(TelemetryWriter("memq://", "/nonexistent/dir/x.log", "SAL_"), TelemetryError);
}

TEST(Telemetry, LogWriteFailureThrowsNamingThePath) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  TelemetryWriter w("", "/dev/full", "SAL_");  // opens fine, every flush fails (ENOSPC)
  try {
    w.WriteRecord(MakeRecord(), 0);
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}  // the destructor swallows the failing final flush

TEST(Telemetry, ReadableAfterCloseAndCloseIsIdempotent) {
  const fs::path path = OutFile();
  TelemetryWriter w("", path.string(), "SAL_");
  WriteTrial(w);
  w.Close();
  EXPECT_TRUE(w.closed());
  EXPECT_NO_THROW(w.Close());
  ExpectStandardTrial(ReadLog(path.string()));
  EXPECT_THROW(w.WriteSample(MakeSample(0), {}, {}), TelemetryError);
  EXPECT_THROW(w.WriteEnd(0, 0, "ok", ""), TelemetryError);
}

TEST(Telemetry, ReadableAfterDestructionWithoutClose) {
  const fs::path path = OutFile();
  {
    TelemetryWriter w("", path.string(), "SAL_");
    WriteTrial(w, kSamples, /*end=*/false);
  }
  ExpectStandardTrial(ReadLog(path.string()), kSamples, /*end=*/false);
}

TEST(Telemetry, ReadableWhileWriterStillOpen) {
  // Every Write* call flushes: a crash (no destructor) loses nothing already written.
  const fs::path path = OutFile();
  TelemetryWriter w("", path.string(), "SAL_");
  WriteTrial(w, 7, /*end=*/false);
  ExpectStandardTrial(ReadLog(path.string()), 7, /*end=*/false);
  w.WriteEnd(7 * kStepUs, 7 * 0.01, "interrupted", "SIGINT");
  const auto log = ReadLog(path.string());
  EXPECT_EQ(log.end_status, "interrupted");
  EXPECT_EQ(log.end_diagnosis, "SIGINT");
}

TEST(Telemetry, TruncatedLogReadsUpToTheLastWholeEvent) {
  const fs::path path = OutFile();
  {
    TelemetryWriter w("", path.string(), "SAL_");
    WriteTrial(w, 10, /*end=*/false);
  }
  // Cut into the last event (CONTROLLER_STATE of sample 9), as a kill mid-write would.
  fs::resize_file(path, fs::file_size(path) - 20);
  const auto log = ReadLog(path.string());
  ASSERT_EQ(log.samples.size(), 10u);
  EXPECT_EQ(log.channel_counts.at("SAL_CONTROLLER_STATE"), 9u);
  EXPECT_TRUE(log.controller_values[9].empty());
  ExpectSameSample(log.samples[9], MakeSample(9));
}

TEST(Telemetry, ChannelPrefix) {
  const fs::path path = OutFile();
  {
    TelemetryWriter w("", path.string(), "ROBOT7_");
    EXPECT_EQ(w.prefix(), "ROBOT7_");
    WriteTrial(w, 4);
  }
  const auto other = ReadLog(path.string());  // default prefix: nothing of ours, all counted
  EXPECT_TRUE(other.samples.empty());
  EXPECT_FALSE(other.has_record);
  EXPECT_EQ(other.channel_counts.at("ROBOT7_BODY_STATE"), 4u);
  ExpectStandardTrial(ReadLog(path.string(), "ROBOT7_"), 4);
}

TEST(Telemetry, WriteSampleRejectsMismatchedControllerValues) {
  TelemetryWriter w("", "", "SAL_");
  EXPECT_THROW(w.WriteSample(MakeSample(0), {"a", "b"}, {1.0}), TelemetryError);
  Sample bad = MakeSample(0);
  bad.joint_rate_rad_s.pop_back();
  EXPECT_THROW(w.WriteSample(bad, {}, {}), TelemetryError);
}

TEST(Telemetry, ReadLogErrorsNameTheProblem) {
  try {
    ReadLog("/nonexistent/dir/missing.lcmlog");
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/missing.lcmlog"), std::string::npos);
  }

  // A foot_contact_t on the BODY_STATE channel.
  const fs::path path = OutFile();
  {
    lcm::LogFile log(path.string(), "w");
    ASSERT_TRUE(log.good());
    salamander::foot_contact_t f{};
    std::vector<uint8_t> buf(static_cast<size_t>(f.getEncodedSize()));
    f.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev{};
    ev.timestamp = 0;
    ev.channel = "SAL_BODY_STATE";
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    ASSERT_EQ(log.writeEvent(&ev), 0);
  }
  try {
    ReadLog(path.string());
    FAIL() << "no exception";
  } catch (const TelemetryError& e) {
    EXPECT_NE(std::string(e.what()).find("SAL_BODY_STATE"), std::string::npos) << e.what();
  }

  // Two trials in one log.
  const fs::path two = OutFile(".two.lcmlog");
  {
    TelemetryWriter w("", two.string(), "SAL_");
    WriteTrial(w, 2);
    WriteTrial(w, 2);
  }
  EXPECT_THROW(ReadLog(two.string()), TelemetryError);
}

// Writes the log that tests/python/test_log.py reads (ctest fixture
// telemetry_python_fixture_log sets SALAMANDER_TELEMETRY_FIXTURE_LOG). Also a plain test.
TEST(TelemetryPythonFixture, WriteLog) {
  const char* env = std::getenv("SALAMANDER_TELEMETRY_FIXTURE_LOG");
  const fs::path path = env && *env ? fs::path(env) : OutFile();
  fs::create_directories(path.parent_path());
  {
    TelemetryWriter w("", path.string(), "SAL_");
    WriteTrial(w);
  }
  ExpectStandardTrial(ReadLog(path.string()));
}
