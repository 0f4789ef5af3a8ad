// Logging never changes the trial (docs/telemetry.md, "Logging does not change the trial").
//
// The same trial is run with telemetry off, with telemetry on (an LCM log written directly plus
// publishing to a memq:// URL), and at two telemetry periods (5 ms and 10 ms). Everything that
// does not depend on how often samples are taken must be bit-identical:
//  * same period, logging off vs on: the whole TrialResult (status, sim time, integrator steps,
//    every sample bit for bit, the metrics JSON); and the log read back equals the samples;
//  * 5 ms vs 10 ms: status, diagnosis, sim time, integrator steps, the last sample bit for bit
//    (COM and everything else), distance and muscle work; and every 10 ms sample equals the 5 ms
//    sample of the same instant bit for bit.
// Trials: standing (tonic plugin), cpg-walking (cpg plugin, a moving body) and, when the config
// exists, walking (prescribed plugin), 0.5 s each. A diverging trial must diverge identically.
// The CLI test does the same through salamander-sim (its own TelemetryObserver, --log,
// --lcm-url memq://, --set telemetry.period_s) and compares the --summary-json files.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/metrics.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

namespace fs = std::filesystem;
using salamander::Sample;
using salamander::TrialResult;

namespace {

constexpr double kDuration = 0.5;

fs::path WorkDir() {
  fs::path d = fs::path(SALAMANDER_TEST_WORK_DIR);
  fs::create_directories(d);
  return d;
}

// Bitwise equality of doubles (NaN == NaN if the bits match; -0 != +0).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class C>
bool SameAll(const C& a, const C& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!Same(a[i], b[i])) return false;
  return true;
}

// Empty if identical, else the first field that differs.
std::string DiffSample(const Sample& a, const Sample& b) {
  if (a.utime != b.utime) return "utime";
  if (!Same(a.time_s, b.time_s)) return "time_s";
  if (a.segments.size() != b.segments.size()) return "segments.size";
  for (size_t i = 0; i < a.segments.size(); ++i) {
    if (!SameAll(a.segments[i].position_m, b.segments[i].position_m)) return "segments[" + std::to_string(i) + "].position_m";
    if (!SameAll(a.segments[i].quaternion, b.segments[i].quaternion)) return "segments[" + std::to_string(i) + "].quaternion";
  }
  if (!SameAll(a.joint_angle_rad, b.joint_angle_rad)) return "joint_angle_rad";
  if (!SameAll(a.joint_rate_rad_s, b.joint_rate_rad_s)) return "joint_rate_rad_s";
  if (!SameAll(a.com_m, b.com_m)) return "com_m";
  if (!SameAll(a.com_velocity_m_s, b.com_velocity_m_s)) return "com_velocity_m_s";
  if (!Same(a.heading_rad, b.heading_rad)) return "heading_rad";
  if (!SameAll(a.trunk_dorsal_z, b.trunk_dorsal_z)) return "trunk_dorsal_z";
  if (!Same(a.lowest_body_z_m, b.lowest_body_z_m)) return "lowest_body_z_m";
  if (!SameAll(a.foot_force_N, b.foot_force_N)) return "foot_force_N";
  for (size_t i = 0; i < 4; ++i)
    if (!SameAll(a.foot_position_m[i], b.foot_position_m[i])) return "foot_position_m";
  if (a.foot_down != b.foot_down) return "foot_down";
  if (!SameAll(a.activation, b.activation)) return "activation";
  if (!Same(a.muscle_work_J, b.muscle_work_J)) return "muscle_work_J";
  if (!Same(a.kinetic_energy_J, b.kinetic_energy_J)) return "kinetic_energy_J";
  return "";
}

std::string Hex(const std::array<double, 3>& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "(%a, %a, %a)", v[0], v[1], v[2]);
  return buf;
}

