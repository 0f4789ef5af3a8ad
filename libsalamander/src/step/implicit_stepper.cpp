// The build keeps Simbody's assertions on (-UNDEBUG, DESIGN 12); keep Eigen's off here.
#define EIGEN_NO_DEBUG 1
#include "step/implicit_stepper.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "salamander/simulation.hpp"

namespace salamander::step {

using namespace SimTK;

namespace {

// Ground force on one contact at contact-point velocity v (ground frame) for a sub-step of
// length h, with the penetration depth0 at the sub-step's start, and its Jacobian dF/dv.
void ContactLawForce(const ContactLaw& law, double mu, double depth0, double h, const Eigen::Vector3d& v,
                     Eigen::Vector3d* F, Eigen::Matrix3d* G) {
  F->setZero();
  G->setZero();
  const double vz = v[2];
  const double d = depth0 - h * vz;
  if (d <= 0) return;
  const double sd = std::sqrt(d);
  const double fel = law.stiffness * d * sd;
  const double damp = 1 - 1.5 * law.dissipation * vz;
  const double fn = fel * damp;
  if (fn <= 0) return;
  const double dfn_dvz = law.stiffness * 1.5 * sd * (-h) * damp + fel * (-1.5 * law.dissipation);
  const double vx = v[0], vy = v[1], s = std::sqrt(vx * vx + vy * vy);
  const double vt0 = law.transition_velocity;
  (*F)[2] = fn;
  (*G)(2, 2) = dfn_dvz;
  if (s > vt0) {
    const double tx = vx / s, ty = vy / s, g = mu * fn / s;
    (*F)[0] = -mu * fn * tx;
    (*F)[1] = -mu * fn * ty;
    (*G)(0, 0) = -g * (1 - tx * tx);
    (*G)(0, 1) = g * tx * ty;
    (*G)(1, 0) = g * tx * ty;
    (*G)(1, 1) = -g * (1 - ty * ty);
    (*G)(0, 2) = -mu * tx * dfn_dvz;
    (*G)(1, 2) = -mu * ty * dfn_dvz;
  } else {
    const double g = mu * fn / vt0;
    (*F)[0] = -g * vx;
    (*F)[1] = -g * vy;
    (*G)(0, 0) = -g;
    (*G)(1, 1) = -g;
    (*G)(0, 2) = -mu * vx / vt0 * dfn_dvz;
    (*G)(1, 2) = -mu * vy / vt0 * dfn_dvz;
  }
}

}  // namespace

ImplicitStepper::ImplicitStepper(const MultibodySystem& system, std::vector<SphereContact> contacts,
                                 ContactLaw law, const JointForceModel* joints, ImplicitSettings settings)
    : system_(system),
      matter_(system.getMatterSubsystem()),
      contacts_(std::move(contacts)),
      law_(law),
      joints_(joints),
      settings_(settings),
      force_(contacts_.size(), Vec3(0)) {}

void ImplicitStepper::Advance(State& s, double dt, int substeps) {
  const double h = dt / substeps;
  const double t_end = s.getTime() + dt;
  for (int k = 0; k < substeps; ++k) {
    // The last sub-step lands on the tick exactly.
    const double hk = k + 1 == substeps ? t_end - s.getTime() : h;
    std::string why;
    if (SubStep(s, hk, &why)) continue;
    // Retry in halves, deeper each time, from the same start state.
    bool done = false;
    const State start = s;
    for (int level = 1; level <= settings_.max_halvings && !done; ++level) {
      ++stats_.retries;
      s = start;
      const int pieces = 1 << level;
      done = true;
      for (int p = 0; p < pieces && done; ++p) {
        const double hp = p + 1 == pieces ? start.getTime() + hk - s.getTime() : hk / pieces;
        done = SubStep(s, hp, &why);
      }
    }
    if (!done) {
      s = start;
      system_.realize(s, Stage::Velocity);
      char buf[160];
      std::snprintf(buf, sizeof buf, "t=%.6f s: implicit step failed to converge (sub-step %.3g s, halved %d times): ",
                    start.getTime(), hk, settings_.max_halvings);
      throw DivergenceError(buf + why);
    }
  }
  s.updTime() = t_end;
  system_.realize(s, Stage::Velocity);
}

bool ImplicitStepper::SubStep(State& s, double h, std::string* why) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  system_.realize(s, Stage::Dynamics);
  ++stats_.realizations;
  const int n = s.getNU();
  // Explicit generalized forces minus the bias forces: -(C - f_applied).
  Vector residual;
  matter_.calcResidualForceIgnoringConstraints(s, system_.getMobilityForces(s, Stage::Dynamics),
                                               system_.getRigidBodyForces(s, Stage::Dynamics), Vector(),
                                               residual);
  Matrix Ms;
  matter_.calcM(s, Ms);
  MatrixXd M(n, n);
  VectorXd a(n), u0(n);
  for (int i = 0; i < n; ++i) {
    a[i] = -residual[i];
    u0[i] = s.getU()[i];
    for (int j = 0; j < n; ++j) M(i, j) = Ms(i, j);
  }
  const Eigen::LLT<MatrixXd> Mllt(M);

