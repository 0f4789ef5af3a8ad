#pragma once
// The model's one Simbody force element: the terms of its environment, summed in a fixed order
// (joint torques, then ground contact or water, then test forces), and the discrete state they
// read (activations; elastic-friction anchors).
#include <memory>
#include <vector>

#include "forces/force_term.hpp"
#include "forces/ground_contact.hpp"

namespace salamander::forces {

/// Constant world-frame forces on segment centres (test and tool hook).
class ExternalForces : public ForceTerm {
 public:
  explicit ExternalForces(const body::BodyTree& body) : body_(body), force_(body.segments.size(), SimTK::Vec3(0)) {}
  void Set(size_t seg, const SimTK::Vec3& f) { force_[seg] = f; }
  void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
             SimTK::Vector& mobility_forces) const override;

 private:
  const body::BodyTree& body_;
  std::vector<SimTK::Vec3> force_;  ///< per segment, N
};

class ModelForces : public SimTK::Force::Custom::Implementation {
 public:
  /// `terms` in summation order; `ground` (null in water) updates the elastic-friction anchors
  /// when `elastic`. `slots` is filled in at realizeTopology.
  ModelForces(std::vector<const ForceTerm*> terms, const GroundContact* ground, bool elastic,
              size_t num_muscles, size_t num_contacts, StateSlots* slots)
      : terms_(std::move(terms)), ground_(ground), elastic_(elastic), num_muscles_(num_muscles),
        num_contacts_(num_contacts), slots_(slots) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override;
  void realizeVelocity(const SimTK::State& s) const override;

 private:
  std::vector<const ForceTerm*> terms_;
  const GroundContact* ground_;
  bool elastic_;
  size_t num_muscles_, num_contacts_;
  StateSlots* slots_;
};

}  // namespace salamander::forces
