// Unit tests of the trial metrics (salamander/metrics.hpp) on synthetic trajectories whose
// answers are known in closed form.
#include "salamander/metrics.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using salamander::ComputeMetrics;
using salamander::Metrics;
using salamander::MetricsOptions;
using salamander::MetricsToJson;
using salamander::Sample;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// A trial of n_samples samples at spacing dt; fill() sets what the test needs on top of an
// upright, above-ground animal standing at the origin.
std::vector<Sample> MakeTrial(double dt, int n_samples,
                              const std::function<void(Sample&, int, double)>& fill) {
  std::vector<Sample> out(static_cast<size_t>(n_samples));
  for (int i = 0; i < n_samples; ++i) {
    Sample& s = out[static_cast<size_t>(i)];
    s.time_s = i * dt;
    s.utime = static_cast<int64_t>(std::llround(s.time_s * 1e6));
    s.trunk_dorsal_z.assign(5, 1.0);
    s.lowest_body_z_m = 0.002;
    fill(s, i, s.time_s);
  }
  return out;
}

// Foot pattern on the sample grid: foot k is down when ((i - offset[k]) mod period) < down[k].
struct FootPattern {
  int period;  // samples per cycle
  std::array<int, 4> down;
  std::array<int, 4> offset;
  void Apply(Sample& s, int i) const {
    for (int k = 0; k < 4; ++k) {
      const int ph = ((i - offset[k]) % period + period) % period;
      s.foot_down[k] = ph < down[k] ? 1 : 0;
      s.foot_force_N[k] = s.foot_down[k] ? 0.1 : 0.0;
    }
  }
};

// 1 ms samples, T = 0.5 s, 5 s, x = v t with a lateral sway of one cycle period, the foot
// pattern below (duty 0.75, 0.75, 0.6, 0.6; lf/rh and rf/lh in phase pairs half a cycle apart)
// and muscle work growing linearly to 0.02 J.
constexpr double kWalkDt = 1e-3;
constexpr int kWalkSamples = 5001;  // t = 0 .. 5 s
constexpr double kWalkT = 0.5;
constexpr double kWalkV = 0.05;
constexpr double kWalkWork = 0.02;
const FootPattern kWalkFeet{500, {375, 375, 300, 300}, {0, 250, 250, 0}};

std::vector<Sample> MakeWalk(double v = kWalkV, int n_samples = kWalkSamples,
                             const FootPattern& feet = kWalkFeet) {
  const double t_end = (n_samples - 1) * kWalkDt;
  return MakeTrial(kWalkDt, n_samples, [&](Sample& s, int i, double t) {
    s.com_m = {v * t, 0.003 * std::sin(2 * kPi * t / kWalkT), 0.01};
    s.heading_rad = 0;
    s.muscle_work_J = kWalkWork * t / t_end;
    feet.Apply(s, i);
  });
}

MetricsOptions WalkOptions() {
  MetricsOptions o;
  o.cycle_period_s = kWalkT;
  return o;
}

// A circle of radius v/omega, starting at the origin along +x, turning left (omega > 0) or
// right (omega < 0), 10 ms samples, 5 s.
std::vector<Sample> MakeCircle(double omega, double v = 0.05, double duration = 5.0) {
  const double dt = 0.01;
  const int n = static_cast<int>(std::lround(duration / dt)) + 1;
  const double r = v / std::abs(omega);
  const double side = omega > 0 ? 1.0 : -1.0;
  return MakeTrial(dt, n, [&](Sample& s, int, double t) {
    const double th = std::abs(omega) * t;
    s.com_m = {r * std::sin(th), side * r * (1 - std::cos(th)), 0.01};
    s.heading_rad = omega * t;
    s.foot_down = {1, 1, 1, 1};
  });
}

// --- a tiny strict JSON parser, enough to check MetricsToJson's output -----------------------
class JsonChecker {
 public:
  explicit JsonChecker(const std::string& s) : s_(s) {}
  // True if the whole text is one JSON object; fills the top-level keys in order.
  bool Parse(std::vector<std::string>& top_keys) {
    Ws();
    if (!Object(&top_keys)) return false;
    Ws();
    return p_ == s_.size();
  }

 private:
  void Ws() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
  }
  bool Lit(const char* w) {
    const std::string word(w);
    if (s_.compare(p_, word.size(), word) != 0) return false;
    p_ += word.size();
    return true;
  }
  bool String(std::string* out) {
    if (p_ >= s_.size() || s_[p_] != '"') return false;
    ++p_;
    std::string v;
    while (p_ < s_.size() && s_[p_] != '"') {
      const unsigned char c = static_cast<unsigned char>(s_[p_]);
      if (c < 0x20) return false;
      if (c == '\\') {
        ++p_;
        if (p_ >= s_.size()) return false;
        const char e = s_[p_];
        if (e == 'u') {
          for (int k = 1; k <= 4; ++k) {
            if (p_ + k >= s_.size() || !std::isxdigit(static_cast<unsigned char>(s_[p_ + k])))
              return false;
          }
          p_ += 4;
        } else if (std::string("\"\\/bfnrt").find(e) == std::string::npos) {
          return false;
        }
        v += '?';
      } else {
        v += static_cast<char>(c);
      }
      ++p_;
    }
    if (p_ >= s_.size()) return false;
    ++p_;
    if (out) *out = v;
    return true;
  }
  bool Number() {
    const size_t start = p_;
    if (p_ < s_.size() && s_[p_] == '-') ++p_;
    if (p_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[p_]))) return false;
    if (s_[p_] == '0') {
      ++p_;
    } else {
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    if (p_ < s_.size() && s_[p_] == '.') {
      ++p_;
      if (p_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[p_]))) return false;
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    if (p_ < s_.size() && (s_[p_] == 'e' || s_[p_] == 'E')) {
      ++p_;
      if (p_ < s_.size() && (s_[p_] == '+' || s_[p_] == '-')) ++p_;
      if (p_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[p_]))) return false;
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    return p_ > start;
  }
  bool Value() {
    Ws();
    if (p_ >= s_.size()) return false;
    const char c = s_[p_];
    if (c == '{') return Object(nullptr);
    if (c == '[') return Array();
    if (c == '"') return String(nullptr);
    if (c == 't') return Lit("true");
    if (c == 'f') return Lit("false");
    if (c == 'n') return Lit("null");
    return Number();
  }
  bool Array() {
    ++p_;  // '['
    return Items(']', [this] { return Value(); });
  }
  bool Object(std::vector<std::string>* keys) {
    if (p_ >= s_.size() || s_[p_] != '{') return false;
    ++p_;
    return Items('}', [this, keys] {
      Ws();
      std::string key;
      if (!String(&key)) return false;
      if (keys) keys->push_back(key);
      Ws();
      if (p_ >= s_.size() || s_[p_] != ':') return false;
      ++p_;
      return Value();
    });
  }
  // The rest of an array or object after its opening bracket: items separated by ',' up to
  // `close`, or none.
  template <class Item>
  bool Items(char close, Item item) {
    Ws();
    if (p_ < s_.size() && s_[p_] == close) {
      ++p_;
      return true;
    }
    while (true) {
      if (!item()) return false;
      Ws();
      if (p_ >= s_.size()) return false;
      if (s_[p_] == ',') {
        ++p_;
        continue;
      }
      if (s_[p_] == close) {
        ++p_;
        return true;
      }
      return false;
    }
  }
  const std::string& s_;
  size_t p_ = 0;
};

