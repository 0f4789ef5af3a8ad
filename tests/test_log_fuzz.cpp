// Corrupt-log fuzzer, in process: CheckLogFraming + ReadLog on random truncations and byte flips
// of a real log (a 0.2 s standing trial written by salamander-sim, ctest fixture
// log_fuzz_fixture_log), with a fixed seed. Every case must end in a verdict (ok, cut short or
// corrupt) and a read or a TelemetryError naming the file: no crash, no other exception, and no
// case longer than the time limit (a watchdog thread stops the run and names the case).
//
// Environment: SALAMANDER_LOG_FUZZ_LOG (the real log; required), SALAMANDER_LOG_FUZZ_CASES
// (default 10000), SALAMANDER_LOG_FUZZ_SEED (default 20261217), SALAMANDER_LOG_FUZZ_LIMIT_S
// (per case, default 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "salamander/log_framing.hpp"
#include "salamander/telemetry.hpp"

namespace fs = std::filesystem;
using salamander::CheckLogFraming;
using salamander::LogFraming;
using salamander::LogVerdict;

namespace {

using Clock = std::chrono::steady_clock;

std::string Env(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

uint32_t Be32(const std::string& b, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
  return v;
}

// Start offsets of the events of a well-formed log, plus the file size at the end.
std::vector<size_t> EventStarts(const std::string& b) {
  std::vector<size_t> starts;
  for (size_t pos = 0; pos < b.size(); pos += 28 + Be32(b, pos + 20) + Be32(b, pos + 24)) {
    starts.push_back(pos);
  }
  starts.push_back(b.size());
  return starts;
}

// Removes the file first: ext4 flushes a file truncated to 0 and rewritten on close (its
// auto_da_alloc heuristic), which made each rewrite cost milliseconds.
void Write(const fs::path& p, const std::string& bytes) {
  fs::remove(p);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// The case being run, for the watchdog.
std::atomic<int64_t> g_case{-1};
std::atomic<int64_t> g_case_start_ns{0};
std::atomic<bool> g_done{false};

TEST(LogFuzz, TruncationsAndByteFlipsOfARealLog) {
  const std::string source = Env("SALAMANDER_LOG_FUZZ_LOG", "");
  ASSERT_FALSE(source.empty()) << "set SALAMANDER_LOG_FUZZ_LOG to a real log (ctest does)";
  std::ifstream in(source, std::ios::binary);
  ASSERT_TRUE(in.good()) << "cannot read " << source;
  const std::string log{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  {
    const LogFraming f = CheckLogFraming(source);
    ASSERT_EQ(f.verdict, LogVerdict::kOk) << f.message;
    ASSERT_GT(f.complete_events, 100) << "expected a real trial's log: " << f.message;
  }
  const std::vector<size_t> starts = EventStarts(log);
  const int64_t cases = std::stoll(Env("SALAMANDER_LOG_FUZZ_CASES", "10000"));
  const uint64_t seed = std::stoull(Env("SALAMANDER_LOG_FUZZ_SEED", "20261217"));
  const double limit_s = std::stod(Env("SALAMANDER_LOG_FUZZ_LIMIT_S", "5"));
  const fs::path dir = fs::path(SALAMANDER_BINARY_DIR) / "tests" / "log_fuzz_out";
  fs::create_directories(dir);
  const fs::path path = dir / "case.lcmlog";

  std::thread watchdog([&] {
    while (!g_done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const int64_t c = g_case;
      const int64_t t0 = g_case_start_ns;
      const double s = 1e-9 * static_cast<double>(Clock::now().time_since_epoch().count() - t0);
      if (c >= 0 && s > limit_s) {
        std::fprintf(stderr,
                     "log fuzz: case %lld (seed %llu) still running after %.1f s (limit %.1f s): "
                     "a hang; its input is %s\n",
                     static_cast<long long>(c), static_cast<unsigned long long>(seed), s, limit_s,
                     path.c_str());
        std::fflush(stderr);
        std::_Exit(3);
      }
    }
  });

  std::mt19937_64 rng(seed);
  auto uniform = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  std::map<std::string, int64_t> tally;
  double slowest_s = 0;
  int64_t failures = 0;
  for (int64_t i = 0; i < cases && failures < 10; ++i) {
    std::string b = log;
    std::string kind;
    const size_t k = uniform(5);
    bool truncation_only = false;
    if (k == 0) {  // a kill: cut anywhere
      b.resize(uniform(log.size()));
      kind = "truncation";
      truncation_only = true;
    } else if (k == 1) {  // 1-4 bytes anywhere set to random values
      const size_t n = 1 + uniform(4);
      for (size_t j = 0; j < n; ++j) b[uniform(b.size())] = static_cast<char>(uniform(256));
      kind = "bytes";
    } else if (k == 2) {  // one byte of an event header
      const size_t e = uniform(starts.size() - 1);
      b[starts[e] + uniform(28)] = static_cast<char>(uniform(256));
      kind = "header byte";
    } else if (k == 3) {  // one bit among the first 64 payload bytes (fingerprints and counts)
      const size_t e = uniform(starts.size() - 1);
      const size_t at = starts[e] + 28 + uniform(64);
      if (at < b.size()) b[at] = static_cast<char>(b[at] ^ (1 << uniform(8)));
      kind = "payload bit";
    } else {  // a header byte, then a cut
      const size_t e = uniform(starts.size() - 1);
      b[starts[e] + uniform(28)] = static_cast<char>(uniform(256));
      b.resize(uniform(b.size()));
      kind = "header byte + truncation";
    }
    Write(path, b);
    g_case_start_ns = Clock::now().time_since_epoch().count();
    g_case = i;
    const auto t0 = Clock::now();
    std::string outcome, problem;
    try {
      const LogFraming f = CheckLogFraming(path.string());
      outcome = salamander::LogVerdictName(f.verdict);
      if (truncation_only) {
        // The verdict is known: whole events up to the cut, then cut short unless on a boundary.
        size_t whole = 0;
        while (whole + 1 < starts.size() && starts[whole + 1] <= b.size()) ++whole;
        const bool boundary = starts[whole] == b.size();
        if (f.complete_events != static_cast<int64_t>(whole) ||
            f.verdict != (boundary ? LogVerdict::kOk : LogVerdict::kCutShort)) {
          problem = "truncation to " + std::to_string(b.size()) + " bytes: " + f.message;
        }
      }
      try {
        const salamander::LogContents c = salamander::ReadLog(path.string());
        if (f.verdict == LogVerdict::kCorrupt) problem = "ReadLog read a corrupt log: " + f.message;
        if (c.framing.message != f.message) problem = "ReadLog's framing differs: " + c.framing.message;
        size_t events = 0;
        for (const auto& kv : c.channel_counts) events += kv.second;
        if (static_cast<int64_t>(events) != f.complete_events) {
          problem = "ReadLog read " + std::to_string(events) + " events; framing: " + f.message;
        }
      } catch (const salamander::TelemetryError& e) {
        const std::string what = e.what();
        if (what.find(path.string()) == std::string::npos) problem = "error without the file: " + what;
        if (f.verdict == LogVerdict::kCorrupt) {
          if (what != "telemetry: " + f.message) problem = "error is not the framing message: " + what;
        } else {
          outcome += ", read error";  // e.g. a message that does not decode
          if (truncation_only) problem = "a truncated log did not read: " + what;
        }
      }
    } catch (const std::exception& e) {
      problem = std::string("unexpected exception: ") + e.what();
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    g_case = -1;
    slowest_s = std::max(slowest_s, s);
    ++tally[outcome];
    if (!problem.empty()) {
      ++failures;
      const fs::path keep = dir / ("failing-case-" + std::to_string(i) + ".lcmlog");
      Write(keep, b);
      ADD_FAILURE() << "case " << i << " (" << kind << "): " << problem << " [input kept: " << keep
                    << "]";
    }
  }
  g_done = true;
  watchdog.join();
  std::printf("log fuzz: %lld cases, seed %llu, slowest %.4f s (limit %.1f s)\n",
              static_cast<long long>(cases), static_cast<unsigned long long>(seed), slowest_s,
              limit_s);
  for (const auto& [outcome, n] : tally) std::printf("  %-24s %lld\n", outcome.c_str(), static_cast<long long>(n));
  // Not vacuous: every verdict occurred.
  EXPECT_GT(tally["ok"] + tally["ok, read error"], 0);
  EXPECT_GT(tally["cut_short"], 0);
  EXPECT_GT(tally["corrupt"], 0);
}

}  // namespace
