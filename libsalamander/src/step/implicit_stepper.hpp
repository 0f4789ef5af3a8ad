#pragma once
// A velocity-implicit fixed-step integrator for a Simbody tree with compliant point contact on
// the ground plane z = 0 and stiff joint-level forces (DESIGN 13, issue 12).
//
// Simbody still gives the kinematics, the mass matrix and the bias forces; this class replaces
// only the time integration. Each sub-step of length h solves, by Newton's method on u1,
//
//   M(q0) (u1 - u0) = h [ f_explicit(q0, u0) - C(q0, u0) + f_joint(q0 + h u1, u1)
//                         + sum_c J_c(q0)^T F_c(depth0 - h n.J_c u1, J_c u1) ]
//
// then sets q1 = q0 + h N(q0) u1 (quaternions renormalised). f_explicit is whatever the
// system's own force subsystem applies (gravity, water, test forces); the stiff terms are given
// to the stepper instead: the contact shapes (spheres, end rims) with their Hunt-Crossley normal force and
// regularised Coulomb friction (the model's own laws and parameters), and the joint forces
// (muscle pairs, stops, springs) through JointForceModel. Bias forces C are held at the
// sub-step's start velocity (DESIGN 13.4).
//
// A Newton solve that does not converge is retried in halves (up to max_halvings deep); if it
// still fails, Advance() throws DivergenceError naming the time, the worst contact or joint
// and the residual.
#include <Simbody.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "step/contact_shape.hpp"
#include "step/tree_dynamics.hpp"

namespace salamander::step {

/// A contact shape fixed on a body (a sphere or an end rim), touching the ground plane z = 0.
struct PointContact {
  std::string name;
  SimTK::MobilizedBodyIndex body;
  ContactShape shape;
  double mu = 0;  ///< Coulomb friction coefficient
};

/// The ground's contact law (DESIGN 6): F_n = k d^1.5 (1 - 1.5 c v_z) (>= 0) with d the
/// penetration and v_z the contact point's upward velocity; F_t = -mu F_n v_t / max(|v_t|, v_t0).
struct ContactLaw {
  double stiffness = 0;            ///< k, N/m^1.5
  double dissipation = 0;          ///< c, s/m
  double transition_velocity = 0;  ///< v_t0, m/s
};

/// Forces on single mobilities, each a function of its own q and u only.
class JointForceModel {
 public:
  virtual ~JointForceModel() = default;
  /// Adds, for every mobility i the model drives, f_i(q_i, u_i) to f[i], and df_i/dq_i and
  /// df_i/du_i to dfdq[i] and dfdu[i] (all three u-sized; q_i is the coordinate whose rate is
  /// u_i). `s` is the sub-step's start state (its discrete variables, e.g. held activations,
  /// apply); q and u are the trial values (system-sized).
  /// (Plain arrays: Simbody's Vector element access is out of line in Debian's build.)
  virtual void Evaluate(const SimTK::State& s, const double* q, const double* u, double* f, double* dfdq,
                        double* dfdu) const = 0;
  /// Mobility name for diagnoses ("" if the model does not drive it).
  virtual std::string MobilityName(int u) const = 0;
};

struct ImplicitSettings {
  /// The multi-rate tick (DESIGN 13.7): one Simbody realization per Advance(); the sub-steps
  /// run on TreeDynamics (poses, M, Jacobians and the bias forces re-evaluated from each
  /// sub-step's q and u) with the force subsystem's other forces (water, external) held at
  /// the tick's start. Gravity, if the stepper is given it, is re-evaluated per sub-step.
  bool multirate = false;
  int max_newton_iterations = 30;
  int max_halvings = 4;           ///< a failing sub-step is retried in halves this deep
  double velocity_tolerance = 1e-9;  ///< Newton converged when |du| below this (m/s, rad/s)
};

struct ImplicitStats {
  int64_t substeps = 0;           ///< accepted sub-steps (halves count as their own)
  int64_t newton_iterations = 0;
  int64_t factorizations = 0;     ///< LU factorizations of the Newton matrix (reused between iterations)
  int64_t retries = 0;            ///< sub-steps retried in halves
  int64_t realizations = 0;       ///< Simbody realizations to Dynamics
};

class ImplicitStepper {
 public:
  /// `gravity` (optional) lets the multi-rate tick re-evaluate gravity at every sub-step;
  /// without it gravity is held over the tick like the other forces.
  ImplicitStepper(const SimTK::MultibodySystem& system, std::vector<PointContact> contacts,
                  ContactLaw law, const JointForceModel* joints, ImplicitSettings settings = {},
                  const SimTK::Force::Gravity* gravity = nullptr);