// The text after "key": in a JSON string (up to the next ',' or newline).
std::string JsonField(const std::string& json, const std::string& key) {
  const std::string pat = "\"" + key + "\": ";
  const size_t at = json.find(pat);
  if (at == std::string::npos) return "<missing>";
  const size_t from = at + pat.size();
  const size_t to = json.find_first_of(",\n", from);
  return json.substr(from, to - from);
}

// --- (1) straight walk -------------------------------------------------------------------

TEST(Metrics, StraightWalkGaitSpeedDistance) {
  const Metrics m = ComputeMetrics(MakeWalk(), WalkOptions());
  EXPECT_DOUBLE_EQ(m.window_start_s, 1.0);
  EXPECT_DOUBLE_EQ(m.window_end_s, 5.0);
  EXPECT_EQ(m.num_cycles, 8);
  ASSERT_TRUE(m.has_gait);

  const std::array<double, 4> duty = {0.75, 0.75, 0.6, 0.6};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m.duty_factor[k], duty[k], 1e-12) << "limb " << k;

  // Phase intervals: [0,.1) 4 feet, [.1,.25) 3, [.25,.5) 2, [.5,.6) 4, [.6,.75) 3, [.75,1) 2.
  const std::array<double, 5> support = {0.0, 0.0, 0.5, 0.3, 0.2};
  double sum = 0;
  for (int n = 0; n <= 4; ++n) {
    EXPECT_NEAR(m.support_fraction[n], support[n], 1e-12) << n << " feet down";
    sum += m.support_fraction[n];
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);

  const std::array<double, 4> stance = {0.375, 0.375, 0.3, 0.3};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(m.stance_s[k], stance[k], 1e-9) << "limb " << k;
    EXPECT_NEAR(m.swing_s[k], kWalkT - stance[k], 1e-9) << "limb " << k;
  }

  EXPECT_NEAR(m.speed_m_s, kWalkV, 1e-9);
  EXPECT_NEAR(m.speed_bl_s, kWalkV / 0.216, 1e-8);
  EXPECT_NEAR(m.distance_m, kWalkV * 5.0, 1e-9);
  EXPECT_NEAR(m.heading_change_deg, 0.0, 1e-6);
  EXPECT_TRUE(m.forward);
  EXPECT_TRUE(m.upright);
  EXPECT_NEAR(m.muscle_work_J, kWalkWork, 1e-15);
}

TEST(Metrics, ThreeFeetAlwaysDownAndTrot) {
  // Each foot up during its own quarter cycle -> exactly three feet down at every sample.
  const FootPattern walk{500, {375, 375, 375, 375}, {0, 250, 125, 375}};
  Metrics m = ComputeMetrics(MakeWalk(kWalkV, kWalkSamples, walk), WalkOptions());
  EXPECT_NEAR(m.support_fraction[3], 1.0, 1e-12);
  EXPECT_NEAR(m.support_fraction[0] + m.support_fraction[1] + m.support_fraction[2] +
                  m.support_fraction[4],
              0.0, 1e-12);
  // Trot, duty 0.75: both pairs down half of the time, one pair the other half.
  const FootPattern trot{500, {375, 375, 375, 375}, {0, 250, 250, 0}};
  m = ComputeMetrics(MakeWalk(kWalkV, kWalkSamples, trot), WalkOptions());
  EXPECT_NEAR(m.support_fraction[2], 0.5, 1e-12);
  EXPECT_NEAR(m.support_fraction[4], 0.5, 1e-12);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m.duty_factor[k], 0.75, 1e-12);
}

TEST(Metrics, FootAlwaysDownHasNoStanceDuration) {
  const FootPattern feet{500, {500, 0, 250, 250}, {0, 0, 0, 250}};
  const Metrics m = ComputeMetrics(MakeWalk(kWalkV, kWalkSamples, feet), WalkOptions());
  EXPECT_DOUBLE_EQ(m.duty_factor[0], 1.0);
  EXPECT_DOUBLE_EQ(m.duty_factor[1], 0.0);
  EXPECT_TRUE(std::isnan(m.stance_s[0]));  // one run touching both window edges
  EXPECT_TRUE(std::isnan(m.swing_s[0]));
  EXPECT_TRUE(std::isnan(m.stance_s[1]));
  EXPECT_TRUE(std::isnan(m.swing_s[1]));
  EXPECT_NEAR(m.stance_s[2], 0.25, 1e-9);
  EXPECT_NEAR(m.swing_s[3], 0.25, 1e-9);
  // Each missing mean says why, per limb; the limbs that have one have no reason.
  EXPECT_EQ(m.undefined.at("stance_s.lf"), "lf was down throughout the window 1.00–5.00 s: no complete stance phase");
  EXPECT_EQ(m.undefined.at("swing_s.rf"), "rf was up throughout the window 1.00–5.00 s: no complete swing phase");
  EXPECT_EQ(m.undefined.count("stance_s.lh"), 0u);
  EXPECT_EQ(m.undefined.count("duty_factor"), 0u);
}

