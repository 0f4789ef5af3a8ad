#pragma once
// Water (DESIGN 6): quadratic drag on every segment, per axis of the segment's own frame,
// F = -1/2 rho C A v|v|, and buoyancy: each segment's weight / water.relative_density at its centre of volume (1.0:
// neutral), the trunk's raised by water.lung_offset_mm.
#include "body/body.hpp"
#include "forces/force_term.hpp"

namespace salamander::forces {

class Water : public ForceTerm {
 public:
  Water(const body::BodyTree& body, const ModelParams& model, const SimTK::Force::Gravity& gravity)
      : body_(body), model_(model), gravity_(gravity) {}

  /// Drag on segment `seg` at its centre, in ground (N).
  SimTK::Vec3 Drag(const SimTK::State& s, size_t seg) const;

  void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
             SimTK::Vector& mobility_forces) const override;

 private:
  const body::BodyTree& body_;
  const ModelParams& model_;
  const SimTK::Force::Gravity& gravity_;
};

}  // namespace salamander::forces
