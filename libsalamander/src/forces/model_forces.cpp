#include "forces/model_forces.hpp"

namespace salamander::forces {

using namespace SimTK;

void ExternalForces::Apply(const State& s, Vector_<SpatialVec>& body_forces, Vector&) const {
  for (size_t i = 0; i < body_.segments.size(); ++i)
    if (force_[i] != Vec3(0))
      body_.segments[i].applyForceToBodyPoint(s, body_.SegmentCentreStation(i), force_[i], body_forces);
}

void ModelForces::realizeTopology(State& s) const {
  slots_->activations = s.allocateDiscreteVariable(
      slots_->subsystem, Stage::Dynamics, new Value<Vector>(Vector(static_cast<int>(num_muscles_), 0.0)));
  const int n = static_cast<int>(2 * num_contacts_);
  slots_->anchors = s.allocateAutoUpdateDiscreteVariable(
      slots_->subsystem, Stage::Dynamics, new Value<Vector>(Vector(n, NaN)), Stage::Velocity);
}

void ModelForces::realizeVelocity(const State& s) const {
  if (!elastic_) return;
  // Without a ground (water), nothing touches: every anchor is none.
  Vector& next = Value<Vector>::updDowncast(s.updDiscreteVarUpdateValue(slots_->subsystem, slots_->anchors)).upd();
  if (ground_) {
    ground_->UpdateAnchors(s, next);
  } else {
    for (int i = 0; i < next.size(); ++i) next[i] = NaN;
  }
  s.markDiscreteVarUpdateValueRealized(slots_->subsystem, slots_->anchors);
}

void ModelForces::calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                            Vector& mobility_forces) const {
  for (const ForceTerm* t : terms_) t->Apply(s, body_forces, mobility_forces);
}

}  // namespace salamander::forces
