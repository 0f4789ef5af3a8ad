// Tests of the cpg oscillator network (salamander_cpg_core; no Simbody).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "cpg/network.hpp"

using namespace salamander::cpg;

namespace {

constexpr double kDt = 1e-3;

double Wrap(double a) {  // to [-pi, pi)
  a = std::fmod(a + kPi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;
}

NetworkOptions AtDrive(double d) {
  NetworkOptions o;
  o.drive_left = o.drive_right = d;
  return o;
}

// Advances tick by tick to T (from the network's current time), calling f after each tick.
void RunTo(Network& n, double T, const std::function<void(const Network&)>& f = nullptr,
         const SensorInput& in = SensorInput{}) {
  if (!n.anchored()) n.Anchor(0.0);
  long k = std::lround(n.time() / kDt);
  const long K = std::lround(T / kDt);
  for (; k < K; ++k) {
    n.Advance((k + 1) * kDt, in);
    if (f) f(n);
  }
}

// Frequency from upward zero crossings of s(t) (linear interpolation between ticks).
double CrossingFrequency(const std::vector<double>& t, const std::vector<double>& s) {
  std::vector<double> up;
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k - 1] < 0 && s[k] >= 0) up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-s[k - 1]) / (s[k] - s[k - 1]));
  if (up.size() < 3) return 0.0;
  return (up.size() - 1) / (up.back() - up.front());
}

struct Rhythm {
  double body_f, limb_f;      // from zero crossings
  double body_amp, limb_amp;  // (max x - min x) / 2
};

Rhythm Measure(double d, double t_settle = 5.0, double window = 20.0) {
  Network n(AtDrive(d), 7);
  RunTo(n, t_settle);
  std::vector<double> t, body, limb;
  double bmax = -1e9, bmin = 1e9, lmax = -1e9, lmin = 1e9;
  RunTo(n, t_settle + window, [&](const Network& m) {
    t.push_back(m.time());
    body.push_back(m.Output(BodyLeft(3)) - m.Output(BodyRight(3)));  // trunk2
    limb.push_back(m.Output(LimbOscillator(0)) - m.Output(LimbOscillator(1)));
    bmax = std::max(bmax, m.Output(BodyLeft(3)));
    bmin = std::min(bmin, m.Output(BodyLeft(3)));
    lmax = std::max(lmax, m.Output(LimbOscillator(0)));
    lmin = std::min(lmin, m.Output(LimbOscillator(0)));
  });
  return {CrossingFrequency(t, body), CrossingFrequency(t, limb), (bmax - bmin) / 2,
          (lmax - lmin) / 2};
}

double MaxWaveError(const Network& n) {  // head leads by body_phase_lag per joint
  double e = 0;
  for (int j = 0; j + 1 < kNumAxial; ++j) {
    e = std::max(e, std::fabs(Wrap(n.Phase(BodyLeft(j)) - n.Phase(BodyLeft(j + 1)) - n.options().body_phase_lag)));
    e = std::max(e, std::fabs(Wrap(n.Phase(BodyRight(j)) - n.Phase(BodyRight(j + 1)) - n.options().body_phase_lag)));
  }
  return e;
}

double MaxLeftRightError(const Network& n) {
  double e = 0;
  for (int j = 0; j < kNumAxial; ++j)
    e = std::max(e, std::fabs(Wrap(n.Phase(BodyLeft(j)) - n.Phase(BodyRight(j)) - kPi)));
  return e;
}

double MaxLimbPatternError(const Network& n) {
  auto ph = [&](int l) { return n.Phase(LimbOscillator(l)); };  // lf, rf, lh, rh
  return std::max({std::fabs(Wrap(ph(0) - ph(3))), std::fabs(Wrap(ph(1) - ph(2))),      // diagonal
                   std::fabs(Wrap(ph(0) - ph(1) - kPi)), std::fabs(Wrap(ph(2) - ph(3) - kPi)),
                   std::fabs(Wrap(ph(0) - ph(2) - kPi)), std::fabs(Wrap(ph(1) - ph(3) - kPi))});
}

}  // namespace

