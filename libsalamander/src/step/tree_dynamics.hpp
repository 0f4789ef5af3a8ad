#pragma once
// The kinematics and bias forces of a Simbody tree of Pin, Universal and Free mobilizers,
// computed from a q and a u vector alone, with no Simbody realization (DESIGN 13.7, the
// multi-rate tick of issue 12): forward kinematics (every body's pose, the hinge columns), the
// body velocities, the mass matrix by the composite-rigid-body algorithm, station Jacobians,
// the bias and gravity forces by a recursive Newton-Euler pass, and q' = N(q) u.
//
// The layout (inboard and outboard frames, mass properties, q and u indices) is read once from
// Simbody; afterwards every call is plain arithmetic on ~15 bodies, a small fraction of one
// Simbody realization in Debian's build. Tests compare each output with Simbody's (poses,
// velocities, calcM, calcStationJacobian, calcResidualForceIgnoringConstraints, multiplyByN).
#include <Simbody.h>

#include <utility>
#include <vector>

namespace salamander::step {

class TreeDynamics {
 public:
  /// False if the tree has a mobilizer other than Pin, Universal or Free.
  static bool Supports(const SimTK::SimbodyMatterSubsystem& matter);

  /// Binds to the tree's layout and default mass properties (the state realized to Model).
  TreeDynamics(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s);

  int nq() const { return nq_; }
  int nu() const { return nu_; }

  /// Poses, hinge columns and composite inertias at q (nq values). Call before the others.
  void SetQ(const double* q);
  /// Body velocities at u (nu values), for the q of the last SetQ.
  void SetU(const double* u);

  /// The mass matrix M(q), n x n row-major into `M`.
  void MassMatrix(double* M) const;
  /// The station's Jacobian: the nonzero columns (mobility, dv/du) of its velocity in ground.
  void StationJacobian(SimTK::MobilizedBodyIndex body, const SimTK::Vec3& station_in_ground,
                       std::vector<std::pair<int, SimTK::Vec3>>* columns) const;
  /// tau = C(q, u) - G(q): the generalized force that keeps u' = 0 against the velocity
  /// (Coriolis, centrifugal, gyroscopic) terms and gravity `g` (ground frame, m/s^2), for the q
  /// and u of the last SetQ and SetU (Simbody's residual with u' = 0 and gravity the only force).
  void BiasForces(const SimTK::Vec3& g, double* tau);
  /// qdot = N(q) u for the q of the last SetQ (quaternion rates for Free mobilizers).
  void MultiplyByN(const double* u, double* qdot) const;
  /// Renormalises the Free mobilizers' quaternions in a q vector.
  void NormalizeQuaternions(double* q) const;

  const SimTK::Transform& BodyTransform(SimTK::MobilizedBodyIndex b) const { return X_GB_[b]; }
  /// The body's angular velocity and its origin's linear velocity, ground frame (after SetU).
  SimTK::SpatialVec BodyVelocity(SimTK::MobilizedBodyIndex b) const { return SimTK::SpatialVec(w_b_[b], v_b_[b]); }

 private:
  enum class Kind { kPin, kUniversal, kFree };
  struct Layout {
    int parent = 0;
    Kind kind = Kind::kPin;
    int q0 = 0, u0 = 0, nu = 0;
    SimTK::Transform X_PF, X_MB;
    double mass = 0;
    SimTK::Vec3 com_B;     // mass centre, body frame
    SimTK::Mat33 Ic_B;     // inertia about the mass centre, body frame
  };
  const SimTK::SimbodyMatterSubsystem& matter_;
  int nq_ = 0, nu_ = 0;
  std::vector<Layout> layout_;                  // per body (index 0: ground, unused)
  std::vector<int> body_of_;                    // per mobility
  std::vector<std::vector<int>> path_;          // per body: mobilities from the root to it
  std::vector<std::vector<int>> children_;
  std::vector<int> quaternion_q_;
  // Per body (ground frame): pose, mobilizer M origin, mass centre and central inertia, the
  // composite (subtree) mass, mass centre and central inertia, velocities.
  std::vector<SimTK::Transform> X_GB_;
  std::vector<SimTK::Rotation> R_GF_;
  std::vector<SimTK::Vec3> o_M_, c_, cc_, w_b_, v_b_;
  std::vector<SimTK::Mat33> I_G_, Icomp_;
  std::vector<double> mcomp_;
  // Per mobility: hinge column at its body's origin (angular, linear), ground frame; whether its
  // axis is fixed in the body (a Universal's second axis) rather than in the parent.
  std::vector<SimTK::Vec3> w_, v_;
  std::vector<char> axis_in_body_;
  std::vector<double> qcur_, ucur_;
  // Recursive Newton-Euler scratch: per body acceleration (angular, linear at the origin) and
  // the subtree's force and moment about the body origin.
  std::vector<SimTK::Vec3> alpha_, acc_, F_, N_;
};

}  // namespace salamander::step
