/// @file metrics.cpp  Trial metrics from samples (definitions in docs/metrics.md).
#include "salamander/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace salamander {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Index of the first sample with time >= t (within kMetricsTimeEps), clamped to the last sample.
size_t IndexAt(const std::vector<Sample>& s, double t) {
  const double key = t - kMetricsTimeEps;
  auto it = std::lower_bound(s.begin(), s.end(), key,
                             [](const Sample& a, double v) { return a.time_s < v; });
  if (it == s.end()) return s.size() - 1;
  return static_cast<size_t>(it - s.begin());
}

double Dx(const Sample& a, const Sample& b) { return b.com_m[0] - a.com_m[0]; }
double Dy(const Sample& a, const Sample& b) { return b.com_m[1] - a.com_m[1]; }

void Validate(const std::vector<Sample>& samples, const MetricsOptions& o) {
  if (samples.empty()) throw std::invalid_argument("ComputeMetrics: no samples (empty trial)");
  for (size_t i = 0; i < samples.size(); ++i) {
    const double t = samples[i].time_s;
    if (!std::isfinite(t)) {
      throw std::invalid_argument("ComputeMetrics: sample " + std::to_string(i) +
                                  " has a non-finite time");
    }
    if (i > 0 && !(t > samples[i - 1].time_s)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "ComputeMetrics: sample times are not strictly increasing "
                    "(sample %zu at %.9g s follows %.9g s)",
                    i, t, samples[i - 1].time_s);
      throw std::invalid_argument(buf);
    }
  }
  if (!std::isfinite(o.cycle_period_s) || !std::isfinite(o.stimulation_end_s)) {
    throw std::invalid_argument("ComputeMetrics: cycle_period_s and stimulation_end_s must be finite");
  }
  // The cycle loops (heading, window) run once per cycle: bound them, so that a corrupt time or
  // frequency read from a damaged log is an error rather than hours of looping.
  const double period = o.cycle_period_s > 0 ? o.cycle_period_s : 1.0;
  const double span_s = samples.back().time_s - samples.front().time_s;
  if (!(span_s / period <= kMetricsMaxCycles)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "ComputeMetrics: the samples span %.9g s, %.3g cycles of %.9g s; expected at "
                  "most %.0f cycles (a corrupt time or frequency?)",
                  span_s, span_s / period, period, kMetricsMaxCycles);
    throw std::invalid_argument(buf);
  }
  if (!(o.body_length_m > 0) || !std::isfinite(o.body_length_m)) {
    throw std::invalid_argument("ComputeMetrics: body_length_m must be > 0");
  }
  if (!(o.total_mass_kg > 0) || !std::isfinite(o.total_mass_kg) || !(o.gravity_m_s2 > 0) ||
      !std::isfinite(o.gravity_m_s2)) {
    throw std::invalid_argument("ComputeMetrics: total_mass_kg and gravity_m_s2 must be > 0");
  }
  if (!(o.creep_speed_m_s >= 0) || !std::isfinite(o.creep_speed_m_s)) {
    throw std::invalid_argument("ComputeMetrics: creep_speed_m_s must be finite and >= 0");
  }
}

/// Whether every trunk segment of a sample has its dorsal axis within 45 deg of vertical.
bool TrunkUpright(const Sample& s, size_t index) {
  if (!s.trunk_dorsal_z.empty()) {
    for (double z : s.trunk_dorsal_z) {
      if (!(z >= kUprightMinDorsalZ)) return false;
    }
    return true;
  }
  if (s.segments.size() < 7) {
    throw std::invalid_argument("ComputeMetrics: sample " + std::to_string(index) +
                                " has neither trunk_dorsal_z nor the trunk segments 2..6");
  }
  for (size_t k = 2; k <= 6; ++k) {
    const auto& q = s.segments[k].quaternion;  // (w, x, y, z), body -> world
    const double z = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
    if (!(z >= kUprightMinDorsalZ)) return false;
  }
  return true;
}

/// printf into a std::string (the reasons of undefined metrics).
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

/// Whether a displacement (dx, dy) over `interval_s` has a direction: it is longer than contact
/// creep at v_t could make it over that time (and not zero).
bool HasDirection(double dx, double dy, double interval_s, double creep_speed) {
  const double d = std::hypot(dx, dy);
  return d > 0 && !(d < creep_speed * interval_s);
}

