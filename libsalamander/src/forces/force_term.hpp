#pragma once
// One term of the model's forces (DESIGN 5-6): muscles and stops, ground contact, water, test
// forces. The model's single Simbody force element sums the terms its environment has, in a
// fixed order, so the sum is the same whichever integrator asks for it.
#include <Simbody.h>

namespace salamander::forces {

/// Where the discrete state the force terms read lives (allocated at realizeTopology).
struct StateSlots {
  SimTK::SubsystemIndex subsystem;
  SimTK::DiscreteVariableIndex activations;  ///< Vector(52): muscle activations held over the tick
  SimTK::DiscreteVariableIndex anchors;      ///< elastic friction: ground anchor (x, y) per contact

  const SimTK::Vector& Activations(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(s.getDiscreteVariable(subsystem, activations)).get();
  }
  SimTK::Vector& UpdActivations(SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(s.updDiscreteVariable(subsystem, activations)).upd();
  }
  const SimTK::Vector& Anchors(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(s.getDiscreteVariable(subsystem, anchors)).get();
  }
  SimTK::Vector& UpdAnchors(SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(s.updDiscreteVariable(subsystem, anchors)).upd();
  }
};

class ForceTerm {
 public:
  virtual ~ForceTerm() = default;
  /// Adds this term's forces at state `s` (realized to Velocity).
  virtual void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                     SimTK::Vector& mobility_forces) const = 0;
};

}  // namespace salamander::forces