// The simulator's observer, written against the public API (tools/sim/sim_app.cpp does the same).
class WriterObserver : public salamander::TrialObserver {
 public:
  explicit WriterObserver(salamander::TelemetryWriter* w) : w_(w) {}
  void OnSample(const Sample& s, const std::vector<std::pair<std::string, double>>& tel) override {
    names_.clear();
    values_.clear();
    for (const auto& kv : tel) {
      names_.push_back(kv.first);
      values_.push_back(kv.second);
    }
    w_->WriteSample(s, names_, values_);
  }
  void OnEnd(const Sample& last, const std::string& status, const std::string& diag) override {
    w_->WriteEnd(last.utime, last.time_s, status, diag);
    w_->Close();
  }

 private:
  salamander::TelemetryWriter* w_;
  std::vector<std::string> names_;
  std::vector<double> values_;
};

struct TrialRun {
  TrialResult result;
  std::string log_path;  // empty: logging off
};

// Runs `config` for kDuration at the given telemetry period, with or without telemetry.
TrialRun RunOnce(const std::string& config, double period_s, bool logging, const std::string& tag) {
  const std::string path = salamander::FindConfigFile(config);
  char period[64];
  std::snprintf(period, sizeof period, "%.17g", period_s);
  char dur[64];
  std::snprintf(dur, sizeof dur, "%.17g", kDuration);
  salamander::TrialConfig cfg = salamander::LoadTrialConfig(
      path, {std::string("trial.duration_s=") + dur, std::string("telemetry.period_s=") + period});
  EXPECT_EQ(cfg.duration_s, kDuration);
  EXPECT_EQ(cfg.telemetry_period_s, period_s);
  const salamander::ModelParams model = salamander::LoadModelFile(salamander::FindConfigFile("model/salamander"));
  salamander::ControllerSetup setup;
  setup.muscle_names = salamander::MuscleNames();
  setup.joint_names = salamander::JointNames();
  setup.control_step_s = cfg.sim.control_step_s;
  setup.seed = cfg.sim.seed;
  salamander::PluginController controller(salamander::ResolveTrialPlugin(cfg),
                                          cfg.has_controller_section ? &cfg.controller_section : nullptr,
                                          setup);
  TrialRun run;
  std::unique_ptr<salamander::TelemetryWriter> writer;
  std::unique_ptr<WriterObserver> obs;
  salamander::TrialOptions opt;
  if (logging) {
    run.log_path = (WorkDir() / (config + "_" + tag + ".lcmlog")).string();
    // memq:// publishes for real (encode + dispatch) without leaving the process.
    writer = std::make_unique<salamander::TelemetryWriter>("memq://", run.log_path, cfg.channel_prefix);
    salamander::TrialRecord rec;
    rec.config_text = cfg.root.Dump();
    rec.config_hash = salamander::HashText(rec.config_text);
    rec.controller_name = controller.name();
    rec.controller_version = controller.version();
    rec.telemetry_period_s = cfg.telemetry_period_s;
    rec.control_step_s = cfg.sim.control_step_s;
    rec.segment_names = salamander::SegmentNames();
    rec.joint_names = salamander::JointNames();
    rec.muscle_names = salamander::MuscleNames();
    writer->WriteRecord(rec, 0);
    obs = std::make_unique<WriterObserver>(writer.get());
    opt.observers.push_back(obs.get());
  }
  run.result = salamander::RunTrial(cfg, model, controller, opt);
  return run;
}

std::string Json(const TrialResult& r) {
  salamander::Metrics m = r.has_metrics ? r.metrics : salamander::Metrics{};
  return salamander::MetricsToJson(m, r.sim_time_s, r.status, 0.0);  // real_time_factor is wall clock
}