/// Unwrapped direction (rad) of the horizontal COM displacement over the last full cycle ending
/// at t_end, walking cycles [t_end-(j+1)T, t_end-jT] back to the first one in the trial. NaN,
/// with *why set, when the last cycle has no direction (HasDirection). `stimulated`: t_end is
/// the end of stimulation (for the reason's wording).
double HeadingRad(const std::vector<Sample>& s, double t_end, double period, double creep_speed,
                  bool stimulated, std::string* why) {
  const double t0 = s.front().time_s;
  // Number of full cycles that fit between the first sample and t_end.
  const long cycles = static_cast<long>(std::floor((t_end - t0) / period + kMetricsTimeEps));
  std::vector<double> dirs;  // chronological; NaN for cycles without a direction
  const Sample* last_a = &s.front();
  const Sample* last_b = &s[IndexAt(s, t_end)];
  if (cycles < 1) {
    const double dx = Dx(*last_a, *last_b), dy = Dy(*last_a, *last_b);
    const double interval = last_b->time_s - last_a->time_s;
    dirs.push_back(HasDirection(dx, dy, interval, creep_speed) ? std::atan2(dy, dx) : kNaN);
  } else {
    dirs.reserve(static_cast<size_t>(cycles));
    for (long j = cycles - 1; j >= 0; --j) {
      const double b_t = t_end - static_cast<double>(j) * period;
      const Sample& a = s[IndexAt(s, b_t - period)];
      const Sample& b = s[IndexAt(s, b_t)];
      const double dx = Dx(a, b), dy = Dy(a, b);
      dirs.push_back(HasDirection(dx, dy, b.time_s - a.time_s, creep_speed) ? std::atan2(dy, dx) : kNaN);
      last_a = &a;
      last_b = &b;
    }
  }
  if (std::isnan(dirs.back())) {  // no locomotion over the last cycle
    const double interval = last_b->time_s - last_a->time_s;
    const double d = std::hypot(Dx(*last_a, *last_b), Dy(*last_a, *last_b));
    const std::string over =
        cycles < 1 ? Format("over %.2f–%.2f s (no full cycle of %g s before %.2f s)", last_a->time_s,
                            last_b->time_s, period, t_end)
                   : Format("over the last cycle%s (%.2f–%.2f s)", stimulated ? " before the end of stimulation" : "",
                            last_a->time_s, last_b->time_s);
    if (!(interval > 0)) {
      *why = Format("one sample (t = %.2f s): no displacement to take a direction from", last_b->time_s);
    } else if (!std::isfinite(d)) {
      *why = "the COM displacement " + over + " is not finite";
    } else if (d == 0) {
      *why = "no COM displacement " + over;
    } else {
      *why = Format("moved %.3g mm %s, less than the %.3g mm that contact creep at the friction transition "
                    "velocity v_t = %g m/s covers in %.2f s",
                    d * 1e3, over.c_str(), creep_speed * interval * 1e3, creep_speed, interval);
    }
    return kNaN;
  }
  // The branch (multiple of 360 deg) is the one nearest the body's own heading at t_end, which
  // the simulator unwraps every control step: a body that turned 270 deg left reports +270.
  // (Unwrapping the travel directions cycle by cycle went wrong when early cycles barely moved
  // and pointed anywhere: -13 deg came out as +347.)
  const double body = s[IndexAt(s, t_end)].heading_rad;
  if (!std::isfinite(body)) {
    double unwrapped = kNaN;
    for (double a : dirs) {
      if (std::isnan(a)) continue;
      unwrapped = std::isnan(unwrapped) ? a : unwrapped + std::remainder(a - unwrapped, 2 * kPi);
    }
    return unwrapped;
  }
  return body + std::remainder(dirs.back() - body, 2 * kPi);
}

/// The gait and ground-contact keys of the JSON, which do not apply in water.
const std::vector<std::string>& GaitKeys() {
  static const std::vector<std::string> keys = {
      "duty_factor",       "support_fraction",  "stance_s",        "swing_s",
      "stance_durations_s", "swing_durations_s", "stance_starts_s", "swing_starts_s",
      "body_contact_fraction"};
  return keys;
}

