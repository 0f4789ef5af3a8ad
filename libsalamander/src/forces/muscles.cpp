#include "forces/muscles.hpp"

#include <algorithm>

namespace salamander::forces {

using namespace SimTK;

double JointTorques::MusclePower(const State& s) const {
  const Vector& E = slots_.Activations(s);
  double p = 0;
  for (const auto& j : body_.joints)
    if (!j.passive_spring) p += std::max(0.0, MuscleTorque(s, E, j) * body_.Rate(s, j));
  return p;
}

void JointTorques::Apply(const State& s, Vector_<SpatialVec>&, Vector& mobility_forces) const {
  const Vector& E = slots_.Activations(s);
  for (const body::Joint& j : body_.joints) {
    double tau = MuscleTorque(s, E, j);
    if (j.lo > -Infinity) tau += StopTorque(s, j);
    mobility_forces[j.u] += j.sign * tau;
  }
}

void JointTorques::Evaluate(const State& s, const double* q, const double* u, double* f, double* dfdq,
                            double* dfdu) const {
  const Vector& Ev = slots_.Activations(s);
  double E[body::kNumMuscles];
  for (int i = 0; i < static_cast<int>(body::kNumMuscles); ++i) E[i] = Ev[i];
  for (const body::Joint& j : body_.joints) {
    const double a = j.offset + j.sign * q[j.q], w = j.sign * u[j.u];
    double tau = PairTorque(E, j, a, w);
    // d tau / d angle and d tau / d rate of Eq. 1 (pair) or the spring.
    double ka = -j.mp.gamma, kw = -j.mp.delta;
    if (!j.passive_spring) {
      ka = -(j.mp.beta * (E[j.muscle_pos] + E[j.muscle_neg]) + j.mp.gamma);
      kw = -(j.mp.delta + model_.extra_damping);
    }
    if (j.lo > -Infinity) {
      tau += StopTorqueAt(j, a, w);
      if (a > j.hi) {
        ka -= model_.stop_stiffness;
        if (w > 0) kw -= model_.stop_damping;
      } else if (a < j.lo) {
        ka -= model_.stop_stiffness;
        if (w < 0) kw -= model_.stop_damping;
      }
    }
    // f = sign tau(offset + sign q, sign u): df/dq = dtau/da, df/du = dtau/dw.
    f[j.u] += j.sign * tau;
    dfdq[j.u] += ka;
    dfdu[j.u] += kw;
  }
}

std::string JointTorques::MobilityName(int u) const {
  for (const body::Joint& j : body_.joints)
    if (j.u == u) return "joint " + j.name;
  return "";
}

}  // namespace salamander::forces