// Every complete stance and swing phase, from a foot-down sequence with known run lengths.
// dt = 1/64 s (times and their differences are exact doubles), T = 0.5 s, t = 0..4 s, so the
// window is [1, 4) s = samples 64..255.
//   lf: runs of (down 10, up 6, down 12, up 4) samples, repeated from sample 0 (32 = one cycle).
//       The down run [64, 74) holds the first window sample and the up run [252, 256) the last:
//       both are excluded. Left: stance [80,92) then, per cycle p = 96, 128, ..., 224,
//       [p, p+10) and [p+16, p+28); swing [74,80), [92,96), then [p+10,p+16), [p+28,p+32)
//       for every p but the last cycle's up run.
//   rf: always down, rh: always up (one run each: no complete phase).
//   lh: down 20, up 12, from sample 5: stance [69+32j, 89+32j) for j = 0..5, swing
//       [89+32j, 101+32j) for j = 0..4 (the up run from 249 holds the last window sample).
TEST(Metrics, PerPhaseStanceAndSwingDurations) {
  constexpr double dt = 1.0 / 64;
  const std::array<std::pair<int, int>, 4> lf_runs = {{{1, 10}, {0, 6}, {1, 12}, {0, 4}}};
  const auto lf_down = [&](int i) {
    int ph = i % 32;
    for (const auto& [down, n] : lf_runs) {
      if (ph < n) return down;
      ph -= n;
    }
    return 0;
  };
  const std::vector<Sample> s = MakeTrial(dt, 257, [&](Sample& x, int i, double t) {
    x.com_m = {0.05 * t, 0, 0.01};
    x.foot_down = {static_cast<uint8_t>(lf_down(i)), 1,
                   static_cast<uint8_t>((((i - 5) % 32) + 32) % 32 < 20 ? 1 : 0), 0};
  });
  const Metrics m = ComputeMetrics(s, WalkOptions());
  ASSERT_DOUBLE_EQ(m.window_start_s, 1.0);
  ASSERT_DOUBLE_EQ(m.window_end_s, 4.0);

  std::vector<double> stance = {12 * dt}, stance_at = {80 * dt};
  std::vector<double> swing = {6 * dt, 4 * dt}, swing_at = {74 * dt, 92 * dt};
  for (int p = 96; p <= 224; p += 32) {
    stance.insert(stance.end(), {10 * dt, 12 * dt});
    stance_at.insert(stance_at.end(), {p * dt, (p + 16) * dt});
    swing.push_back(6 * dt);
    swing_at.push_back((p + 10) * dt);
    if (p < 224) {
      swing.push_back(4 * dt);
      swing_at.push_back((p + 28) * dt);
    }
  }
  ASSERT_EQ(stance.size(), 11u);
  ASSERT_EQ(swing.size(), 11u);
  EXPECT_EQ(m.stance_durations_s[0], stance);  // exact: dt is a power of two
  EXPECT_EQ(m.stance_starts_s[0], stance_at);
  EXPECT_EQ(m.swing_durations_s[0], swing);
  EXPECT_EQ(m.swing_starts_s[0], swing_at);
  EXPECT_DOUBLE_EQ(m.stance_s[0], (12 + 5 * 22) * dt / 11);
  EXPECT_DOUBLE_EQ(m.swing_s[0], (6 + 4 + 4 * 10 + 6) * dt / 11);

  for (int k : {1, 3}) {  // a foot that never changes has no complete phase
    EXPECT_TRUE(m.stance_durations_s[k].empty()) << k;
    EXPECT_TRUE(m.swing_durations_s[k].empty()) << k;
    EXPECT_TRUE(std::isnan(m.stance_s[k])) << k;
  }

  EXPECT_EQ(m.stance_durations_s[2], std::vector<double>(6, 20 * dt));
  EXPECT_EQ(m.swing_durations_s[2], std::vector<double>(5, 12 * dt));
  for (size_t j = 0; j < 6; ++j) EXPECT_EQ(m.stance_starts_s[2][j], (69 + 32.0 * j) * dt) << j;
  for (size_t j = 0; j < 5; ++j) EXPECT_EQ(m.swing_starts_s[2][j], (89 + 32.0 * j) * dt) << j;
  EXPECT_EQ(m.stance_s[2], 20 * dt);
  EXPECT_EQ(m.swing_s[2], 12 * dt);

  // The JSON lists them, in time order, at full precision; a foot with none gives [].
  const std::string json = MetricsToJson(m, 4.0, "ok", 1.0);
  std::vector<std::string> keys;
  ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
  EXPECT_NE(json.find("\"stance_durations_s\": {\"lf\": [0.1875, 0.15625, 0.1875, "),
            std::string::npos) << json;
  EXPECT_NE(json.find("\"swing_durations_s\": {\"lf\": [0.09375, 0.0625, 0.09375, "),
            std::string::npos) << json;
  EXPECT_NE(json.find("\"stance_starts_s\": {\"lf\": [1.25, 1.5, 1.75, 2, "), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"rf\": [], \"lh\": [0.3125, 0.3125, 0.3125, 0.3125, 0.3125, 0.3125], "
                      "\"rh\": []}"),
            std::string::npos)
      << json;
}

TEST(Metrics, ForwardNeedsATenthBodyLengthPerSecond) {
  EXPECT_FALSE(ComputeMetrics(MakeWalk(-kWalkV), WalkOptions()).forward);  // backwards
  EXPECT_FALSE(ComputeMetrics(MakeWalk(0.02), WalkOptions()).forward);     // < 0.0216 m/s
  EXPECT_TRUE(ComputeMetrics(MakeWalk(0.022), WalkOptions()).forward);     // > 0.0216 m/s
  const Metrics back = ComputeMetrics(MakeWalk(-kWalkV), WalkOptions());
  EXPECT_NEAR(back.speed_m_s, kWalkV, 1e-9);  // speed is unsigned
  EXPECT_NEAR(std::abs(back.heading_change_deg), 180.0, 1e-6);
}

// --- (2) turning -------------------------------------------------------------------------

TEST(Metrics, LeftTurnIsPositiveAndUnwrapped) {
  // The chord of a cycle [a, b] points at omega (a + b) / 2; last cycle [4.5, 5].
  const Metrics m = ComputeMetrics(MakeCircle(1.0), WalkOptions());
  EXPECT_NEAR(m.heading_change_deg, 4.75 * kDeg, 1e-6);
  EXPECT_GT(m.heading_change_deg, 180.0);  // 272 deg, not -88
}