TEST(CpgNetwork, CouplingStructure) {
  Network n(NetworkOptions{}, 1);
  const auto& w = n.weights();
  const auto& phi = n.biases();
  int edges = 0;
  for (int i = 0; i < kNumOscillators; ++i)
    for (int j = 0; j < kNumOscillators; ++j)
      if (w(i, j) != 0) {
        ++edges;
        if (w(j, i) != 0) {
          EXPECT_NEAR(Wrap(phi(i, j) + phi(j, i)), 0.0, 1e-12) << i << "," << j;
        }
      }
  // 52 body-neighbour + 312 long-range same-side (w_body_far: 2 x (14 x 13 - 26)) + 28 left-right
  // + 8 limb-limb + 28 limb->body.
  EXPECT_EQ(edges, 428);
  EXPECT_DOUBLE_EQ(w(BodyLeft(0), BodyLeft(13)), 1.0);                 // w_body_far
  EXPECT_NEAR(phi(BodyLeft(0), BodyLeft(13)), -13 * kTwoPi / 14, 1e-12);  // tail0 lags 13 joints
  EXPECT_NEAR(phi(BodyRight(9), BodyRight(2)), 7 * kTwoPi / 14, 1e-12);
  EXPECT_DOUBLE_EQ(w(BodyLeft(0), BodyRight(5)), 0.0);                 // not across sides
  NetworkOptions near_only;
  near_only.w_body_far = 0;
  Network m(near_only, 1);
  int near_edges = 0;
  for (int i = 0; i < kNumOscillators; ++i)
    for (int j = 0; j < kNumOscillators; ++j) near_edges += m.weights()(i, j) != 0;
  EXPECT_EQ(near_edges, 116);
  EXPECT_DOUBLE_EQ(w(BodyLeft(3), BodyLeft(4)), 10.0);
  EXPECT_DOUBLE_EQ(phi(BodyLeft(3), BodyLeft(4)), -kTwoPi / 14);  // caudal neighbour lags
  EXPECT_DOUBLE_EQ(phi(BodyLeft(4), BodyLeft(3)), kTwoPi / 14);
  EXPECT_DOUBLE_EQ(w(BodyLeft(0), LimbOscillator(0)), 30.0);      // lf -> neck_left
  EXPECT_DOUBLE_EQ(w(BodyLeft(5), LimbOscillator(0)), 30.0);      // lf -> trunk0_left
  EXPECT_DOUBLE_EQ(w(BodyLeft(6), LimbOscillator(0)), 0.0);       // not tail7
  EXPECT_DOUBLE_EQ(w(BodyLeft(6), LimbOscillator(2)), 30.0);      // lh -> tail7_left
  EXPECT_DOUBLE_EQ(w(BodyRight(13), LimbOscillator(3)), 30.0);    // rh -> tail0_right
  EXPECT_DOUBLE_EQ(w(LimbOscillator(0), BodyLeft(0)), 0.0);       // one way
  EXPECT_DOUBLE_EQ(w(LimbOscillator(0), LimbOscillator(3)), 0.0); // diagonal not coupled
  EXPECT_EQ(OscillatorName(BodyLeft(3)), "trunk2_left");
  EXPECT_EQ(OscillatorName(BodyRight(13)), "tail0_right");
  EXPECT_EQ(OscillatorName(LimbOscillator(3)), "rh");
}

TEST(CpgNetwork, DriveSaturationTable) {
  NetworkOptions o;
  EXPECT_DOUBLE_EQ(o.body.Nu(3.0), 0.9);
  EXPECT_DOUBLE_EQ(o.body.R(3.0), 0.065 * 3 + 0.196);
  EXPECT_DOUBLE_EQ(o.limb.Nu(2.0), 0.4);
  EXPECT_DOUBLE_EQ(o.limb.R(2.0), 0.131 * 3);
  EXPECT_EQ(o.body.Nu(0.999), 0.0);
  EXPECT_EQ(o.body.R(5.001), 0.0);
  EXPECT_EQ(o.limb.R(3.001), 0.0);
  EXPECT_GT(o.limb.R(3.0), 0.0);
  EXPECT_GT(o.body.R(5.0), 0.0);
}

TEST(CpgNetwork, AmplitudeIsCriticallyDamped) {
  // r'' = a (a/4 (R - r) - r') from r = r' = 0: r(t) = R (1 - (1 + a t / 2) exp(-a t / 2)),
  // no overshoot. (A common mis-transcription, r'' = a (a/4 (R - r)) - r', oscillates.)
  NetworkOptions o = AtDrive(4.0);
  o.rtol = 1e-9;
  o.atol = 1e-12;
  Network n(o, 3);
  const double R = o.body.R(4.0), a = o.amplitude_rate;
  double max_err = 0, max_r = 0;
  RunTo(n, 1.0, [&](const Network& m) {
    const double t = m.time();
    const double exact = R * (1 - (1 + a * t / 2) * std::exp(-a * t / 2));
    for (int i = 0; i < kNumBody; ++i) {
      max_err = std::max(max_err, std::fabs(m.Amplitude(i) - exact));
      max_r = std::max(max_r, m.Amplitude(i));
    }
  });
  std::printf("  amplitude: max |r - r_exact| = %.3g over 1 s (R = %.4f)\n", max_err, R);
  EXPECT_LT(max_err, 1e-6);
  EXPECT_LE(max_r, R * (1 + 1e-9));
  RunTo(n, 3.0);  // settled: R (1 - 31 exp(-30)) = R to 1e-11
  EXPECT_NEAR(n.Amplitude(BodyLeft(0)), R, 1e-9);
  EXPECT_NEAR(n.Amplitude(LimbOscillator(0)), 0.0, 1e-15);  // limbs off at d = 4
}

