#pragma once
// Ground contact (DESIGN 6): Hunt-Crossley spheres (the feet and the tail) on the plane z = 0,
// with regularised Coulomb friction (transition velocity v_t) or, as an option, elastic
// friction (a spring-damper to a ground anchor, capped at mu F_n; the anchors are auto-update
// discrete variables that slide after each step).
#include "body/body.hpp"
#include "forces/force_term.hpp"

namespace salamander::forces {

class GroundContact : public ForceTerm {
 public:
  GroundContact(const body::BodyTree& body, const ModelParams& model, const StateSlots& slots, bool elastic)
      : body_(body), model_(model), slots_(slots), elastic_(elastic) {}

  /// Contact of sphere `ci` with the ground: false when it does not touch; else the contact
  /// point in ground and the force on the body there (N).
  bool ContactForce(const SimTK::State& s, size_t ci, SimTK::Vec3* point, SimTK::Vec3* force) const;
  /// Elastic friction: the anchors after this step (into `next`, one (x, y) per contact): where
  /// the contact sticks, unchanged; where the spring exceeds mu F_n, moved towards the contact
  /// point until it holds exactly mu F_n; off the ground, none (NaN).
  void UpdateAnchors(const SimTK::State& s, SimTK::Vector& next) const;

  void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
             SimTK::Vector& mobility_forces) const override;


 private:
  const body::BodyTree& body_;
  const ModelParams& model_;
  const StateSlots& slots_;
  bool elastic_;
};

}  // namespace salamander::forces
