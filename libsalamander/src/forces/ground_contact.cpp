#include "forces/ground_contact.hpp"

#include <algorithm>
#include <cmath>

namespace salamander::forces {

using namespace SimTK;

bool GroundContact::ContactForce(const State& s, size_t ci, Vec3* point, Vec3* force) const {
  const body::ContactPoint& c = body_.contacts[ci];
  const MobilizedBody& b = body_.Mobod(c);
  Vec3 cp;
  const double depth = c.shape.Lowest(b.getBodyTransform(s), &cp);
  if (depth <= 0) return false;
  const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, cp));
  const double fn = std::max(0.0, model_.contact_stiffness * std::pow(depth, 1.5) *
                                      (1 - 1.5 * model_.contact_dissipation * v[2]));
  Vec3 f(0, 0, fn);
  if (elastic_) {
    // Spring-damper to the anchor, capped at mu F_n (the anchor slides after the step).
    const Vector& A = slots_.Anchors(s);
    const double ax = std::isfinite(A[2 * ci]) ? A[2 * ci] : cp[0];
    const double ay = std::isfinite(A[2 * ci + 1]) ? A[2 * ci + 1] : cp[1];
    double fx = -model_.friction_stiffness * (cp[0] - ax) - model_.friction_damping * v[0];
    double fy = -model_.friction_stiffness * (cp[1] - ay) - model_.friction_damping * v[1];
    const double ft = std::sqrt(fx * fx + fy * fy), lim = c.mu * fn;
    if (ft > lim) {
      fx *= lim / ft;
      fy *= lim / ft;
    }
    f[0] = fx;
    f[1] = fy;
  } else {
    const double vt = std::sqrt(v[0] * v[0] + v[1] * v[1]);
    const double scale = c.mu * fn / std::max(vt, model_.transition_velocity);
    f[0] = -scale * v[0];
    f[1] = -scale * v[1];
  }
  *point = cp;
  *force = f;
  return true;
}

void GroundContact::UpdateAnchors(const State& s, Vector& next) const {
  const Vector& A = slots_.Anchors(s);
  for (size_t ci = 0; ci < body_.contacts.size(); ++ci) {
    const int ix = static_cast<int>(2 * ci), iy = ix + 1;
    Vec3 p, f;
    if (!ContactForce(s, ci, &p, &f)) {
      next[ix] = next[iy] = NaN;
      continue;
    }
    double ax = std::isfinite(A[ix]) ? A[ix] : p[0], ay = std::isfinite(A[iy]) ? A[iy] : p[1];
    const double dx = p[0] - ax, dy = p[1] - ay, d = std::sqrt(dx * dx + dy * dy);
    const double dmax = body_.contacts[ci].mu * f[2] / model_.friction_stiffness;
    if (d > dmax) {
      ax = p[0] - dx * dmax / d;
      ay = p[1] - dy * dmax / d;
    }
    next[ix] = ax;
    next[iy] = ay;
  }
}

void GroundContact::Apply(const State& s, Vector_<SpatialVec>& body_forces, Vector&) const {
  for (size_t ci = 0; ci < body_.contacts.size(); ++ci) {
    Vec3 p, f;
    if (!ContactForce(s, ci, &p, &f)) continue;
    const MobilizedBody& b = body_.Mobod(body_.contacts[ci]);
    b.applyForceToBodyPoint(s, b.findStationAtGroundPoint(s, p), f, body_forces);
  }
}

}  // namespace salamander::forces