TEST(CpgNetwork, FrequencyAndAmplitudeFollowTheDrive) {
  NetworkOptions o;
  double worst_f = 0, worst_a = 0;
  for (double d : {1.0, 1.5, 2.0, 2.5, 3.0}) {  // stepping: everything at the limb frequency
    const double nu = o.limb.Nu(d);
    const Rhythm m = Measure(d, 5.0, std::max(20.0, 4.0 / nu));
    std::printf("  d=%.2f stepping: nu_limb %.4f Hz  body %.6f  limbs %.6f (rel err %.2g, %.2g) | amp body %.5f (R %.5f)  limb %.5f (R %.5f)\n",
                d, nu, m.body_f, m.limb_f, m.body_f / nu - 1, m.limb_f / nu - 1, m.body_amp, o.body.R(d), m.limb_amp, o.limb.R(d));
    EXPECT_NEAR(m.limb_f, nu, 0.01 * nu) << "d=" << d;
    EXPECT_NEAR(m.body_f, nu, 0.01 * nu) << "d=" << d;  // body entrained by the limbs
    EXPECT_NEAR(m.body_amp, o.body.R(d), 0.01 * o.body.R(d)) << "d=" << d;
    EXPECT_NEAR(m.limb_amp, o.limb.R(d), 0.01 * o.limb.R(d)) << "d=" << d;
    worst_f = std::max({worst_f, std::fabs(m.limb_f / nu - 1), std::fabs(m.body_f / nu - 1)});
    worst_a = std::max({worst_a, std::fabs(m.body_amp / o.body.R(d) - 1), std::fabs(m.limb_amp / o.limb.R(d) - 1)});
  }
  for (double d : {3.01, 3.5, 4.0, 4.5, 5.0}) {  // swimming: body frequency, limbs off
    const double nu = o.body.Nu(d);
    const Rhythm m = Measure(d, 5.0, 20.0);
    std::printf("  d=%.2f swimming: nu_body %.4f Hz  body %.6f (rel err %.2g) | amp body %.5f (R %.5f)  limb %.3g\n", d,
                nu, m.body_f, m.body_f / nu - 1, m.body_amp, o.body.R(d), m.limb_amp);
    EXPECT_NEAR(m.body_f, nu, 0.01 * nu) << "d=" << d;
    EXPECT_NEAR(m.body_amp, o.body.R(d), 0.01 * o.body.R(d)) << "d=" << d;
    EXPECT_EQ(m.limb_amp, 0.0) << "d=" << d;
    worst_f = std::max(worst_f, std::fabs(m.body_f / nu - 1));
    worst_a = std::max(worst_a, std::fabs(m.body_amp / o.body.R(d) - 1));
  }
  std::printf("  worst relative error: frequency %.3g, amplitude %.3g\n", worst_f, worst_a);
}

TEST(CpgNetwork, SaturationTurnsOscillatorsOff) {
  for (double d : {0.0, 0.5, 0.999, 5.001, 5.5, 6.0}) {
    Network n(AtDrive(d), 11);
    const auto y0 = n.state();
    RunTo(n, 5.0);
    for (int i = 0; i < kNumOscillators; ++i) {
      EXPECT_EQ(n.Amplitude(i), 0.0) << "d=" << d << " " << OscillatorName(i);
      EXPECT_EQ(n.Output(i), 0.0);
      EXPECT_NEAR(n.Phase(i), y0[i], 1e-12) << "nu = 0 and no coupling: phases stand still";
    }
  }
  for (double d : {3.001, 4.0, 5.0}) {  // limbs off, body on
    Network n(AtDrive(d), 11);
    RunTo(n, 5.0);
    for (int l = 0; l < kNumLimbs; ++l) EXPECT_EQ(n.Amplitude(LimbOscillator(l)), 0.0) << "d=" << d;
    for (int i = 0; i < kNumBody; ++i) EXPECT_NEAR(n.Amplitude(i), n.options().body.R(d), 1e-6);
  }
  // Switching off from a running rhythm: the amplitudes decay to zero.
  NetworkOptions o = AtDrive(2.0);
  o.ramp_start_s = 2.0;
  o.ramp_end_s = 2.001;
  o.ramp_to = 6.0;
  Network n(o, 5);
  RunTo(n, 5.0);
  for (int i = 0; i < kNumOscillators; ++i) EXPECT_LT(std::fabs(n.Amplitude(i)), 1e-6);
}

