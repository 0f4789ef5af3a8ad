#pragma once
// Muscles (Eq. 1 summed over each antagonist pair), joint stops and the passive tail pitch
// spring (DESIGN 5): torques on the joints' own coordinates.
#include "body/body.hpp"
#include "forces/force_term.hpp"
#include "step/implicit_stepper.hpp"

namespace salamander::forces {

/// Also the implicit stepper's joint force model: every joint's torque as a function of its
/// own angle and rate, with the derivatives.
class JointTorques : public ForceTerm, public step::JointForceModel {
 public:
  JointTorques(const body::BodyTree& body, const ModelParams& model, const StateSlots& slots)
      : body_(body), model_(model), slots_(slots) {}

  /// Net muscle-pair (or passive spring) torque in the joint's angle sense (N m), with
  /// activations E: tau = alpha (E_a - E_b) - (beta (E_a + E_b) + gamma) dphi - delta dphi'.
  double MuscleTorque(const SimTK::State& s, const SimTK::Vector& E, const body::Joint& j) const {
    return PairTorque(&E[0], j, body_.Angle(s, j), body_.Rate(s, j));
  }
  /// The same at angle a and rate w (rad, rad/s), activations as a plain array (MuscleNames() order).
  double PairTorque(const double* E, const body::Joint& j, double a, double w) const {
    const double d = a - j.rest;
    if (j.passive_spring) return -j.mp.gamma * d - j.mp.delta * w;
    const double ea = E[j.muscle_pos], eb = E[j.muscle_neg];
    return j.mp.alpha * (ea - eb) - (j.mp.beta * (ea + eb) + j.mp.gamma) * d -
           (j.mp.delta + model_.extra_damping) * w;
  }
  /// One-sided spring-damper beyond the joint's range (N m).
  double StopTorque(const SimTK::State& s, const body::Joint& j) const {
    return StopTorqueAt(j, body_.Angle(s, j), body_.Rate(s, j));
  }
  double StopTorqueAt(const body::Joint& j, double a, double w) const {
    if (a > j.hi) return -model_.stop_stiffness * (a - j.hi) - (w > 0 ? model_.stop_damping * w : 0);
    if (a < j.lo) return -model_.stop_stiffness * (a - j.lo) - (w < 0 ? model_.stop_damping * w : 0);
    return 0;
  }
  /// Positive mechanical power of the muscles at the held activations (W).
  double MusclePower(const SimTK::State& s) const;

  void Apply(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
             SimTK::Vector& mobility_forces) const override;

  // step::JointForceModel
  void Evaluate(const SimTK::State& s, const double* q, const double* u, double* f, double* dfdq,
                double* dfdu) const override;
  std::string MobilityName(int u) const override;

 private:
  const body::BodyTree& body_;
  const ModelParams& model_;
  const StateSlots& slots_;
};

}  // namespace salamander::forces