/// Every metric of m that is NaN but neither has a reason nor is not applicable gets one saying
/// so, so that a null in the JSON is never unexplained (a Metrics filled by hand, a non-finite
/// value in the samples).
void ExplainTheRest(Metrics& m) {
  const auto na = [&](const std::string& key) {
    return std::find(m.not_applicable.begin(), m.not_applicable.end(), key) != m.not_applicable.end();
  };
  const auto explain = [&](const std::string& key, double v) {
    if (std::isfinite(v) || m.undefined.count(key) || na(key)) return;
    const std::string metric = key.substr(0, key.find('.'));
    if (metric != key && (m.undefined.count(metric) || na(metric))) return;
    m.undefined[key] = "not finite (a sample holds a non-finite value, or no reason was recorded)";
  };
  explain("distance_m", m.distance_m);
  explain("speed_m_s", m.speed_m_s);
  explain("speed_bl_s", m.speed_bl_s);
  explain("heading_change_deg", m.heading_change_deg);
  explain("muscle_work_J", m.muscle_work_J);
  explain("cost_of_transport", m.cost_of_transport);
  if (!m.has_gait) return;
  for (int k = 0; k < kNumLimbs; ++k) {
    const std::string limb = std::string(".") + kLimbNames[k];
    explain("duty_factor" + limb, m.duty_factor[k]);
    explain("stance_s" + limb, m.stance_s[k]);
    explain("swing_s" + limb, m.swing_s[k]);
  }
  for (int n = 0; n <= 4; ++n) explain("support_fraction." + std::to_string(n), m.support_fraction[n]);
  // body_contact_fraction is null as a whole (its first part decides, as in the JSON).
  explain("body_contact_fraction", m.body_contact_fraction[0]);
}

}  // namespace