TEST(CpgNetwork, DriveRampFromSteppingToSwimming) {
  NetworkOptions o = AtDrive(2.0);
  o.ramp_start_s = 2.0;
  o.ramp_end_s = 6.0;
  o.ramp_to = 4.0;
  Network n(o, 2);
  EXPECT_DOUBLE_EQ(n.Drive(true, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(n.Drive(false, 4.0), 3.0);
  EXPECT_DOUBLE_EQ(n.Drive(true, 7.0), 4.0);
  RunTo(n, 3.0);
  EXPECT_NEAR(n.Amplitude(LimbOscillator(0)), o.limb.R(2.5), 0.02);  // stepping, limbs on
  RunTo(n, 10.0);
  for (int l = 0; l < kNumLimbs; ++l) EXPECT_LT(std::fabs(n.Amplitude(LimbOscillator(l))), 1e-6);
  EXPECT_NEAR(n.Amplitude(BodyLeft(0)), o.body.R(4.0), 1e-6);
  // After the ramp the body swims with the travelling wave (drive 4; see the wave test's times).
  std::vector<double> t, s;
  RunTo(n, 20.0, [&](const Network& m) {
    t.push_back(m.time());
    s.push_back(m.Output(BodyLeft(3)) - m.Output(BodyRight(3)));
  });
  EXPECT_NEAR(CrossingFrequency(t, s), o.body.Nu(4.0), 0.01 * o.body.Nu(4.0));
  EXPECT_LT(MaxWaveError(n), 0.05);
}

TEST(CpgNetwork, LeftRightAndLimbPatternsLockWithin5s) {
  double worst_lr_swim = 0, worst_lr_step = 0, worst_limb = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Network swim(AtDrive(4.0), seed);
    RunTo(swim, 5.0);
    worst_lr_swim = std::max(worst_lr_swim, MaxLeftRightError(swim));
    EXPECT_LT(MaxLeftRightError(swim), 0.05) << "seed " << seed;
    EXPECT_LT(MaxWaveError(swim), 0.05) << "seed " << seed;

    Network step(AtDrive(2.0), seed);
    RunTo(step, 5.0);
    worst_lr_step = std::max(worst_lr_step, MaxLeftRightError(step));
    worst_limb = std::max(worst_limb, MaxLimbPatternError(step));
    EXPECT_LT(MaxLeftRightError(step), 0.05) << "seed " << seed;
    EXPECT_LT(MaxLimbPatternError(step), 0.05) << "seed " << seed;
  }
  std::printf("  20 seeds at t = 5 s: left-right error %.3g rad (d=4), %.3g rad (d=2); limb pattern %.3g rad (d=2)\n",
              worst_lr_swim, worst_lr_step, worst_limb);
}

TEST(CpgNetwork, TravellingWaveHeadLeads) {
  // With the nearest-neighbour chain alone (w_body_far = 0) the wave relaxes at the chain's first
  // Laplacian mode, w_body R 2 (1 - cos(pi/14)) = 0.229 /s at d = 4: 0.36 rad after 5 s for the
  // worst of 20 seeds. The long-range same-side couplings (w_body_far = 1, biases consistent with
  // the chain) raise the slowest rate to R (14 w_far + (w_body - w_far) 2 (1 - cos(pi/14))) =
  // 6.6 /s at d = 4 (complete graph + chain, docs/cpg.md) and every
  // seed locks within 5 s. Asserted at t = 5 s for d = 3.01, 4 and 5: wave (head leads by
  // 2 pi / 14 per joint) and left-right antiphase within 0.05 rad.
  double worst5 = 0, latest = 0;
  for (double d : {3.01, 4.0, 5.0}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Network n(AtDrive(d), seed);
      double locked_at = -1;
      RunTo(n, 5.0, [&](const Network& m) {
        if (MaxWaveError(m) < 0.05 && MaxLeftRightError(m) < 0.05) {
          if (locked_at < 0) locked_at = m.time();
        } else {
          locked_at = -1;
        }
      });
      worst5 = std::max(worst5, MaxWaveError(n));
      latest = std::max(latest, locked_at < 0 ? 99.0 : locked_at);
      EXPECT_LT(MaxWaveError(n), 0.05) << "d=" << d << " seed " << seed;
      EXPECT_LT(MaxLeftRightError(n), 0.05) << "d=" << d << " seed " << seed;
      // Direction: the head leads (neck ahead of trunk4 by +2 pi / 14).
      EXPECT_NEAR(Wrap(n.Phase(BodyLeft(0)) - n.Phase(BodyLeft(1))), kTwoPi / 14, 0.05);
    }
  }
  std::printf("  wave (20 seeds, d=3.01, 4, 5): max error %.3g rad at 5 s; locked (wave and left-right < 0.05 rad for good) by %.2f s\n",
              worst5, latest);
  // The nearest-neighbour chain alone is the slow case the long-range couplings fix.
  NetworkOptions chain = AtDrive(4.0);
  chain.w_body_far = 0;
  double worst_chain = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Network n(chain, seed);
    RunTo(n, 5.0);
    worst_chain = std::max(worst_chain, MaxWaveError(n));
  }
  std::printf("  nearest-neighbour chain only (w_body_far = 0): max wave error %.3g rad at 5 s\n", worst_chain);
  EXPECT_GT(worst_chain, 0.05);
}