  // Contacts that may touch during this sub-step, with their Jacobians at the sphere's lowest point.
  struct Active {
    size_t index;
    double depth0;
    Eigen::Matrix<double, 3, Eigen::Dynamic> J;
  };
  std::vector<Active> active;
  Array_<MobilizedBodyIndex> bodies;
  Array_<Vec3> stations;
  for (size_t c = 0; c < contacts_.size(); ++c) {
    force_[c] = Vec3(0);
    const SphereContact& sc = contacts_[c];
    const MobilizedBody& b = matter_.getMobilizedBody(sc.body);
    const Vec3 p = b.findStationLocationInGround(s, sc.centre);
    const double depth0 = sc.radius - p[2];
    const double vz0 = b.findStationVelocityInGround(s, sc.centre)[2];
    if (std::max(depth0, depth0 - 2 * h * vz0) <= 0) continue;
    active.push_back({c, depth0, Eigen::Matrix<double, 3, Eigen::Dynamic>(3, n)});
    bodies.push_back(sc.body);
    stations.push_back(b.findStationAtGroundPoint(s, p - Vec3(0, 0, sc.radius)));
  }
  if (!active.empty()) {
    Matrix JS;
    matter_.calcStationJacobian(s, bodies, stations, JS);
    for (size_t k = 0; k < active.size(); ++k)
      for (int r = 0; r < 3; ++r)
        for (int j = 0; j < n; ++j) active[k].J(r, j) = JS(static_cast<int>(3 * k) + r, j);
  }

  const Vector q0 = s.getQ();
  Vector uv(n), qdot, qt(q0.size()), fj(n), Kj(n), Dj(n);
  std::vector<Eigen::Vector3d> Fc(active.size());
  std::vector<Eigen::Matrix3d> Gc(active.size());
  MatrixXd A(n, n);
  VectorXd R(n);
  // Residual at u (and, if jac, the Newton matrix).
  auto evaluate = [&](const VectorXd& u, bool jac) {
    R = M * (u - u0) - h * a;
    if (jac) A = M;
    if (joints_) {
      for (int i = 0; i < n; ++i) uv[i] = u[i];
      matter_.multiplyByN(s, false, uv, qdot);
      for (int i = 0; i < q0.size(); ++i) qt[i] = q0[i] + h * qdot[i];
      fj = 0;
      Kj = 0;
      Dj = 0;
      joints_->Evaluate(s, qt, uv, fj, Kj, Dj);
      for (int i = 0; i < n; ++i) {
        R[i] -= h * fj[i];
        if (jac) A(i, i) -= h * (h * Kj[i] + Dj[i]);
      }
    }
    for (size_t k = 0; k < active.size(); ++k) {
      const Eigen::Vector3d v = active[k].J * u;
      ContactLawForce(law_, contacts_[active[k].index].mu, active[k].depth0, h, v, &Fc[k], &Gc[k]);
      R.noalias() -= h * active[k].J.transpose() * Fc[k];
      if (jac) A.noalias() -= h * active[k].J.transpose() * (Gc[k] * active[k].J);
    }
  };
  // Merit: R' M^-1 R (an energy scale, consistent across translational and rotational rows).
  auto merit = [&]() { return R.dot(Mllt.solve(R)); };

  VectorXd u = u0;
  bool converged = false;
  double last_du = 0;
  for (int it = 0; it < settings_.max_newton_iterations; ++it) {
    ++stats_.newton_iterations;
    evaluate(u, true);
    const double phi0 = merit();
    const VectorXd du = -A.partialPivLu().solve(R);
    double alpha = 1;
    VectorXd trial = u + du;
    for (int ls = 0; ls < 10; ++ls) {
      evaluate(trial, false);
      if (merit() <= (1 - 1e-4 * alpha) * phi0 || phi0 == 0) break;
      alpha *= 0.5;
      trial = u + alpha * du;
    }
    u = trial;
    last_du = (alpha * du).lpNorm<Eigen::Infinity>();
    if (!std::isfinite(last_du)) break;
    if (last_du < settings_.velocity_tolerance * (1 + u.lpNorm<Eigen::Infinity>())) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    // Name the largest residual row: a contact's or a joint's mobility.
    evaluate(u, false);
    int worst = 0;
    R.cwiseAbs().maxCoeff(&worst);
    std::string where = joints_ ? joints_->MobilityName(worst) : "";
    double best = 0;
    for (size_t k = 0; k < active.size(); ++k) {
      const double w = active[k].J.col(worst).norm();
      if (w > best) {
        best = w;
        where = "contact " + contacts_[active[k].index].name;
      }
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "residual %.3g at mobility %d (%s), last update %.3g after %d iterations",
                  R.lpNorm<Eigen::Infinity>(), worst, where.empty() ? "body" : where.c_str(), last_du,
                  settings_.max_newton_iterations);
    *why = buf;
    return false;
  }
  // Accept: the forces that acted, then q1 = q0 + h N(q0) u1.
  evaluate(u, false);
  for (size_t k = 0; k < active.size(); ++k) force_[active[k].index] = Vec3(Fc[k][0], Fc[k][1], Fc[k][2]);
  for (int i = 0; i < n; ++i) uv[i] = u[i];
  matter_.multiplyByN(s, false, uv, qdot);
  Vector q1 = q0;
  for (int i = 0; i < q1.size(); ++i) q1[i] += h * qdot[i];
  s.updTime() += h;
  system_.realize(s, Stage::Time);
  s.updQ() = q1;
  s.updU() = uv;
  matter_.normalizeQuaternions(s);
  ++stats_.substeps;
  return true;
}

}  // namespace salamander::step