Metrics ComputeMetrics(const std::vector<Sample>& samples, const MetricsOptions& options) {
  Validate(samples, options);
  Metrics m;
  const Sample& first = samples.front();
  const Sample& last = samples.back();
  const double t_first = first.time_s;
  const double t_last = last.time_s;
  const double period = options.cycle_period_s > 0 ? options.cycle_period_s : 1.0;

  // Window: whole cycles from max(1 s, 2 T) to the last complete cycle.
  const double ws_rule = std::max(1.0, 2.0 * period);
  double ws = ws_rule;
  double we = ws;
  const double n_real = std::floor((t_last - ws) / period + 1e-9);
  if (n_real >= 1) {
    m.num_cycles = static_cast<int>(n_real);
    we = ws + n_real * period;
  } else {
    m.num_cycles = 0;
    if (t_last >= ws) {
      we = t_last;
    } else {
      ws = t_first;
      we = t_last;
    }
  }
  m.window_start_s = ws;
  m.window_end_s = we;
  // What the cycle metrics say when the window holds nothing to measure: the window, and the
  // rule and numbers that put it there.
  const std::string rule =
      options.cycle_period_s > 0
          ? Format("max(1 s, 2 cycles of %g s) = %.2f s", period, ws_rule)
          : Format("max(1 s, 2 cycles of 1 s (period unknown)) = %.2f s", ws_rule);
  std::string empty_window;
  if (samples.size() == 1) {
    empty_window = Format("one sample (t = %.2f s): no time to measure over", t_first);
  } else if (!(we - ws > kMetricsTimeEps)) {
    empty_window = Format("window %.2f–%.2f s is empty: the trial ends at %.2f s, where the window starts (%s)",
                          ws, we, t_last, rule.c_str());
  }

  // Trial-wide quantities.
  m.distance_m = std::hypot(Dx(first, last), Dy(first, last));
  m.muscle_work_J = last.muscle_work_J - first.muscle_work_J;
  if (m.distance_m >= kMetricsMinDistance) {
    m.cost_of_transport =
        m.muscle_work_J / (options.total_mass_kg * options.gravity_m_s2 * m.distance_m);
  } else if (std::isfinite(m.distance_m)) {
    m.undefined["cost_of_transport"] =
        Format("the trial moved %.3g mm in all, less than %g mm: no distance to divide the muscle work by",
               m.distance_m * 1e3, kMetricsMinDistance * 1e3);
  }

  // Speed and forward: displacement between the window's start and end samples.
  const size_t i_start = IndexAt(samples, ws);
  const size_t i_end = IndexAt(samples, we);
  const double span = samples[i_end].time_s - samples[i_start].time_s;
  if (span > 0) {
    const Sample& a = samples[i_start];
    const Sample& b = samples[i_end];
    m.speed_m_s = std::hypot(Dx(a, b), Dy(a, b)) / span;
    m.speed_bl_s = m.speed_m_s / options.body_length_m;
    m.forward = Dx(a, b) / span >= kForwardMinSpeedBl * options.body_length_m;
  } else {
    const std::string why =
        !empty_window.empty()
            ? empty_window
            : Format("the window %.2f–%.2f s starts and ends at the same sample (t = %.2f s): the samples "
                     "are farther apart than the window is long",
                     ws, we, samples[i_start].time_s);
    m.undefined["speed_m_s"] = why;
    m.undefined["speed_bl_s"] = why;
  }

  // Heading: direction of locomotion over the last full cycle (before stimulation end if set).
  double t_e = t_last;
  if (options.stimulation_end_s > 0) t_e = std::min(options.stimulation_end_s, t_last);
  std::string heading_why;
  m.heading_change_deg = HeadingRad(samples, t_e, period, options.creep_speed_m_s,
                                    options.stimulation_end_s > 0 && t_e < t_last, &heading_why) *
                         180.0 / kPi;
  if (!heading_why.empty()) m.undefined["heading_change_deg"] = heading_why;

  // Upright.
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (!TrunkUpright(s, i)) m.upright = false;
  }

  // Gait: samples in [ws, we) (edges within kMetricsTimeEps).
  m.has_gait = options.on_ground;
  if (!m.has_gait) m.not_applicable = GaitKeys();  // in water: no ground, no feet down
  if (m.has_gait) {
    const size_t b = IndexAt(samples, ws);
    size_t e = b;  // one past the last window sample
    while (e < samples.size() && samples[e].time_s < we - kMetricsTimeEps) ++e;
    const size_t count = e > b ? e - b : 0;
    if (count > 0) {
      std::array<size_t, 4> down{};
      std::array<size_t, 5> support{};
      for (size_t i = b; i < e; ++i) {
        int n = 0;
        for (int k = 0; k < kNumLimbs; ++k) {
          if (samples[i].foot_down[k] != 0) {
            ++down[k];
            ++n;
          }
        }
        ++support[n];
      }
      const double c = static_cast<double>(count);
      for (int k = 0; k < kNumLimbs; ++k) m.duty_factor[k] = static_cast<double>(down[k]) / c;
      // Body contact: head (segment 0), neck (1), trunk (2..6, any of them).
      bool recorded = true;
      std::array<size_t, 3> touching{};
      for (size_t i = b; i < e && recorded; ++i) {
        const std::vector<uint8_t>& t = samples[i].body_touching;
        if (t.size() < 7) {
          recorded = false;
          break;
        }
        if (t[0]) ++touching[0];
        if (t[1]) ++touching[1];
        if (t[2] || t[3] || t[4] || t[5] || t[6]) ++touching[2];
      }
      if (recorded)
        for (size_t p = 0; p < 3; ++p) m.body_contact_fraction[p] = static_cast<double>(touching[p]) / c;
      else
        m.undefined["body_contact_fraction"] =
            "the samples hold no body contact (body_touching: a log written before 0.2)";
      for (int n = 0; n <= 4; ++n) m.support_fraction[n] = static_cast<double>(support[n]) / c;

      // Stance/swing: runs that neither contain the first nor the last window sample (the
      // complete phases), each listed; the means average those lists in time order.
      for (int k = 0; k < kNumLimbs; ++k) {
        size_t run_start = b;
        for (size_t i = b + 1; i < e; ++i) {
          const bool prev = samples[i - 1].foot_down[k] != 0;
          const bool cur = samples[i].foot_down[k] != 0;
          if (cur == prev) continue;
          if (run_start != b) {  // the run [run_start, i) touches neither edge
            const double d = samples[i].time_s - samples[run_start].time_s;
            (prev ? m.stance_durations_s : m.swing_durations_s)[k].push_back(d);
            (prev ? m.stance_starts_s : m.swing_starts_s)[k].push_back(samples[run_start].time_s);
          }
          run_start = i;
        }
        const auto mean = [](const std::vector<double>& v) {
          double sum = 0;
          for (double d : v) sum += d;
          return v.empty() ? kNaN : sum / static_cast<double>(v.size());
        };
        m.stance_s[k] = mean(m.stance_durations_s[k]);
        m.swing_s[k] = mean(m.swing_durations_s[k]);
        // Why a mean is missing: the foot never changed state in the window, or no phase of
        // that kind both began and ended inside it.
        int changes = 0;
        for (size_t i = b + 1; i < e; ++i)
          if ((samples[i].foot_down[k] != 0) != (samples[i - 1].foot_down[k] != 0)) ++changes;
        for (int phase = 0; phase < 2; ++phase) {
          if (std::isfinite(phase == 0 ? m.stance_s[k] : m.swing_s[k])) continue;
          const char* kind = phase == 0 ? "stance" : "swing";
          const std::string key = std::string(kind) + "_s." + kLimbNames[k];
          if (changes == 0) {
            m.undefined[key] = Format("%s was %s throughout the window %.2f–%.2f s: no complete %s phase",
                                      kLimbNames[k], samples[b].foot_down[k] ? "down" : "up", ws, we, kind);
          } else {
            m.undefined[key] = Format("no %s phase of %s both began and ended inside the window %.2f–%.2f s "
                                      "(the foot changed state %d time%s)",
                                      kind, kLimbNames[k], ws, we, changes, changes == 1 ? "" : "s");
          }
        }
      }
    } else {
      // No sample in the window: none of the gait metrics can be measured.
      const std::string why =
          !empty_window.empty() ? empty_window : Format("no sample in the window [%.2f, %.2f) s", ws, we);
      for (const char* key : {"duty_factor", "support_fraction", "stance_s", "swing_s", "body_contact_fraction"})
        m.undefined[key] = why;
    }
  }
  ExplainTheRest(m);
  return m;
}