TEST(CpgNetwork, SteppingIsAStandingWaveWithTrunkAndTailInAntiphase) {
  // Reference couplings (nearest neighbours only, w_body_far = 0): a standing-wave-like S, each
  // girdle region bending nearly as one (spread < 0.5 rad). The default long-range couplings
  // (w_body_far = 1, travelling-wave biases) bend each region further toward the wave: spread
  // 0.79 rad (docs/cpg.md); trunk and tail stay in antiphase.
  for (double far : {0.0, 1.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      NetworkOptions o = AtDrive(2.0);
      o.w_body_far = far;
      Network n(o, seed);
      RunTo(n, 5.0);
      // Trunk (fore girdle) and tail (hind girdle) in antiphase, via lf/lh antiphase.
      EXPECT_NEAR(std::fabs(Wrap(n.Phase(BodyLeft(3)) - n.Phase(BodyLeft(9)))), kPi, far > 0 ? 0.15 : 0.1);
      double spread = 0;
      for (int j = 1; j < kNumForeGirdle; ++j)
        spread = std::max(spread, std::fabs(Wrap(n.Phase(BodyLeft(j)) - n.Phase(BodyLeft(0)))));
      EXPECT_LT(spread, far > 0 ? 0.9 : 0.5);
      // Body left side antiphase to the ipsilateral limb (limb_body_phase_bias = pi).
      EXPECT_NEAR(std::fabs(Wrap(n.Phase(LimbOscillator(0)) - n.Phase(BodyLeft(3)))), kPi, 0.3);
      if (seed == 1)
        std::printf("  stepping d=2, w_body_far %g: trunk2-tail4 %.3f rad, neck..trunk0 spread %.3f rad, lf-trunk2_left %.3f rad\n",
                    far, Wrap(n.Phase(BodyLeft(3)) - n.Phase(BodyLeft(9))), spread,
                    Wrap(n.Phase(LimbOscillator(0)) - n.Phase(BodyLeft(3))));
    }
  }
}

TEST(CpgNetwork, Determinism) {
  Network a(AtDrive(2.5), 42), b(AtDrive(2.5), 42), c(AtDrive(2.5), 43);
  EXPECT_EQ(std::memcmp(a.state().data(), b.state().data(), sizeof(double) * kNumStates), 0);
  EXPECT_NE(a.Phase(0), c.Phase(0));
  for (int i = 0; i < kNumOscillators; ++i) {
    EXPECT_GE(a.Phase(i), 0.0);
    EXPECT_LT(a.Phase(i), kTwoPi);
    EXPECT_EQ(a.Amplitude(i), 0.0);
  }
  RunTo(a, 2.0);
  RunTo(b, 2.0);
  RunTo(c, 2.0);
  EXPECT_EQ(std::memcmp(a.state().data(), b.state().data(), sizeof(double) * kNumStates), 0);
  EXPECT_NE(std::memcmp(a.state().data(), c.state().data(), sizeof(double) * kNumStates), 0);
  a.Reset();
  Network fresh(AtDrive(2.5), 42);
  EXPECT_EQ(std::memcmp(a.state().data(), fresh.state().data(), sizeof(double) * kNumStates), 0);
}

