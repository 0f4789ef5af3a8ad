#pragma once
// The salamander's multibody tree in Simbody (DESIGN 4): segments, joints, contact points and
// the rest posture. Built once from the model parameters; read by the force terms, the health
// checks, the samples and the integrators.
//
// Tree: the free root is trunk2; the axial chain runs to the head and to the tail tip from it.
// Axial yaw joints are Pins about the vertical axis; trunk0-tail7 is a Universal (yaw, then
// pitch about the yawed lateral axis); each hip/shoulder is a Universal (protraction about
// the body-fixed vertical axis, then abduction about the horizontal axis perpendicular to the
// thigh); each knee/elbow a Pin about an axis fixed in the thigh, parallel to the trunk at rest.
//
// Solids: axial segments are elliptic cylinders (length along x, width along y, height along z)
// of uniform density, frame at the centre; thighs and shanks are solid cylinders, frame at the
// proximal joint. The foot is a contact sphere of the shank's radius at the shank tip (no mass).
// Every axial segment rests on the ground along its cylinder's lowest line, held at its two
// ends (step/contact_shape.hpp).
#include <Simbody.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "body/body_plan.hpp"
#include "step/contact_shape.hpp"
#include "salamander/model.hpp"
#include "salamander/sample.hpp"

namespace salamander::body {

/// One degree of freedom of the model (JointNames() order), in the model's angle convention.
struct Joint {
  std::string name;
  SimTK::MobilizedBodyIndex mobod;
  int qi = 0;             ///< which q of the mobilizer
  int q = -1, u = -1;     ///< its index in the system's q and u (BindIndices)
  double sign = 1;        ///< angle = offset + sign * q
  double offset = 0;
  double rest = 0;
  double lo = -SimTK::Infinity, hi = SimTK::Infinity;  ///< range (stops beyond it)
  int muscle_pos = -1, muscle_neg = -1;  ///< muscle pulling +angle / -angle (MuscleNames() index)
  MuscleParams mp;                       ///< Eq. 1's parameters, SI
  bool passive_spring = false;           ///< tail pitch: gamma/delta only, no muscles
};

/// A ground contact: a foot's sphere, or one end of an axial segment's lowest line (DESIGN 16).
struct ContactPoint {
  std::string name;              ///< "lf_foot", or "<segment>_front" / "<segment>_rear"
  SimTK::MobilizedBodyIndex body;
  step::ContactShape shape;      ///< the sphere, or the end face's rim
  double mu;                     ///< Coulomb friction coefficient
  int limb;                      ///< 0..3 for feet, -1 for axial segments
  int segment;                   ///< the axial segment (SegmentNames() index), -1 for feet
};

struct LegGeom {
  SimTK::UnitVec3 thigh_dir, shank_dir;  ///< in thigh/shank frames (equal at rest)
  double thigh_len, shank_len, radius;   ///< m; radius is the shank's (the foot sphere's)
};

/// Axial segment solid: an elliptic cylinder.
struct AxialGeom {
  double length = 0;  ///< along x, m
  double a = 0;       ///< semi-width (y), m
  double b = 0;       ///< semi-height (z), m
};

class BodyTree {
 public:
  /// Adds the tree to `matter`. The order of creation fixes the state layout.
  BodyTree(const ModelParams& model, SimTK::SimbodyMatterSubsystem& matter);

  /// Sets each joint's q and u index (the state must be realized to Model).
  void BindIndices(const SimTK::State& s);
  /// The rest posture with the seed's perturbation (joints +/-1 deg, release height +/-0.5 mm),
  /// standing with the lower pair of feet 0.5 mm above the ground (on ground) and the tail
  /// clear of it where its pitch range allows. Realizes `s` to Velocity.
  void Place(const SimTK::MultibodySystem& system, SimTK::State& s, uint64_t seed, bool perturb,
             bool on_ground);

  double Angle(const SimTK::State& s, const Joint& j) const { return j.offset + j.sign * s.getQ()[j.q]; }
  double Rate(const SimTK::State& s, const Joint& j) const { return j.sign * s.getU()[j.u]; }
  /// The segment's centre (where drag and external forces act) in its body frame.
  SimTK::Vec3 SegmentCentreStation(size_t seg) const;
  /// Lowest point of an axial segment's surface (m).
  double LowestZ(const SimTK::State& s, size_t seg) const;
  /// Yaw of the body axis trunk0 -> trunk4 (rad, wrapped).
  double Heading(const SimTK::State& s) const;
  /// Sum of the axial segment lengths (m).
  double Length() const;
  const SimTK::MobilizedBody& Mobod(const ContactPoint& c) const { return matter_.getMobilizedBody(c.body); }
  const SimTK::MobilizedBody& Mobod(const Joint& j) const { return matter_.getMobilizedBody(j.mobod); }
  const Joint& joint(const std::string& name) const;

  std::vector<SimTK::MobilizedBody> segments;  ///< SegmentNames() order
  std::array<AxialGeom, kNumAxialSegments> axial{};
  std::array<LegGeom, kNumLimbs> legs{};
  std::vector<Joint> joints;           ///< JointNames() order
  std::vector<ContactPoint> contacts;  ///< 4 feet (limb order), then front and rear of each axial segment
  double root_z0 = 0;                  ///< the root's release height (Place), m

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
};

}  // namespace salamander::body