namespace {

void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  for (char* p = buf; *p; ++p) {
    if (*p == ',') *p = '.';  // a locale with a decimal comma
  }
  out += buf;
}

void AppendString(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

void Key(std::string& out, const char* key, bool first = false) {
  if (!first) out += ",\n";
  out += "  \"";
  out += key;
  out += "\": ";
}

// {"lf": ..., "rf": ..., "lh": ..., "rh": ...} with value(k) appending limb k's value, or null
// when the trial has no gait (water).
template <class Value>
void AppendPerLimb(std::string& out, bool has_gait, Value value) {
  if (!has_gait) {
    out += "null";
    return;
  }
  out += '{';
  for (int k = 0; k < kNumLimbs; ++k) {
    if (k) out += ", ";
    AppendString(out, kLimbNames[k]);
    out += ": ";
    value(k);
  }
  out += '}';
}

}  // namespace

std::string MetricsToJson(const Metrics& m, double sim_time_s, const std::string& status,
                          double real_time_factor) {
  std::string out = "{\n";
  Key(out, "status", true);
  AppendString(out, status);
  Key(out, "sim_time_s");
  AppendNumber(out, sim_time_s);
  Key(out, "distance_m");
  AppendNumber(out, m.distance_m);
  Key(out, "speed_m_s");
  AppendNumber(out, m.speed_m_s);
  Key(out, "speed_bl_s");
  AppendNumber(out, m.speed_bl_s);
  Key(out, "heading_change_deg");
  AppendNumber(out, m.heading_change_deg);
  Key(out, "duty_factor");
  AppendPerLimb(out, m.has_gait, [&](int k) { AppendNumber(out, m.duty_factor[k]); });
  Key(out, "support_fraction");
  if (m.has_gait) {
    out += '{';
    for (int n = 0; n <= 4; ++n) {
      if (n) out += ", ";
      out += '"';
      out += static_cast<char>('0' + n);
      out += "\": ";
      AppendNumber(out, m.support_fraction[n]);
    }
    out += '}';
  } else {
    out += "null";
  }
  // Mean stance and swing durations per limb (s); null in water.
  Key(out, "stance_s");
  AppendPerLimb(out, m.has_gait, [&](int k) { AppendNumber(out, m.stance_s[k]); });
  Key(out, "swing_s");
  AppendPerLimb(out, m.has_gait, [&](int k) { AppendNumber(out, m.swing_s[k]); });
  // Every complete stance / swing phase per limb: durations and start times (s); null in water.
  using Lists = std::array<std::vector<double>, 4>;
  for (const auto& [key, lists] : {std::pair<const char*, const Lists*>{"stance_durations_s", &m.stance_durations_s},
                                   std::pair<const char*, const Lists*>{"swing_durations_s", &m.swing_durations_s},
                                   std::pair<const char*, const Lists*>{"stance_starts_s", &m.stance_starts_s},
                                   std::pair<const char*, const Lists*>{"swing_starts_s", &m.swing_starts_s}}) {
    Key(out, key);
    AppendPerLimb(out, m.has_gait, [&, lists = lists](int k) {
      const std::vector<double>& v = (*lists)[k];
      out += '[';
      for (size_t i = 0; i < v.size(); ++i) {
        if (i) out += ", ";
        AppendNumber(out, v[i]);
      }
      out += ']';
    });
  }
  // Share of the window with head, neck, trunk on the ground; null in water or unrecorded.
  Key(out, "body_contact_fraction");
  if (m.has_gait && std::isfinite(m.body_contact_fraction[0])) {
    out += '{';
    for (size_t p = 0; p < kBodyContactParts.size(); ++p) {
      if (p) out += ", ";
      AppendString(out, kBodyContactParts[p]);
      out += ": ";
      AppendNumber(out, m.body_contact_fraction[p]);
    }
    out += '}';
  } else {
    out += "null";
  }
  Key(out, "upright");
  out += m.upright ? "true" : "false";
  Key(out, "forward");
  out += m.forward ? "true" : "false";
  Key(out, "cost_of_transport");
  AppendNumber(out, m.cost_of_transport);
  Key(out, "muscle_work_J");
  AppendNumber(out, m.muscle_work_J);
  Key(out, "real_time_factor");
  AppendNumber(out, real_time_factor);
  Key(out, "window_start_s");
  AppendNumber(out, m.window_start_s);
  Key(out, "window_end_s");
  AppendNumber(out, m.window_end_s);
  // Why each null metric could not be measured, and which nulls do not apply (docs/metrics.md).
  Metrics explained = m;
  ExplainTheRest(explained);
  Key(out, "undefined");
  out += '{';
  bool first = true;
  for (const auto& [key, why] : explained.undefined) {
    if (!first) out += ", ";
    first = false;
    AppendString(out, key);
    out += ": ";
    AppendString(out, why);
  }
  out += '}';
  Key(out, "not_applicable");
  out += '[';
  for (size_t i = 0; i < m.not_applicable.size(); ++i) {
    if (i) out += ", ";
    AppendString(out, m.not_applicable[i]);
  }
  out += ']';
  out += "\n}";
  return out;
}