namespace {
// Runs to 3 s uninterrupted and, from a snapshot at 1.5 s restored into another network, to 3 s;
// returns the largest state difference.
double SaveRestoreDifference(NetworkOptions o) {
  Network a(o, 9);
  RunTo(a, 1.5);
  const auto snap = a.Save();
  RunTo(a, 3.0);
  Network b(o, 1234);  // different seed: everything must come from the snapshot
  b.Restore(snap);
  EXPECT_DOUBLE_EQ(b.time(), 1.5);
  RunTo(b, 3.0);
  double diff = 0;
  for (int i = 0; i < kNumStates; ++i) diff = std::max(diff, std::fabs(a.state()[i] - b.state()[i]));
  // A restored run is itself reproducible bit for bit.
  Network c(o, 77);
  c.Restore(snap);
  RunTo(c, 3.0);
  EXPECT_EQ(std::memcmp(b.state().data(), c.state().data(), sizeof(double) * kNumStates), 0);
  return diff;
}
}  // namespace

TEST(CpgNetwork, SaveRestoreContinuesToTolerance) {
  // Default (one CVODE run, restore = CVodeReInit at the snapshot): agreement to the tolerance.
  NetworkOptions o = AtDrive(2.5);
  const double diff = SaveRestoreDifference(o);
  std::printf("  save/restore (default): max |state difference| after 1.5 s = %.3g\n", diff);
  EXPECT_GT(diff, 0.0);  // documents that it is not bit-identical
  EXPECT_LT(diff, 1e-4);
}

TEST(CpgNetwork, SaveRestoreBitIdenticalWithRestartEachTick) {
  NetworkOptions o = AtDrive(2.5);
  o.restart_each_tick = true;
  EXPECT_EQ(SaveRestoreDifference(o), 0.0);
}

TEST(CpgNetwork, RestoreRejectsMalformedState) {
  Network n(NetworkOptions{}, 1);
  auto s = n.Save();
  EXPECT_THROW(n.Restore(std::vector<std::uint8_t>(s.begin(), s.end() - 1)), std::invalid_argument);
  auto bad = s;
  bad[0] ^= 0xff;
  EXPECT_THROW(n.Restore(bad), std::invalid_argument);
  auto nan = s;
  const double q = std::nan("");
  std::memcpy(nan.data() + nan.size() - sizeof(double), &q, sizeof q);
  EXPECT_THROW(n.Restore(nan), std::invalid_argument);
  EXPECT_NO_THROW(n.Restore(s));
}

TEST(CpgNetwork, BdfAgreesWithAdams) {
  NetworkOptions adams = AtDrive(2.5), bdf = AtDrive(2.5);
  bdf.integrator = Integrator::kBdf;
  Network a(adams, 4), b(bdf, 4);
  RunTo(a, 3.0);
  RunTo(b, 3.0);
  double diff = 0;
  for (int i = 0; i < kNumStates; ++i) diff = std::max(diff, std::fabs(a.state()[i] - b.state()[i]));
  std::printf("  Adams vs BDF after 3 s: max |state difference| = %.3g (steps %ld vs %ld)\n", diff,
              a.total_steps(), b.total_steps());
  EXPECT_LT(diff, 1e-3);
}

TEST(CpgNetwork, AdvanceLandsExactlyOnTheTick) {
  Network n(AtDrive(3.0), 1);
  n.Anchor(0.25);
  n.Advance(0.25 + kDt, SensorInput{});
  EXPECT_EQ(n.time(), 0.25 + kDt);
  EXPECT_THROW(n.Advance(0.2, SensorInput{}), std::invalid_argument);
}

