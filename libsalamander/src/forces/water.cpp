#include "forces/water.hpp"

#include <cmath>

namespace salamander::forces {

using namespace SimTK;

Vec3 Water::Drag(const State& s, size_t seg) const {
  const MobilizedBody& b = body_.segments[seg];
  const Rotation& R = b.getBodyRotation(s);
  const double rho = model_.water_density;
  if (body::IsAxial(seg)) {
    // Elliptic cylinder: axial area pi w h / 4, lateral L h, vertical L w.
    const Vec3 v = ~R * b.findStationVelocityInGround(s, Vec3(0));
    const body::AxialGeom& g = body_.axial[seg];
    const double L = g.length, w = 2 * g.a, h = 2 * g.b;
    const Vec3 area(M_PI * w * h / 4, L * h, L * w);
    const Vec3 coef(model_.drag_along, model_.drag_across, model_.drag_across);
    Vec3 f;
    for (int k = 0; k < 3; ++k) f[k] = -0.5 * rho * coef[k] * area[k] * v[k] * std::abs(v[k]);
    return R * f;
  }
  // Leg cylinder: along its axis and across it.
  const body::LegGeom& g = body_.legs[body::LimbOf(seg)];
  const bool thigh = body::IsThigh(seg);
  const double L = thigh ? g.thigh_len : g.shank_len, d = 2 * g.radius;
  const UnitVec3& dir = thigh ? g.thigh_dir : g.shank_dir;
  const Vec3 centre = Vec3(dir) * (L / 2);
  const Vec3 v = ~R * b.findStationVelocityInGround(s, centre);
  const double va = dot(v, Vec3(dir));
  const Vec3 vc = v - va * Vec3(dir);
  const Vec3 f = -0.5 * rho * model_.drag_along * (M_PI * d * d / 4) * va * std::abs(va) * Vec3(dir) -
                 0.5 * rho * model_.drag_across * (L * d) * vc.norm() * vc;
  return R * f;
}

void Water::Apply(const State& s, Vector_<SpatialVec>& body_forces, Vector&) const {
  for (size_t i = 0; i < body_.segments.size(); ++i) {
    const MobilizedBody& b = body_.segments[i];
    const Vec3 station = body_.SegmentCentreStation(i);
    b.applyForceToBodyPoint(s, station, Drag(s, i), body_forces);
    // Buoyancy (DESIGN 17): the displaced water's weight, m g / relative_density, at the
    // segment's centre of volume (uniform density: its centre of mass), for the trunk raised by
    // the lung offset along the dorsal axis. Scaled with gravity (none when a test turned it off).
    const double g = gravity_.getMagnitude(s);
    if (g > 0) {
      const bool lungs = model_.lung_offset > 0 && i >= body::kFirstTrunk && i <= body::kLastTrunk;
      b.applyForceToBodyPoint(s, lungs ? station + Vec3(0, 0, model_.lung_offset) : station,
                              Vec3(0, 0, b.getBodyMass(s) * g / model_.relative_density), body_forces);
    }
  }
}

}  // namespace salamander::forces