TEST(Metrics, EarlyJitterDoesNotChangeTheBranch) {
  // Two seconds of tiny displacements in scattered directions (a rhythm growing in), then a
  // straight walk at -13 deg with the body pointing that way: -13, not +347.
  const double dir = -13 * kPi / 180;
  const std::vector<Sample> s = MakeTrial(1e-3, 5001, [&](Sample& x, int, double t) {
    if (t < 2.0) {
      const double a = 2.6 * std::floor(t / 0.5);  // a new direction every cycle
      x.com_m = {1e-4 * std::cos(a) * (t - 0.5 * std::floor(t / 0.5)),
                 1e-4 * std::sin(a) * (t - 0.5 * std::floor(t / 0.5)), 0.01};
      x.heading_rad = 0;
    } else {
      x.com_m = {0.05 * (t - 2) * std::cos(dir), 0.05 * (t - 2) * std::sin(dir), 0.01};
      x.heading_rad = dir;
    }
    x.foot_down = {1, 1, 1, 1};
  });
  const Metrics m = ComputeMetrics(s, WalkOptions());
  EXPECT_NEAR(m.heading_change_deg, -13.0, 1e-6);
}

TEST(Metrics, RightTurnIsNegative) {
  const Metrics m = ComputeMetrics(MakeCircle(-1.0), WalkOptions());
  EXPECT_NEAR(m.heading_change_deg, -4.75 * kDeg, 1e-6);
  EXPECT_LT(m.heading_change_deg, -180.0);
}

TEST(Metrics, MoreThanOneTurnIsUnwrapped) {
  const Metrics m = ComputeMetrics(MakeCircle(2.0), WalkOptions());
  EXPECT_NEAR(m.heading_change_deg, 9.5 * kDeg, 1e-6);  // 544 deg
  EXPECT_GT(m.heading_change_deg, 360.0);
}

TEST(Metrics, UnknownPeriodUsesOneSecondCycles) {
  MetricsOptions o;  // cycle_period_s = 0
  const Metrics m = ComputeMetrics(MakeCircle(1.0), o);
  EXPECT_NEAR(m.heading_change_deg, 4.5 * kDeg, 1e-6);  // last cycle [4, 5]
  EXPECT_DOUBLE_EQ(m.window_start_s, 2.0);  // max(1 s, 2 cycles of 1 s)
  EXPECT_DOUBLE_EQ(m.window_end_s, 5.0);
  EXPECT_EQ(m.num_cycles, 3);
}

// --- (3) stimulation end -----------------------------------------------------------------

TEST(Metrics, StimulationEndSelectsTheEarlierCycle) {
  MetricsOptions o = WalkOptions();
  o.stimulation_end_s = 2.5;  // last cycle [2.0, 2.5] -> omega * 2.25
  Metrics m = ComputeMetrics(MakeCircle(1.0), o);
  EXPECT_NEAR(m.heading_change_deg, 2.25 * kDeg, 1e-6);
  o.stimulation_end_s = 2.47;  // [1.97, 2.47] -> omega * 2.22
  m = ComputeMetrics(MakeCircle(1.0), o);
  EXPECT_NEAR(m.heading_change_deg, 2.22 * kDeg, 1e-6);
  o.stimulation_end_s = 50;  // after the trial: the trial's last cycle
  m = ComputeMetrics(MakeCircle(1.0), o);
  EXPECT_NEAR(m.heading_change_deg, 4.75 * kDeg, 1e-6);
  // The window and speed do not depend on the stimulation end.
  EXPECT_DOUBLE_EQ(m.window_end_s, 5.0);
}

// --- (4) upright -------------------------------------------------------------------------

TEST(Metrics, TiltedTrunkIsNotUpright) {
  std::vector<Sample> s = MakeWalk();
  s[3000].trunk_dorsal_z[3] = 0.70;  // 45.6 deg
  EXPECT_FALSE(ComputeMetrics(s, WalkOptions()).upright);
  s[3000].trunk_dorsal_z[3] = 0.7072;  // 44.99 deg
  EXPECT_TRUE(ComputeMetrics(s, WalkOptions()).upright);
}

TEST(Metrics, BodyOnTheGroundIsStillUpright) {
  // The head or belly pressed into the ground is contact (DESIGN 16), not a fall: upright is the
  // trunk's tilt alone, on the ground and in water.
  std::vector<Sample> s = MakeWalk();
  s[4000].lowest_body_z_m = -1e-4;
  MetricsOptions o = WalkOptions();
  EXPECT_TRUE(ComputeMetrics(s, o).upright);
  o.on_ground = false;
  EXPECT_TRUE(ComputeMetrics(s, o).upright);
}

TEST(Metrics, UprightFromQuaternionsWhenNoDorsalZ) {
  auto rot = [](double angle, int axis) {  // quaternion (w, x, y, z) of a rotation about x/y/z
    std::array<double, 4> q{std::cos(angle / 2), 0, 0, 0};
    q[static_cast<size_t>(1 + axis)] = std::sin(angle / 2);
    return q;
  };
  std::vector<Sample> s = MakeWalk(kWalkV, 2001);
  for (Sample& x : s) {
    x.trunk_dorsal_z.clear();
    x.segments.assign(15, salamander::SegmentPose{});
    x.segments[3].quaternion = rot(kPi / 2, 2);  // yaw does not tilt the dorsal axis
  }
  EXPECT_TRUE(ComputeMetrics(s, WalkOptions()).upright);
  s[1500].segments[4].quaternion = rot(40 * kPi / 180, 0);  // roll 40 deg
  s[1600].segments[6].quaternion = rot(-40 * kPi / 180, 1);  // pitch 40 deg
  EXPECT_TRUE(ComputeMetrics(s, WalkOptions()).upright);
  s[1700].segments[2].quaternion = rot(60 * kPi / 180, 0);  // roll 60 deg
  EXPECT_FALSE(ComputeMetrics(s, WalkOptions()).upright);
  // Segments outside 2..6 are not trunk: tilting them does not matter.
  s[1700].segments[2].quaternion = {1, 0, 0, 0};
  s[1700].segments[0].quaternion = rot(kPi, 0);
  s[1700].segments[7].quaternion = rot(kPi, 1);
  EXPECT_TRUE(ComputeMetrics(s, WalkOptions()).upright);
  // Neither dorsal z nor segments: no way to tell.
  s[10].segments.clear();
  EXPECT_THROW(ComputeMetrics(s, WalkOptions()), std::invalid_argument);
}