TEST(CpgNetwork, CvodeFailureNamesTheFlagAndTime) {
  NetworkOptions o = AtDrive(3.0);
  o.max_steps = 1;
  o.rtol = 1e-14;
  o.atol = 1e-14;
  Network n(o, 1);
  std::string what;
  try {
    RunTo(n, 1.0);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  std::printf("  failure message: %s\n", what.c_str());
  EXPECT_NE(what.find("CV_TOO_MUCH_WORK"), std::string::npos) << what;
  EXPECT_NE(what.find("t = "), std::string::npos) << what;
  // Further steps are refused until Reset() or Restore().
  EXPECT_THROW(n.Advance(n.time() + 1.0, SensorInput{}), std::runtime_error);

  NetworkOptions z = AtDrive(3.0);
  z.rtol = 0;
  z.atol = 0;  // zero error weights: CVODE rejects the tolerances
  Network m(z, 1);
  what.clear();
  try {
    RunTo(m, 0.01);
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  std::printf("  failure message: %s\n", what.c_str());
  EXPECT_NE(what.find("CV_"), std::string::npos) << what;
}

TEST(CpgNetwork, ContactFeedbackBrakesTheSwingPhase) {
  NetworkOptions plain = AtDrive(2.0), fb = AtDrive(2.0);
  fb.feedback = Feedback::kContact;
  fb.feedback_gain = 20.0;
  SensorInput loaded;
  loaded.foot_down = {1, 1, 1, 1};
  Network a(plain, 3), b(fb, 3);
  const double t0 = a.Phase(LimbOscillator(0));
  RunTo(a, 5.0, nullptr, loaded);
  RunTo(b, 5.0, nullptr, loaded);
  const double adv_plain = a.Phase(LimbOscillator(0)) - t0;
  const double adv_fb = b.Phase(LimbOscillator(0)) - t0;
  EXPECT_NEAR(adv_plain / (kTwoPi * 5.0), plain.limb.Nu(2.0), 0.05);
  EXPECT_LT(adv_fb, 0.5 * adv_plain);  // 2 pi nu = 2.5 rad/s < k: the loaded limb stalls
  for (double v : b.state()) EXPECT_TRUE(std::isfinite(v));
}

TEST(CpgNetwork, StretchFeedbackIsFiniteAndActsOnPhases) {
  NetworkOptions fb = AtDrive(4.0);
  fb.feedback = Feedback::kStretch;
  fb.feedback_gain = 5.0;
  SensorInput bent;
  bent.axial_angle_rad.fill(0.3);
  Network a(AtDrive(4.0), 3), b(fb, 3);
  a.Anchor(0.0);
  b.Anchor(0.0);
  double max_diff = 0;  // the feedback wobbles the phase within each cycle
  for (long k = 0; k < 2000; ++k) {
    a.Advance((k + 1) * kDt, bent);
    b.Advance((k + 1) * kDt, bent);
    max_diff = std::max(max_diff, std::fabs(a.Phase(BodyLeft(3)) - b.Phase(BodyLeft(3))));
  }
  EXPECT_GT(max_diff, 1e-2);
  for (double v : b.state()) EXPECT_TRUE(std::isfinite(v));
}

namespace {
// A network in which only the left-right pairs are coupled (w_contra = w), at drive 4 (limbs off),
// started at r = R, r' = 0 (constant amplitude) with the pair phase differences eps0[k] =
// theta_right - theta_left - pi. Each pair then obeys eps' = -2 R w sin(eps):
// tan(eps / 2) = tan(eps0 / 2) exp(-2 R w t).
std::unique_ptr<Network> TwoOscillatorPairs(double w, double rtol, const std::vector<double>& eps0) {
  NetworkOptions o = AtDrive(4.0);
  o.w_body = o.w_body_far = o.w_limb = o.w_limb_body = 0.0;
  o.w_contra = w;
  o.rtol = rtol;
  auto n = std::make_unique<Network>(o, 1);
  auto bytes = n->Save();
  std::array<double, kNumStates> y{};
  const double R = o.body.R(4.0);
  for (int k = 0; k < kNumAxial; ++k) {
    y[BodyLeft(k)] = 0.3 * k;
    y[BodyRight(k)] = 0.3 * k + kPi + eps0[k];
    y[kNumOscillators + BodyLeft(k)] = R;
    y[kNumOscillators + BodyRight(k)] = R;
  }
  std::memcpy(bytes.data() + bytes.size() - sizeof(double) * kNumStates, y.data(), sizeof(double) * kNumStates);
  std::uint32_t anchored = 1;
  std::memcpy(bytes.data() + 3 * sizeof(std::uint32_t), &anchored, sizeof anchored);
  n->Restore(bytes);
  return n;
}
}  // namespace

TEST(CpgNetwork, CvodeAccuracyTwoCoupledOscillators) {
  const double w = 1.0, R = NetworkOptions{}.body.R(4.0);
  std::vector<double> eps0;
  for (int k = 0; k < kNumAxial; ++k) eps0.push_back(-3.0 + 6.0 * k / (kNumAxial - 1));  // -3 .. 3 rad
  const double rtol = NetworkOptions{}.rtol, atol = NetworkOptions{}.atol;
  const double tol = rtol * 1.0 + atol;  // the phases' error scale (1 rad)
  auto a = TwoOscillatorPairs(w, rtol, eps0);
  auto b = TwoOscillatorPairs(w, rtol / 10, eps0);
  double err = 0, err_tight = 0, change = 0;
  std::vector<double> ea(kNumAxial), eb(kNumAxial);
  for (long k = 0; k < 3000; ++k) {  // 3 s: 2 R w t = 2.7, eps falls by e^-2.7
    const double t = (k + 1) * kDt;
    a->Advance(t, SensorInput{});
    b->Advance(t, SensorInput{});
    for (int j = 0; j < kNumAxial; ++j) {
      const double exact = 2 * std::atan(std::tan(eps0[j] / 2) * std::exp(-2 * R * w * t));
      const double na = Wrap(a->Phase(BodyRight(j)) - a->Phase(BodyLeft(j)) - kPi);
      const double nb = Wrap(b->Phase(BodyRight(j)) - b->Phase(BodyLeft(j)) - kPi);
      err = std::max(err, std::fabs(na - exact));
      err_tight = std::max(err_tight, std::fabs(nb - exact));
      change = std::max(change, std::fabs(na - nb));
      EXPECT_EQ(a->Amplitude(BodyLeft(j)), R);  // constant amplitude
    }
  }
  std::printf("  two coupled oscillators (w = %g, R = %.3f, 3 s, 14 pairs): max |eps - exact| = %.3g (rtol %.0e), %.3g (rtol %.0e); change %.3g; tolerance %.3g\n",
              w, R, err, rtol, err_tight, rtol / 10, change, tol);
  EXPECT_LT(err, tol);
  EXPECT_LT(err_tight, tol);
  EXPECT_LT(change, tol);
}

TEST(CpgNetwork, CvodeAccuracyAmplitudeStepResponse) {
  // r(t) = R (1 - (1 + a t / 2) exp(-a t / 2)) at the default tolerances; tol = rtol R + atol.
  double err[2] = {0, 0}, change = 0;
  const NetworkOptions def = AtDrive(4.0);
  const double R = def.body.R(4.0), a = def.amplitude_rate;
  NetworkOptions tight = def;
  tight.rtol = def.rtol / 10;
  Network n(def, 3), m(tight, 3);
  n.Anchor(0.0);
  m.Anchor(0.0);
  for (long k = 0; k < 2000; ++k) {
    const double t = (k + 1) * kDt;
    n.Advance(t, SensorInput{});
    m.Advance(t, SensorInput{});
    const double exact = R * (1 - (1 + a * t / 2) * std::exp(-a * t / 2));
    for (int i = 0; i < kNumBody; ++i) {
      err[0] = std::max(err[0], std::fabs(n.Amplitude(i) - exact));
      err[1] = std::max(err[1], std::fabs(m.Amplitude(i) - exact));
      change = std::max(change, std::fabs(n.Amplitude(i) - m.Amplitude(i)));
    }
  }
  const double tol = def.rtol * R + def.atol;
  std::printf("  amplitude step (R = %.3f, 2 s): max |r - exact| = %.3g (rtol %.0e), %.3g (rtol %.0e); change %.3g; tolerance %.3g\n",
              R, err[0], def.rtol, err[1], tight.rtol, change, tol);
  EXPECT_LT(err[0], tol);
  EXPECT_LT(err[1], tol);
  EXPECT_LT(change, tol);
}

TEST(CpgNetwork, ContactFeedbackShiftsTheLimbPhaseLag) {
  // Only the left fore foot is loaded: with contact feedback its swing is braked and the locked
  // limb pattern shifts; the lag lf - rf (pi without feedback) moves by >= 0.1 rad.
  SensorInput lf_down;
  lf_down.foot_down = {1, 0, 0, 0};
  auto lag = [&](double k) {
    NetworkOptions o = AtDrive(2.0);
    o.feedback = Feedback::kContact;
    o.feedback_gain = k;
    Network n(o, 3);
    RunTo(n, 8.0, nullptr, lf_down);
    // Mean over one cycle (the braking is periodic, so the lag oscillates within a cycle).
    double sum = 0;
    int cnt = 0;
    RunTo(n, 8.0 + 1.0 / o.limb.Nu(2.0), [&](const Network& m) {
      sum += Wrap(m.Phase(LimbOscillator(0)) - m.Phase(LimbOscillator(1)));
      ++cnt;
    }, lf_down);
    return sum / cnt;
  };
  const double off = lag(0.0), on = lag(5.0);
  std::printf("  lf - rf lag: feedback off %.4f rad, contact feedback (k = 5, lf loaded) %.4f rad, difference %.4f rad\n",
              off, on, std::fabs(Wrap(on - off)));
  EXPECT_NEAR(std::fabs(off), kPi, 0.01);
  EXPECT_GE(std::fabs(Wrap(on - off)), 0.1);
}