  /// Advances `s` by `dt` in `substeps` equal sub-steps. On return `s` is realized to Velocity.
  /// @throws DivergenceError if a sub-step cannot be solved.
  void Advance(SimTK::State& s, double dt, int substeps);
  const ImplicitSettings& settings() const { return settings_; }

  /// Ground force on each contact (ground frame, N) as applied over the last sub-step, and
  /// the contact point it acted at; zero for contacts off the ground.
  const std::vector<SimTK::Vec3>& applied_contact_forces() const { return force_; }
  std::vector<SimTK::Vec3>& upd_applied_contact_forces() { return force_; }
  const ImplicitStats& stats() const { return stats_; }

 private:
  bool SubStep(SimTK::State& s, double h, std::string* why);
  void AdvanceMultirate(SimTK::State& s, double dt, int substeps);
  bool SubStepOwn(const SimTK::State& s, double h, std::string* why);
  // The contacts that may touch during a sub-step of length h, from slot_X_ and slot_V_, with
  // their Jacobians (own tree kinematics or dynamics, else Simbody's at s).
  void CollectContacts(const SimTK::State& s, double h);
  // Newton on u1 from u0_ with M_, a_ and the active contacts; the joint forces at
  // q0 + h N u (N from the tree dynamics if `own_n`, else Simbody's at s). Leaves u1 in u_.
  bool Newton(const SimTK::State& s, double h, const double* q0, int nq, bool own_n, std::string* why);

  const SimTK::MultibodySystem& system_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<PointContact> contacts_;
  ContactLaw law_;
  const JointForceModel* joints_;
  ImplicitSettings settings_;
  std::vector<SimTK::Vec3> force_;
  ImplicitStats stats_;
  // Scratch, rebuilt every sub-step.
  struct Active {
    size_t index = 0;
    double depth0 = 0;
    std::vector<std::pair<int, SimTK::Vec3>> columns;  // the contact point's Jacobian, nonzero columns
    SimTK::Vec3 F;                                     // force at the last evaluation, N
    double G[3][3] = {};                               // dF/dv there (SimTK::Mat33 trips gcc's -Warray-bounds)
  };
  bool own_kinematics_;                 // the tree is Pin/Universal/Free only (TreeDynamics)
  // Own tree kinematics and dynamics, made at the first sub-step (implicit_euler: M and the
  // contact Jacobians at the realized q; the multi-rate tick: everything per sub-step); null
  // for other trees: Simbody's calcM and station Jacobians.
  std::unique_ptr<TreeDynamics> dyn_;
  const SimTK::Force::Gravity* gravity_ = nullptr;
  std::vector<double> qm_, um_, qstart_, ustart_, fother_, tau_, qd_;  // multi-rate tick scratch
  std::vector<Active> active_;  // a pool: the first n_active_ are this sub-step's
  size_t n_active_ = 0;
  std::vector<double> M_;
  SimTK::Vector residual_;
  // The contacts' bodies, each once (a segment's two rims share one), and per sub-step their
  // transform and spatial velocity in ground.
  std::vector<int> slot_of_contact_;
  std::vector<SimTK::MobilizedBodyIndex> slot_body_;
  std::vector<SimTK::Transform> slot_X_;
  std::vector<SimTK::SpatialVec> slot_V_;
  // Newton scratch (sized at the first sub-step).
  std::vector<double> a_, u0_, scale_, qt_, fj_, Kj_, Dj_, q0v_, A_, R_, du_, u_, trial_;
  std::vector<int> piv_;
  SimTK::Vector uv_, qdot_;
};

}  // namespace salamander::step
