#pragma once
// The mass matrix and station Jacobians of a Simbody tree of Pin, Universal and Free
// mobilizers, from the hinge columns (each mobility's spatial velocity at its own body's
// origin, in ground) and Simbody's composite-body inertias: M by the composite-rigid-body
// algorithm, a station's Jacobian by shifting its ancestors' columns. Both are exact (tests
// compare them with Simbody's calcM and calcStationJacobian) and cost a small fraction of those
// calls in Debian's build of Simbody (DESIGN 13.5).
#include <Simbody.h>

#include <utility>
#include <vector>

namespace salamander::step {

class TreeKinematics {
 public:
  /// False if the tree has a mobilizer other than Pin, Universal or Free (then use Simbody's).
  static bool Supports(const SimTK::SimbodyMatterSubsystem& matter);

  /// Binds to the tree's layout (the state must be realized to Model).
  TreeKinematics(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s);

  /// Hinge columns at the state (realized to Position). Call before the others.
  void Update(const SimTK::State& s);
  /// The mass matrix M(q) (n x n, row-major into `M`, n = number of mobilities).
  void MassMatrix(double* M) const;
  /// The station's Jacobian: the nonzero columns (mobility, dv/du) of its velocity in ground.
  void StationJacobian(SimTK::MobilizedBodyIndex body, const SimTK::Vec3& station_in_ground,
                       std::vector<std::pair<int, SimTK::Vec3>>* columns) const;
  /// Renormalises the Free mobilizers' quaternions in a q vector (as normalizeQuaternions).
  void NormalizeQuaternions(double* q) const;

 private:
  enum class Kind { kPin, kUniversal, kFree };
  const SimTK::SimbodyMatterSubsystem& matter_;
  int nu_ = 0;
  std::vector<Kind> kind_;                                      // per body (index 0: ground, unused)
  std::vector<int> quaternion_q_;                               // first q of each Free body's quaternion
  std::vector<SimTK::MobilizedBodyIndex> body_of_;              // per mobility
  std::vector<std::vector<int>> path_;                          // per body: mobilities from the root to it
  std::vector<SimTK::Vec3> w_, v_;                              // per mobility: hinge column at its body origin
  std::vector<SimTK::Vec3> origin_;                             // per body, ground
  SimTK::Array_<SimTK::SpatialInertia, SimTK::MobilizedBodyIndex> composite_;
};

}  // namespace salamander::step