// A corrupt time in a damaged log (e.g. the last sample at 8.6e8 s) must be an error, not a
// billion-iteration cycle loop (salamander-analyze on a fuzzed log).
TEST(Metrics, MoreThanAMillionCyclesIsAnError) {
  std::vector<Sample> s = MakeWalk(kWalkV, 101);
  s.back().time_s = 0.2 * 4294967296.0;  // a flipped exponent byte of 0.2
  try {
    ComputeMetrics(s, WalkOptions());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected at most 1000000 cycles"), std::string::npos) << e.what();
  }
  s.back().time_s = 0.1 + 0.5 * salamander::kMetricsMaxCycles - 1;  // just inside
  EXPECT_NO_THROW(ComputeMetrics(s, WalkOptions()));
}

// --- (5) water ---------------------------------------------------------------------------

TEST(Metrics, WaterHasNoGaitAndJsonNulls) {
  MetricsOptions o = WalkOptions();
  o.on_ground = false;
  const Metrics m = ComputeMetrics(MakeWalk(), o);
  EXPECT_FALSE(m.has_gait);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(std::isnan(m.duty_factor[k]));
    EXPECT_TRUE(std::isnan(m.stance_s[k]));
    EXPECT_TRUE(std::isnan(m.swing_s[k]));
  }
  for (int n = 0; n <= 4; ++n) EXPECT_TRUE(std::isnan(m.support_fraction[n]));
  EXPECT_NEAR(m.speed_m_s, kWalkV, 1e-9);  // kinematic metrics still defined
  EXPECT_TRUE(m.forward);

  const std::string json = MetricsToJson(m, 5.0, "ok", 1.5);
  EXPECT_EQ(JsonField(json, "duty_factor"), "null");
  EXPECT_EQ(JsonField(json, "support_fraction"), "null");
  for (const char* k : {"stance_s", "swing_s", "stance_durations_s", "swing_durations_s",
                        "stance_starts_s", "swing_starts_s"}) {
    EXPECT_EQ(JsonField(json, k), "null") << k;
  }
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(m.stance_durations_s[k].empty());
  std::vector<std::string> keys;
  EXPECT_TRUE(JsonChecker(json).Parse(keys)) << json;
}

// In water the gait and ground-contact keys are null because they do not apply: listed in
// "not_applicable", with no "undefined" reason; the kinematic metrics stay measured.
TEST(Metrics, WaterGaitKeysAreNotApplicableNotUndefined) {
  MetricsOptions o = WalkOptions();
  o.on_ground = false;
  const Metrics m = ComputeMetrics(MakeWalk(), o);
  const std::vector<std::string> gait = {"duty_factor",       "support_fraction",  "stance_s",
                                         "swing_s",           "stance_durations_s", "swing_durations_s",
                                         "stance_starts_s",   "swing_starts_s",    "body_contact_fraction"};
  EXPECT_EQ(m.not_applicable, gait);
  EXPECT_TRUE(m.undefined.empty()) << m.undefined.begin()->first << ": " << m.undefined.begin()->second;
  const std::string json = MetricsToJson(m, 5.0, "ok", 1.0);
  std::vector<std::string> keys;
  ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
  EXPECT_EQ(JsonField(json, "undefined"), "{}");
  EXPECT_NE(json.find("\"not_applicable\": [\"duty_factor\", \"support_fraction\", \"stance_s\", \"swing_s\", "
                      "\"stance_durations_s\", \"swing_durations_s\", \"stance_starts_s\", \"swing_starts_s\", "
                      "\"body_contact_fraction\"]"),
            std::string::npos)
      << json;
  EXPECT_EQ(salamander::MetricText(m, "duty_factor", m.duty_factor[0], "%.3f"), "not applicable (in water)");
  // The same walk on the ground has every gait metric and nothing not applicable.
  const Metrics g = ComputeMetrics(MakeWalk(), WalkOptions());
  EXPECT_TRUE(g.not_applicable.empty());
  EXPECT_NE(MetricsToJson(g, 5.0, "ok", 1.0).find("\"not_applicable\": []"), std::string::npos);
}

// --- (6) cost of transport ---------------------------------------------------------------

TEST(Metrics, CostOfTransport) {
  const Metrics m = ComputeMetrics(MakeWalk(), WalkOptions());
  const double expected = kWalkWork / (0.03814 * 9.81 * (kWalkV * 5.0));
  EXPECT_NEAR(m.cost_of_transport, expected, 1e-9 * expected);
  MetricsOptions o = WalkOptions();
  o.total_mass_kg = 0.1;
  o.gravity_m_s2 = 1.0;
  EXPECT_NEAR(ComputeMetrics(MakeWalk(), o).cost_of_transport, kWalkWork / (0.1 * 0.25), 1e-9);
}

TEST(Metrics, CostOfTransportWithoutDistanceIsNaN) {
  std::vector<Sample> s = MakeWalk(0.0);
  for (Sample& x : s) x.com_m = {0.1, 0.2, 0.01};  // no sway either
  const Metrics m = ComputeMetrics(s, WalkOptions());
  EXPECT_DOUBLE_EQ(m.distance_m, 0.0);
  EXPECT_TRUE(std::isnan(m.cost_of_transport));
  EXPECT_TRUE(std::isnan(m.heading_change_deg));  // no direction of locomotion
  EXPECT_DOUBLE_EQ(m.speed_m_s, 0.0);
  EXPECT_FALSE(m.forward);
  EXPECT_NEAR(m.muscle_work_J, kWalkWork, 1e-15);
  EXPECT_EQ(JsonField(MetricsToJson(m, 5.0, "ok", 1.0), "cost_of_transport"), "null");
  EXPECT_EQ(m.undefined.at("cost_of_transport"),
            "the trial moved 0 mm in all, less than 0.001 mm: no distance to divide the muscle work by");
  EXPECT_EQ(m.undefined.at("heading_change_deg"), "no COM displacement over the last cycle (4.50–5.00 s)");
  EXPECT_EQ(m.undefined.count("speed_m_s"), 0u);  // 0 m/s is a measurement
}