void ExpectSameTrial(const TrialResult& a, const TrialResult& b, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.diagnosis, b.diagnosis);
  EXPECT_TRUE(Same(a.sim_time_s, b.sim_time_s)) << a.sim_time_s << " vs " << b.sim_time_s;
  EXPECT_EQ(a.integrator.steps, b.integrator.steps);
  ASSERT_FALSE(a.samples.empty());
  ASSERT_FALSE(b.samples.empty());
  EXPECT_EQ(DiffSample(a.samples.back(), b.samples.back()), "")
      << "last sample differs; COM " << Hex(a.samples.back().com_m) << " vs " << Hex(b.samples.back().com_m);
  EXPECT_EQ(a.has_metrics, b.has_metrics);
  if (a.has_metrics && b.has_metrics) {
    EXPECT_TRUE(Same(a.metrics.distance_m, b.metrics.distance_m));
    EXPECT_TRUE(Same(a.metrics.muscle_work_J, b.metrics.muscle_work_J));
    EXPECT_TRUE(Same(a.metrics.cost_of_transport, b.metrics.cost_of_transport));
  }
}

class LoggingInvariance : public ::testing::TestWithParam<std::string> {};

TEST_P(LoggingInvariance, OffOnAndPeriodsGiveTheSameTrial) {
  const std::string config = GetParam();
  try {
    salamander::FindConfigFile(config);
  } catch (const std::exception&) {
    GTEST_SKIP() << "config '" << config << "' not present";
  }
  const TrialRun off5 = RunOnce(config, 0.005, false, "off5");
  const TrialRun on5 = RunOnce(config, 0.005, true, "on5");
  const TrialRun off10 = RunOnce(config, 0.010, false, "off10");
  const TrialRun on10 = RunOnce(config, 0.010, true, "on10");
  std::printf("[ info ] %s: status %s, t %.17g s, %zu samples at 5 ms, %zu at 10 ms, last COM %s\n",
              config.c_str(), off5.result.status.c_str(), off5.result.sim_time_s, off5.result.samples.size(),
              off10.result.samples.size(), Hex(off5.result.samples.back().com_m).c_str());

  // Same period: logging off and on give the same trial, sample for sample.
  for (const auto* pair : {&off5, &off10}) {
    const TrialRun& off = *pair;
    const TrialRun& on = pair == &off5 ? on5 : on10;
    const std::string what = pair == &off5 ? "5 ms, off vs on" : "10 ms, off vs on";
    ExpectSameTrial(off.result, on.result, what);
    SCOPED_TRACE(what);
    ASSERT_EQ(off.result.samples.size(), on.result.samples.size());
    for (size_t i = 0; i < off.result.samples.size(); ++i)
      ASSERT_EQ(DiffSample(off.result.samples[i], on.result.samples[i]), "") << "sample " << i;
    EXPECT_EQ(Json(off.result), Json(on.result));
    // The log holds those very samples, and the trial's end.
    const salamander::LogContents log = salamander::ReadLog(on.log_path);
    ASSERT_EQ(log.samples.size(), on.result.samples.size());
    for (size_t i = 0; i < log.samples.size(); ++i)
      ASSERT_EQ(DiffSample(log.samples[i], on.result.samples[i]), "") << "log sample " << i;
    EXPECT_EQ(log.end_status, on.result.status);
    EXPECT_TRUE(Same(log.end_time_s, on.result.sim_time_s));
  }

  // 5 ms vs 10 ms: the same trial; the 10 ms samples are the 5 ms samples of the same instants.
  ExpectSameTrial(off5.result, off10.result, "off: 5 ms vs 10 ms");
  ExpectSameTrial(on5.result, on10.result, "on: 5 ms vs 10 ms");
  ExpectSameTrial(off5.result, on10.result, "off 5 ms vs on 10 ms");
  std::map<int64_t, const Sample*> by_time;
  for (const auto& s : off5.result.samples) by_time[s.utime] = &s;
  size_t matched = 0;
  for (const auto& s : off10.result.samples) {
    auto it = by_time.find(s.utime);
    ASSERT_NE(it, by_time.end()) << "10 ms sample at " << s.utime << " us has no 5 ms twin";
    ASSERT_EQ(DiffSample(*it->second, s), "") << "at " << s.utime << " us";
    ++matched;
  }
  EXPECT_GE(matched, off10.result.samples.size());
  EXPECT_GT(off5.result.samples.size(), off10.result.samples.size());
}

