#pragma once
// The shapes that touch the ground plane z = 0 (DESIGN 6, 16): a sphere fixed on a body (a
// foot), or the rim of one end face of an axial segment's elliptic cylinder. An axial segment
// rests on the ground along the lowest line of its cylinder; the line is held by its two end
// points, each a rim contact, which follow the lowest point of their end face as the segment
// rolls and pitches (the same solid the health checks and LowestZ use).
//
// Both give the surface point lowest in the ground frame and its depth below z = 0; the force
// acts there, on the material point of the body that is there. The depth's rate is that
// point's -v_z (the lowest point of a convex surface moves along it, which does not change the
// depth to first order), so the contact Jacobian is the station Jacobian at that point.
#include <Simbody.h>

#include <cmath>

namespace salamander::step {

struct ContactShape {
  enum class Kind { kSphere, kEllipticRim };
  Kind kind = Kind::kSphere;
  SimTK::Vec3 centre{0};  ///< body frame, m: the sphere's centre, or the end face's centre
  double radius = 0;      ///< sphere radius, m
  double a = 0, b = 0;    ///< rim: the end face's semi-axes along the body's y and z, m

  static ContactShape Sphere(const SimTK::Vec3& centre, double radius) {
    ContactShape c;
    c.centre = centre;
    c.radius = radius;
    return c;
  }
  static ContactShape EllipticRim(const SimTK::Vec3& face_centre, double a, double b) {
    ContactShape c;
    c.kind = Kind::kEllipticRim;
    c.centre = face_centre;
    c.a = a;
    c.b = b;
    return c;
  }

  /// The shape's lowest point, in ground, when its body is at X_GB; returns its depth below
  /// z = 0 (positive when it penetrates).
  double Lowest(const SimTK::Transform& X_GB, SimTK::Vec3* point) const {
    if (kind == Kind::kSphere) {
      const SimTK::Vec3 p = X_GB * centre;
      *point = p - SimTK::Vec3(0, 0, radius);
      return radius - p[2];
    }
    *point = X_GB * RimStation(X_GB.R());
    return -(*point)[2];
  }
  /// Rim: the lowest point of the end face's ellipse as a station of the body. With n the
  /// ground's z axis in the body frame, the ellipse point minimising n.p is
  /// -(a^2 n_y, b^2 n_z) / sqrt(a^2 n_y^2 + b^2 n_z^2); a face lying flat has no lowest rim
  /// point and gives its centre.
  SimTK::Vec3 RimStation(const SimTK::Rotation& R_GB) const {
    const SimTK::Mat33& R = R_GB.asMat33();
    const double ny = R(2, 1), nz = R(2, 2);
    const double den = std::sqrt(a * a * ny * ny + b * b * nz * nz);
    if (!(den > 1e-12 * (a + b))) return centre;
    return centre + SimTK::Vec3(0, -a * a * ny / den, -b * b * nz / den);
  }
};

}  // namespace salamander::step