// A body that hardly moves (standing: its COM drifts 0.6 mm in 5 s) has no direction of
// locomotion: the heading is null and says by how much the displacement fell short of contact
// creep at v_t over the cycle; its speed, near 0, stays a measured number.
TEST(Metrics, StandingHasNoHeadingButASpeed) {
  const auto drift = [](double v) {  // along 30 deg, 10 ms samples, 5 s
    return MakeTrial(0.01, 501, [v](Sample& x, int, double t) {
      x.com_m = {v * t * std::cos(kPi / 6), v * t * std::sin(kPi / 6), 0.01};
      x.heading_rad = 0;
      x.foot_down = {1, 1, 1, 1};
    });
  };
  const MetricsOptions o;  // period unknown: 1 s cycles; v_t = 0.01 m/s
  Metrics m = ComputeMetrics(drift(1.2e-4), o);
  EXPECT_TRUE(std::isnan(m.heading_change_deg));
  EXPECT_EQ(m.undefined.at("heading_change_deg"),
            "moved 0.12 mm over the last cycle (4.00–5.00 s), less than the 10 mm that contact creep at the "
            "friction transition velocity v_t = 0.01 m/s covers in 1.00 s");
  EXPECT_NEAR(m.speed_m_s, 1.2e-4, 1e-12);
  EXPECT_EQ(m.undefined.count("speed_m_s"), 0u);
  EXPECT_EQ(m.undefined.count("speed_bl_s"), 0u);
  const std::string json = MetricsToJson(m, 5.0, "ok", 1.0);
  std::vector<std::string> keys;
  ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
  EXPECT_EQ(JsonField(json, "heading_change_deg"), "null");
  EXPECT_NE(json.find("\"heading_change_deg\": \"moved 0.12 mm over the last cycle"), std::string::npos) << json;
  EXPECT_EQ(salamander::MetricText(m, "heading_change_deg", m.heading_change_deg, "%.1f deg"),
            "undefined (" + m.undefined.at("heading_change_deg") + ")");
  // The threshold is the mean speed v_t over the cycle: just above it the direction is measured.
  m = ComputeMetrics(drift(0.0101), o);
  EXPECT_NEAR(m.heading_change_deg, 30.0, 1e-6);
  EXPECT_EQ(m.undefined.count("heading_change_deg"), 0u);
  EXPECT_TRUE(std::isnan(ComputeMetrics(drift(0.0099), o).heading_change_deg));
  // It follows the model's v_t and the cycle: v_t = 0.1 mm/s measures the standing drift; with
  // T = 0.5 s the shortfall is reported over the half-second cycle.
  MetricsOptions slow = o;
  slow.creep_speed_m_s = 1e-4;
  EXPECT_NEAR(ComputeMetrics(drift(1.2e-4), slow).heading_change_deg, 30.0, 1e-6);
  m = ComputeMetrics(drift(0.008), WalkOptions());
  EXPECT_EQ(m.undefined.at("heading_change_deg"),
            "moved 4 mm over the last cycle (4.50–5.00 s), less than the 5 mm that contact creep at the "
            "friction transition velocity v_t = 0.01 m/s covers in 0.50 s");
  MetricsOptions bad = o;
  bad.creep_speed_m_s = -1;
  EXPECT_THROW(ComputeMetrics(drift(0.01), bad), std::invalid_argument);
}

// --- (7) window rules and input errors ---------------------------------------------------

TEST(Metrics, WindowRules) {
  const std::vector<Sample> s = MakeCircle(0.5);  // 10 ms, 0..5 s
  struct Case {
    double period, start, end;
    int cycles;
  };
  const Case cases[] = {
      {0.5, 1.0, 5.0, 8},   // max(1, 2T) = 1
      {0.3, 1.0, 4.9, 13},  // 4 / 0.3 = 13.3 cycles
      {0.7, 1.4, 4.9, 5},   // 2T = 1.4; 3.6 / 0.7 = 5.1
      {0.1, 1.0, 5.0, 40},  // 40 cycles up to floating-point rounding (1e-9 tolerance)
      {0.0, 2.0, 5.0, 3},   // unknown period: 1 s cycles, start max(1, 2 * 1)
      {-1.0, 2.0, 5.0, 3},
      {2.0, 4.0, 5.0, 0},   // no full cycle after 2T: [2T, t_last]
      {3.0, 0.0, 5.0, 0},   // 2T after the end: the whole trial
  };
  for (const Case& c : cases) {
    MetricsOptions o;
    o.cycle_period_s = c.period;
    const Metrics m = ComputeMetrics(s, o);
    EXPECT_NEAR(m.window_start_s, c.start, 1e-12) << "T = " << c.period;
    EXPECT_NEAR(m.window_end_s, c.end, 1e-12) << "T = " << c.period;
    EXPECT_EQ(m.num_cycles, c.cycles) << "T = " << c.period;
  }
}

TEST(Metrics, ShortTrialFallsBack) {
  // 1.2 s: window [1, 1.2], no full cycle.
  Metrics m = ComputeMetrics(MakeWalk(kWalkV, 1201), WalkOptions());
  EXPECT_DOUBLE_EQ(m.window_start_s, 1.0);
  EXPECT_DOUBLE_EQ(m.window_end_s, 1.2);
  EXPECT_EQ(m.num_cycles, 0);
  EXPECT_NEAR(m.speed_m_s, std::hypot(kWalkV * 0.2, 0.003 * std::sin(2 * kPi * 1.2 / kWalkT)) / 0.2,
              1e-9);
  // Samples 1000..1199: lf is down for phase [0, 375) of 500, i.e. 200 of 200 samples.
  EXPECT_NEAR(m.duty_factor[0], 1.0, 1e-12);
  // 0.8 s: the whole trial.
  m = ComputeMetrics(MakeWalk(kWalkV, 801), WalkOptions());
  EXPECT_DOUBLE_EQ(m.window_start_s, 0.0);
  EXPECT_DOUBLE_EQ(m.window_end_s, 0.8);
  EXPECT_EQ(m.num_cycles, 0);
  EXPECT_NEAR(m.distance_m, std::hypot(0.04, 0.003 * std::sin(2 * kPi * 0.8 / kWalkT)), 1e-9);
  EXPECT_NEAR(m.duty_factor[0], (375.0 + 300.0) / 800.0, 1e-12);  // samples 0..799
  EXPECT_TRUE(std::isfinite(m.heading_change_deg));
  // One sample: defined but empty.
  m = ComputeMetrics(MakeWalk(kWalkV, 1), WalkOptions());
  EXPECT_DOUBLE_EQ(m.distance_m, 0.0);
  EXPECT_TRUE(std::isnan(m.speed_m_s));
  EXPECT_TRUE(std::isnan(m.duty_factor[0]));
  EXPECT_TRUE(std::isnan(m.heading_change_deg));
}