INSTANTIATE_TEST_SUITE_P(Trials, LoggingInvariance, ::testing::Values("standing", "cpg-walking", "walking"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (auto& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// ---- Through the command line ---------------------------------------------------------------

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The summary JSON without its wall-clock line.
std::string WithoutWallClock(const std::string& json) {
  std::istringstream in(json);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"real_time_factor\"") == std::string::npos) out += line + "\n";
  return out;
}

std::string JsonLine(const std::string& json, const std::string& key) {
  std::istringstream in(json);
  for (std::string line; std::getline(in, line);)
    if (line.find("\"" + key + "\"") != std::string::npos) return line;
  return "<no " + key + ">";
}

int Sim(const std::string& args) {
  const std::string cmd = std::string("'") + SALAMANDER_SIM_EXE + "' --quiet " + args;
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(LoggingInvarianceCli, SummaryIsTheSameWithAndWithoutTelemetry) {
  const fs::path d = WorkDir();
  const std::string base = "--config standing --duration 0.5 ";
  struct Case {
    std::string name, extra;
  };
  const std::vector<Case> cases = {
      {"off", ""},
      {"log", "--log '" + (d / "cli_log.lcmlog").string() + "'"},
      {"log_memq", "--log '" + (d / "cli_log_memq.lcmlog").string() + "' --lcm-url memq://"},
      {"memq", "--lcm-url memq://"},
      {"log_10ms", "--log '" + (d / "cli_log_10ms.lcmlog").string() + "' --set telemetry.period_s=0.01"},
      {"off_10ms", "--set telemetry.period_s=0.01"},
  };
  std::map<std::string, std::string> json;
  for (const auto& c : cases) {
    const fs::path j = d / ("cli_" + c.name + ".json");
    fs::remove(j);
    ASSERT_EQ(Sim(base + c.extra + " --summary-json '" + j.string() + "'"), 0) << c.name;
    json[c.name] = ReadFile(j);
    ASSERT_NE(json[c.name], "") << c.name;
  }
  // Same period: the whole summary (but the wall-clock real-time factor).
  for (const char* n : {"log", "log_memq", "memq"})
    EXPECT_EQ(WithoutWallClock(json["off"]), WithoutWallClock(json[n])) << n;
  EXPECT_EQ(WithoutWallClock(json["off_10ms"]), WithoutWallClock(json["log_10ms"]));
  // Across periods: what does not depend on the sampling.
  for (const char* k : {"status", "sim_time_s", "distance_m", "muscle_work_J", "cost_of_transport"})
    EXPECT_EQ(JsonLine(json["off"], k), JsonLine(json["off_10ms"], k)) << k;
  // The last logged sample, bit for bit, at both periods.
  const auto l5 = salamander::ReadLog((d / "cli_log.lcmlog").string());
  const auto l5m = salamander::ReadLog((d / "cli_log_memq.lcmlog").string());
  const auto l10 = salamander::ReadLog((d / "cli_log_10ms.lcmlog").string());
  ASSERT_FALSE(l5.samples.empty());
  ASSERT_FALSE(l10.samples.empty());
  EXPECT_EQ(DiffSample(l5.samples.back(), l10.samples.back()), "")
      << "COM " << Hex(l5.samples.back().com_m) << " vs " << Hex(l10.samples.back().com_m);
  ASSERT_EQ(l5.samples.size(), l5m.samples.size());
  for (size_t i = 0; i < l5.samples.size(); ++i) ASSERT_EQ(DiffSample(l5.samples[i], l5m.samples[i]), "") << i;
  std::printf("[ info ] CLI standing: %zu samples at 5 ms, %zu at 10 ms; last COM %s; %s\n", l5.samples.size(),
              l10.samples.size(), Hex(l5.samples.back().com_m).c_str(), JsonLine(json["off"], "distance_m").c_str());
}

}  // namespace