std::string MetricText(const Metrics& m, const std::string& key, double value, const char* format) {
  if (std::isfinite(value)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, value);
    return buf;
  }
  const std::string metric = key.substr(0, key.find('.'));
  for (const std::string& k : {key, metric}) {
    const auto it = m.undefined.find(k);
    if (it != m.undefined.end()) return "undefined (" + it->second + ")";
    if (std::find(m.not_applicable.begin(), m.not_applicable.end(), k) != m.not_applicable.end())
      return "not applicable (in water)";
  }
  return "undefined (not finite)";
}

std::string GaitLinesText(const Metrics& m) {
  if (!m.has_gait) return "duty factor, feet down, stance and swing, body on ground: not applicable (in water)\n";
  char buf[256];
  std::string out;
  if (std::isfinite(m.duty_factor[0])) {
    std::snprintf(buf, sizeof buf, "duty factor   lf %.3f  rf %.3f  lh %.3f  rh %.3f\n", m.duty_factor[0],
                  m.duty_factor[1], m.duty_factor[2], m.duty_factor[3]);
    out += buf;
  } else {
    out += "duty factor   " + MetricText(m, "duty_factor", m.duty_factor[0], "%.3f") + "\n";
  }
  if (std::isfinite(m.support_fraction[0])) {
    std::snprintf(buf, sizeof buf, "feet down     0: %.3f  1: %.3f  2: %.3f  3: %.3f  4: %.3f\n", m.support_fraction[0],
                  m.support_fraction[1], m.support_fraction[2], m.support_fraction[3], m.support_fraction[4]);
    out += buf;
  } else {
    out += "feet down     " + MetricText(m, "support_fraction", m.support_fraction[0], "%.3f") + "\n";
  }
  if (std::isfinite(m.body_contact_fraction[0])) {
    std::snprintf(buf, sizeof buf, "body on ground head %.3f  neck %.3f  trunk %.3f (share of the window)\n",
                  m.body_contact_fraction[0], m.body_contact_fraction[1], m.body_contact_fraction[2]);
    out += buf;
  } else {
    out += "body on ground " + MetricText(m, "body_contact_fraction", m.body_contact_fraction[0], "%.3f") + "\n";
  }
  return out;
}

}  // namespace salamander