// Two short trials whose cycle windows are empty for different reasons say so with their own
// numbers: a 1 s walk at T = 0.5 s, and a 2 s trial without a known period (1 s cycles).
TEST(Metrics, ShortTrialsSayWhyTheirWindowIsEmpty) {
  const Metrics a = ComputeMetrics(MakeWalk(kWalkV, 1001), WalkOptions());  // 0 .. 1 s
  MetricsOptions unknown;
  unknown.cycle_period_s = 0;
  const Metrics b = ComputeMetrics(MakeCircle(1.0, 0.05, 2.0), unknown);  // 0 .. 2 s
  ASSERT_TRUE(std::isnan(a.speed_m_s));
  ASSERT_TRUE(std::isnan(b.speed_m_s));
  const std::string why_a = a.undefined.at("speed_m_s");
  const std::string why_b = b.undefined.at("speed_m_s");
  EXPECT_EQ(why_a,
            "window 1.00–1.00 s is empty: the trial ends at 1.00 s, where the window starts "
            "(max(1 s, 2 cycles of 0.5 s) = 1.00 s)");
  EXPECT_EQ(why_b,
            "window 2.00–2.00 s is empty: the trial ends at 2.00 s, where the window starts "
            "(max(1 s, 2 cycles of 1 s (period unknown)) = 2.00 s)");
  EXPECT_NE(why_a, why_b);
  // Every cycle metric of the window shares the reason; the heading has its own cycle and is
  // measured in both.
  for (const char* key : {"speed_bl_s", "duty_factor", "support_fraction", "stance_s", "swing_s",
                          "body_contact_fraction"}) {
    EXPECT_EQ(a.undefined.at(key), why_a) << key;
    EXPECT_EQ(b.undefined.at(key), why_b) << key;
  }
  EXPECT_TRUE(std::isfinite(a.heading_change_deg));
  EXPECT_TRUE(std::isfinite(b.heading_change_deg));
  EXPECT_TRUE(a.not_applicable.empty());
  // The JSON keeps the nulls and carries the reasons (strict JSON: no NaN token).
  for (const Metrics* m : {&a, &b}) {
    const std::string json = MetricsToJson(*m, 1.0, "ok", 1.0);
    std::vector<std::string> keys;
    ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
    EXPECT_EQ(JsonField(json, "speed_m_s"), "null");
    EXPECT_NE(json.find("\"speed_m_s\": \"" + m->undefined.at("speed_m_s") + "\""), std::string::npos) << json;
    EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  }
  // One sample: no time at all.
  const Metrics one = ComputeMetrics(MakeWalk(kWalkV, 1), WalkOptions());
  EXPECT_EQ(one.undefined.at("speed_m_s"), "one sample (t = 0.00 s): no time to measure over");
  EXPECT_EQ(one.undefined.at("heading_change_deg"),
            "one sample (t = 0.00 s): no displacement to take a direction from");
  // A trial shorter than a cycle takes its heading from the first sample on, against creep over
  // that time: in 0.3 s at 5 mm/s (with its 3 mm sway) the COM moves 2.32 mm, less than 3 mm.
  const Metrics slow = ComputeMetrics(MakeWalk(0.005, 301), WalkOptions());
  EXPECT_TRUE(std::isfinite(slow.speed_m_s));  // the window is the whole trial
  EXPECT_EQ(slow.undefined.at("heading_change_deg"),
            "moved 2.32 mm over 0.00–0.30 s (no full cycle of 0.5 s before 0.30 s), less than the 3 mm that "
            "contact creep at the friction transition velocity v_t = 0.01 m/s covers in 0.30 s");
}

TEST(Metrics, EmptyInputThrows) {
  try {
    ComputeMetrics({}, MetricsOptions{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

TEST(Metrics, NonIncreasingTimesThrow) {
  std::vector<Sample> s = MakeWalk(kWalkV, 100);
  s[50].time_s = s[49].time_s;
  try {
    ComputeMetrics(s, WalkOptions());
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("increasing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sample 50"), std::string::npos) << e.what();
  }
  s[50].time_s = 0.01;
  EXPECT_THROW(ComputeMetrics(s, WalkOptions()), std::invalid_argument);
  s[50].time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ComputeMetrics(s, WalkOptions()), std::invalid_argument);
}

TEST(Metrics, BadOptionsThrow) {
  const std::vector<Sample> s = MakeWalk(kWalkV, 100);
  MetricsOptions o;
  o.body_length_m = 0;
  EXPECT_THROW(ComputeMetrics(s, o), std::invalid_argument);
  o = MetricsOptions{};
  o.total_mass_kg = -1;
  EXPECT_THROW(ComputeMetrics(s, o), std::invalid_argument);
  o = MetricsOptions{};
  o.cycle_period_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ComputeMetrics(s, o), std::invalid_argument);
}

TEST(Metrics, BodyContactFractionPerPartInTheWindow) {
  std::vector<Sample> s = MakeWalk();
  const MetricsOptions o = WalkOptions();
  // Not recorded (a log written before 0.2): NaN, and null in the JSON.
  Metrics m = ComputeMetrics(s, o);
  for (double f : m.body_contact_fraction) EXPECT_TRUE(std::isnan(f));
  for (Sample& x : s) x.body_touching.assign(15, 0);
  m = ComputeMetrics(s, o);
  for (double f : m.body_contact_fraction) EXPECT_EQ(f, 0.0);
  // The head touches in every 4th window sample, trunk3 in every 2nd and trunk1 in every 4th
  // (offset by one: the trunk counts a sample once whichever of its segments touches); the tail
  // does not count.
  const size_t b = static_cast<size_t>(std::lround(m.window_start_s / (s[1].time_s - s[0].time_s)));
  size_t head = 0, trunk = 0, count = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    s[i].body_touching[10] = 1;  // tail
    if (s[i].time_s < m.window_start_s - 1e-9 || s[i].time_s >= m.window_end_s - 1e-9) continue;
    ++count;
    const size_t k = i - b;
    if (k % 4 == 0) s[i].body_touching[0] = 1, ++head;
    if (k % 2 == 0) s[i].body_touching[5] = 1;
    if (k % 4 == 1) s[i].body_touching[3] = 1;
    if (k % 2 == 0 || k % 4 == 1) ++trunk;
  }
  m = ComputeMetrics(s, o);
  ASSERT_GT(count, 100u);
  EXPECT_DOUBLE_EQ(m.body_contact_fraction[0], static_cast<double>(head) / static_cast<double>(count));
  EXPECT_EQ(m.body_contact_fraction[1], 0.0);
  EXPECT_DOUBLE_EQ(m.body_contact_fraction[2], static_cast<double>(trunk) / static_cast<double>(count));
  EXPECT_NEAR(m.body_contact_fraction[2], 0.75, 0.01);
  const std::string json = MetricsToJson(m, 5.0, "ok", 1.0);
  EXPECT_NE(json.find("\"body_contact_fraction\": {\"head\": 0.2"), std::string::npos) << json;
  // In water there is no ground: null.
  MetricsOptions water = o;
  water.on_ground = false;
  m = ComputeMetrics(s, water);
  for (double f : m.body_contact_fraction) EXPECT_TRUE(std::isnan(f));
  EXPECT_EQ(JsonField(MetricsToJson(m, 5.0, "ok", 1.0), "body_contact_fraction"), "null");
}

