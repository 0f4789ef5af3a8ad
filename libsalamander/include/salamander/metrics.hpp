#pragma once
/// @file metrics.hpp  The trial metrics: one definition, used by the simulator, the log analysis
/// and the tests. Computed from a vector of Sample only (no Simbody). Definitions: docs/metrics.md.
#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "salamander/sample.hpp"

namespace salamander {

/// A trunk segment counts as upright while the world z-component of its dorsal axis is at
/// least cos(45 deg).
inline constexpr double kUprightMinDorsalZ = 0.70710678118654752440;
/// "forward" needs a mean x-speed over the window of at least this many body lengths per second.
inline constexpr double kForwardMinSpeedBl = 0.1;
/// Tolerance on time comparisons (window edges, cycle boundaries), s.
inline constexpr double kMetricsTimeEps = 1e-9;
/// The ground contact's friction transition velocity v_t of the shipped model, m/s
/// (config/model/salamander.yaml): the default of MetricsOptions::creep_speed_m_s.
inline constexpr double kMetricsDefaultCreepSpeed = 0.01;
/// Below this distance the cost of transport is undefined (NaN), m.
inline constexpr double kMetricsMinDistance = 1e-6;
/// ComputeMetrics refuses samples spanning more cycles than this (a corrupt time or frequency).
inline constexpr double kMetricsMaxCycles = 1e6;

/// What ComputeMetrics needs to know besides the samples.
struct MetricsOptions {
  double cycle_period_s = 0;        ///< gait cycle period T, s; <= 0: unknown, 1 s windows are used
  bool on_ground = true;            ///< false in water: no gait metrics
  double body_length_m = 0.216;     ///< body length used for BL/s, m
  double total_mass_kg = 0.03814;   ///< mass for the cost of transport, kg
  double gravity_m_s2 = 9.81;       ///< |g| for the cost of transport, m/s^2
  double stimulation_end_s = -1;    ///< > 0 (turning trials): heading is taken over the last full
                                    ///< cycle ending at or before this time
  /// The friction transition velocity v_t of the ground contact, m/s (>= 0). Below it a loaded
  /// foot creeps instead of sticking, so a displacement shorter than v_t times its interval could
  /// be creep: it has no direction, and the heading is undefined (docs/metrics.md).
  double creep_speed_m_s = kMetricsDefaultCreepSpeed;
};

/// The metrics of one trial. Doubles that cannot be defined are NaN.
struct Metrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  double window_start_s = 0;   ///< start of the cycle window used by the cycle metrics, s
  double window_end_s = 0;     ///< end of that window, s (samples in [start, end) are counted)
  double distance_m = 0;       ///< horizontal COM displacement, first to last sample, m
  double speed_m_s = kNaN;     ///< horizontal COM displacement over the window / its length, m/s
  double speed_bl_s = kNaN;    ///< speed_m_s / body length, BL/s
  double heading_change_deg = kNaN;  ///< unwrapped direction of locomotion from +x, deg, left > 0
  bool upright = true;         ///< every trunk segment within 45 deg of vertical at every sample
  bool forward = false;        ///< window x-speed >= 0.1 BL/s
  bool has_gait = false;       ///< false in water: duty_factor, support_fraction, stance/swing NaN
  std::array<double, 4> duty_factor{kNaN, kNaN, kNaN, kNaN};  ///< per limb (lf, rf, lh, rh), [0, 1]
  std::array<double, 5> support_fraction{kNaN, kNaN, kNaN, kNaN, kNaN};  ///< n = 0..4 feet down
  std::array<double, 4> stance_s{kNaN, kNaN, kNaN, kNaN};  ///< mean stance duration per limb, s
  std::array<double, 4> swing_s{kNaN, kNaN, kNaN, kNaN};   ///< mean swing duration per limb, s
  /// Per limb, in time order: the duration (s) of every complete stance / swing phase in the
  /// window (the runs that stance_s / swing_s average), and the time of its first sample (s).
  /// Empty in water.
  std::array<std::vector<double>, 4> stance_durations_s;
  std::array<std::vector<double>, 4> swing_durations_s;
  std::array<std::vector<double>, 4> stance_starts_s;
  std::array<std::vector<double>, 4> swing_starts_s;
  /// Share of the window's samples in which the head, the neck and the trunk (any of trunk4..0)
  /// touch the ground (Sample::body_touching), [0, 1]. NaN in water and for samples without
  /// body contact (a log written before 0.2).
  std::array<double, 3> body_contact_fraction{kNaN, kNaN, kNaN};
  double muscle_work_J = 0;    ///< muscle work over the whole trial (last - first cumulative), J
  double cost_of_transport = kNaN;  ///< muscle_work_J / (m g distance_m), dimensionless
  int num_cycles = 0;          ///< full cycles in the window; 0 when the window fell back
  /// Why each metric that is NaN (null in the JSON) could not be measured, by its JSON key
  /// ("speed_m_s", "duty_factor"; "stance_s.lf" for one limb's value): the condition that
  /// failed and its numbers, e.g. "window 1.00–1.00 s is empty: ...".
  std::map<std::string, std::string> undefined;
  /// The JSON keys that are null because they do not apply (in water: the gait and the
  /// ground-contact metrics), in JSON order. A key is in `undefined` or here, never in both.
  std::vector<std::string> not_applicable;
};

/// Names of Metrics::body_contact_fraction's parts, in order.
inline constexpr std::array<const char*, 3> kBodyContactParts = {"head", "neck", "trunk"};

/// Computes the metrics of a trial from its samples (in time order, uniformly spaced).
/// @throws std::invalid_argument if samples is empty, times are not finite and strictly
///         increasing, span more than kMetricsMaxCycles cycles, an option is out of range, or a
///         sample has neither trunk_dorsal_z nor the 7 segments needed to derive it.
Metrics ComputeMetrics(const std::vector<Sample>& samples, const MetricsOptions& options);

/// The stable JSON summary of a trial (keys in docs/metrics.md). Doubles are written with %.17g,
/// non-finite numbers as null; in water (has_gait false) the gait keys (duty_factor,
/// support_fraction, stance_s, swing_s and the per-phase lists) are null. Ends with
/// "undefined" (m.undefined; a metric that is null without a recorded reason gets one saying
/// so) and "not_applicable" (m.not_applicable).
/// The result is bit-identical for identical input and has no trailing newline.
std::string MetricsToJson(const Metrics& m, double sim_time_s, const std::string& status,
                          double real_time_factor);

/// One metric for a text summary: `value` printed with `format` (a printf format of one double,
/// e.g. "%.1f deg"), or, when it is not finite, "undefined (<reason>)" with the reason recorded
/// for `key` (or for its metric: "stance_s" for "stance_s.lf"), or "not applicable (in water)".
std::string MetricText(const Metrics& m, const std::string& key, double value, const char* format);
/// The text summary's gait lines (duty factor, feet down, body on ground; reasons where
/// undefined), or the one "not applicable (in water)" line: salamander-sim's and
/// salamander-analyze's, one wording.
std::string GaitLinesText(const Metrics& m);

}  // namespace salamander
