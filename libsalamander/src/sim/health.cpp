#include "sim/health.hpp"

#include <cmath>
#include <algorithm>
#include <cstdio>

#include "salamander/simulation.hpp"

namespace salamander::sim {

using namespace SimTK;

double MaxContactDepth(const HealthLimits& limits) {
  return std::pow(100 * limits.total_mass_kg * body::kGravity / limits.contact_stiffness, 2.0 / 3.0);
}

std::string CheckHealth(const body::BodyTree& body, const MultibodySystem& system,
                 const SimbodyMatterSubsystem& matter, const State& s,
                 const std::vector<std::string>& segment_names, const HealthLimits& limits) {
  char buf[256];
  // Non-finite coordinates or speeds: name the segment whose mobilizer holds them.
  for (size_t b = 0; b < body.segments.size(); ++b) {
    const MobilizedBody& mb = body.segments[b];
    const int q0 = mb.getFirstQIndex(s), nq = mb.getNumQ(s);
    const int u0 = mb.getFirstUIndex(s), nu = mb.getNumU(s);
    bool bad = false;
    for (int i = q0; i < q0 + nq; ++i) bad |= !std::isfinite(s.getQ()[i]);
    for (int i = u0; i < u0 + nu; ++i) bad |= !std::isfinite(s.getU()[i]);
    if (bad) {
      std::snprintf(buf, sizeof buf,
                    "t=%.6f s: non-finite state at segment %s (its joint with the parent); the trial diverged",
                    s.getTime(), segment_names[b].c_str());
      throw DivergenceError(buf);
    }
  }
  system.realize(s, Stage::Velocity);
  const double ke = matter.calcKineticEnergy(s);
  const double limit = 100 * limits.total_mass_kg * body::kGravity * body.Length();
  if (!(ke <= limit)) {
    // Name the fastest segment: where the energy went.
    size_t fastest = 0;
    double vmax = -1;
    for (size_t b = 0; b < body.segments.size(); ++b) {
      const double v = body.segments[b].findStationVelocityInGround(s, body.SegmentCentreStation(b)).norm();
      if (v > vmax) {
        vmax = v;
        fastest = b;
      }
    }
    std::snprintf(buf, sizeof buf,
                  "t=%.6f s: kinetic energy %.3g J exceeds 100 m g L = %.3g J (fastest segment %s at "
                  "%.3g m/s); the trial diverged",
                  s.getTime(), ke, limit, segment_names[fastest].c_str(), vmax);
    throw DivergenceError(buf);
  }
  if (limits.on_ground) {
    const double limit_depth = MaxContactDepth(limits);
    for (const body::ContactPoint& c : body.contacts) {
      Vec3 point;
      const double depth = c.shape.Lowest(body.Mobod(c).getBodyTransform(s), &point);
      if (depth > limit_depth) {
        std::snprintf(buf, sizeof buf,
                      "t=%.6f s: contact %s is %.2f mm deep, deeper than the ground law allows "
                      "(%.3g mm carries 100 body weights); the trial diverged",
                      s.getTime(), c.name.c_str(), depth * 1e3, limit_depth * 1e3);
        throw DivergenceError(buf);
      }
    }
  }
  // A fall: a trunk segment's dorsal axis below the horizontal.
  for (size_t i = body::kFirstTrunk; i <= body::kLastTrunk; ++i) {
    const double dz = body.segments[i].getBodyRotation(s).asMat33()(2, 2);
    if (dz < 0) {
      std::snprintf(buf, sizeof buf, "t=%.6f s: segment %s tilted %.1f deg from upright (past 90 deg): the animal fell",
                    s.getTime(), segment_names[i].c_str(), std::acos(std::max(-1.0, dz)) * 180 / M_PI);
      return buf;
    }
  }
  return "";
}

}  // namespace salamander::sim