// --- (8) JSON ----------------------------------------------------------------------------

TEST(Metrics, JsonHasTheStableKeysAndIsValid) {
  const Metrics m = ComputeMetrics(MakeWalk(), WalkOptions());
  const std::string json = MetricsToJson(m, 5.0, "ok", 2.25);
  std::vector<std::string> keys;
  ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
  const std::vector<std::string> expected = {
      "status",           "sim_time_s",     "distance_m",       "speed_m_s",
      "speed_bl_s",       "heading_change_deg", "duty_factor",  "support_fraction",
      "stance_s",         "swing_s",        "stance_durations_s", "swing_durations_s",
      "stance_starts_s",  "swing_starts_s", "body_contact_fraction",
      "upright",          "forward",        "cost_of_transport", "muscle_work_J",
      "real_time_factor", "window_start_s", "window_end_s", "undefined", "not_applicable"};
  EXPECT_EQ(keys, expected);
  // Everything measured but the body contact, which these synthetic samples do not record.
  EXPECT_EQ(JsonField(json, "undefined"),
            "{\"body_contact_fraction\": \"the samples hold no body contact (body_touching: a log written before "
            "0.2)\"}");
  EXPECT_EQ(JsonField(json, "not_applicable"), "[]");
  EXPECT_EQ(JsonField(json, "status"), "\"ok\"");
  EXPECT_EQ(JsonField(json, "upright"), "true");
  EXPECT_EQ(JsonField(json, "forward"), "true");
  EXPECT_EQ(JsonField(json, "sim_time_s"), "5");
  EXPECT_EQ(JsonField(json, "real_time_factor"), "2.25");
  EXPECT_EQ(JsonField(json, "duty_factor"), "{\"lf\": 0.75");
  EXPECT_NE(json.find("\"rh\": 0.59999999999999998}"), std::string::npos) << json;
  EXPECT_NE(json.find("\"support_fraction\": {\"0\": 0, \"1\": 0, \"2\": 0.5, \"3\": "),
            std::string::npos)
      << json;
  // %.17g round-trips: the numbers read back are bit-identical.
  EXPECT_EQ(std::strtod(JsonField(json, "speed_m_s").c_str(), nullptr), m.speed_m_s);
  EXPECT_EQ(std::strtod(JsonField(json, "cost_of_transport").c_str(), nullptr),
            m.cost_of_transport);
  EXPECT_EQ(std::strtod(JsonField(json, "heading_change_deg").c_str(), nullptr),
            m.heading_change_deg);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
}

TEST(Metrics, JsonWritesNonFiniteAsNullAndEscapes) {
  Metrics m;  // defaults: NaN speed, heading, gait arrays; has_gait false
  m.has_gait = true;
  m.distance_m = std::numeric_limits<double>::infinity();
  m.muscle_work_J = -std::numeric_limits<double>::infinity();
  const std::string json = MetricsToJson(m, std::numeric_limits<double>::quiet_NaN(),
                                         "failed: \"nan\"\\ at\n\tstep\x01", 1.0);
  std::vector<std::string> keys;
  ASSERT_TRUE(JsonChecker(json).Parse(keys)) << json;
  EXPECT_EQ(keys.size(), 24u);
  // A Metrics filled by hand has no reasons: each null metric still gets one.
  for (const char* k : {"distance_m", "speed_m_s", "heading_change_deg", "duty_factor.lf", "stance_s.rh",
                        "support_fraction.4", "body_contact_fraction"})
    EXPECT_NE(json.find(std::string("\"") + k + "\": \"not finite"), std::string::npos) << k << "\n" << json;
  EXPECT_EQ(JsonField(json, "body_contact_fraction"), "null");  // not recorded
  for (const char* k : {"sim_time_s", "distance_m", "speed_m_s", "speed_bl_s",
                        "heading_change_deg", "cost_of_transport", "muscle_work_J"}) {
    EXPECT_EQ(JsonField(json, k), "null") << k;
  }
  EXPECT_EQ(JsonField(json, "duty_factor"), "{\"lf\": null");
  EXPECT_EQ(JsonField(json, "status"), "\"failed: \\\"nan\\\"\\\\ at\\n\\tstep\\u0001\"");
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
  EXPECT_EQ(json.find(": nan"), std::string::npos) << json;
}

TEST(Metrics, IdenticalInputGivesIdenticalJson) {
  const std::string a = MetricsToJson(ComputeMetrics(MakeCircle(1.3), WalkOptions()), 5.0, "ok", 1.7);
  const std::string b = MetricsToJson(ComputeMetrics(MakeCircle(1.3), WalkOptions()), 5.0, "ok", 1.7);
  EXPECT_EQ(a, b);
  const std::string c = MetricsToJson(ComputeMetrics(MakeWalk(), WalkOptions()), 5.0, "ok", 1.7);
  const std::string d = MetricsToJson(ComputeMetrics(MakeWalk(), WalkOptions()), 5.0, "ok", 1.7);
  EXPECT_EQ(c, d);
  EXPECT_NE(a, c);
}

TEST(Metrics, TenThousandSamplesAreFast) {
  // 10^4 samples at 1 ms: a 10 s trial (sanity: finishes and is consistent).
  const std::vector<Sample> s = MakeWalk(kWalkV, 10001);
  const Metrics m = ComputeMetrics(s, WalkOptions());
  EXPECT_EQ(m.num_cycles, 18);
  EXPECT_NEAR(m.duty_factor[2], 0.6, 1e-12);
}

}  // namespace
