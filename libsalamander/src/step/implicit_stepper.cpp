#include "step/implicit_stepper.hpp"

#include <memory>
#include <utility>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <cstdio>

#include "salamander/simulation.hpp"

namespace salamander::step {

using namespace SimTK;

namespace {

// Ground force on one contact at contact-point velocity v (ground frame) for a sub-step of
// length h, with the penetration depth0 at the sub-step's start, and its Jacobian dF/dv.
void ContactLawForce(const ContactLaw& law, double mu, double depth0, double h, const Vec3& v, Vec3* F,
                     double (*G)[3]) {
  *F = Vec3(0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) G[i][j] = 0;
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
  G[2][2] = dfn_dvz;
  if (s > vt0) {
    const double tx = vx / s, ty = vy / s, g = mu * fn / s;
    (*F)[0] = -mu * fn * tx;
    (*F)[1] = -mu * fn * ty;
    G[0][0] = -g * (1 - tx * tx);
    G[0][1] = g * tx * ty;
    G[1][0] = g * tx * ty;
    G[1][1] = -g * (1 - ty * ty);
    G[0][2] = -mu * tx * dfn_dvz;
    G[1][2] = -mu * ty * dfn_dvz;
  } else {
    const double g = mu * fn / vt0;
    (*F)[0] = -g * vx;
    (*F)[1] = -g * vy;
    G[0][0] = -g;
    G[1][1] = -g;
    G[0][2] = -mu * vx / vt0 * dfn_dvz;
    G[1][2] = -mu * vy / vt0 * dfn_dvz;
  }
}

}  // namespace

ImplicitStepper::ImplicitStepper(const MultibodySystem& system, std::vector<PointContact> contacts,
                                 ContactLaw law, const JointForceModel* joints, ImplicitSettings settings)
    : system_(system),
      matter_(system.getMatterSubsystem()),
      contacts_(std::move(contacts)),
      law_(law),
      joints_(joints),
      settings_(settings),
      force_(contacts_.size(), Vec3(0)),
      own_kinematics_(TreeKinematics::Supports(matter_)) {}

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

namespace {

// In-place LU with partial pivoting of the n x n row-major matrix A; solves A x = b into b.
// False if singular. (Small dense systems: n is the tree's mobility count, ~33.)
bool LuSolve(int n, double* A, double* b) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(A[k * n + k]);
    for (int i = k + 1; i < n; ++i)
      if (std::abs(A[i * n + k]) > best) {
        best = std::abs(A[i * n + k]);
        p = i;
      }
    if (!(best > 0)) return false;
    if (p != k) {
      for (int j = 0; j < n; ++j) std::swap(A[k * n + j], A[p * n + j]);
      std::swap(b[k], b[p]);
    }
    const double inv = 1 / A[k * n + k];
    for (int i = k + 1; i < n; ++i) {
      const double f = A[i * n + k] * inv;
      if (f == 0) continue;
      double* ri = A + i * n;
      const double* rk = A + k * n;
      for (int j = k + 1; j < n; ++j) ri[j] -= f * rk[j];
      b[i] -= f * b[k];
    }
  }
  for (int i = n - 1; i >= 0; --i) {
    double x = b[i];
    for (int j = i + 1; j < n; ++j) x -= A[i * n + j] * b[j];
    b[i] = x / A[i * n + i];
  }
  return true;
}

}  // namespace

bool ImplicitStepper::SubStep(State& s, double h, std::string* why) {
  system_.realize(s, Stage::Dynamics);
  ++stats_.realizations;
  const int n = s.getNU();
  if (!kin_ && own_kinematics_) kin_ = std::make_unique<TreeKinematics>(matter_, s);
  // Explicit generalized forces minus the bias forces: -(C - f_applied).
  matter_.calcResidualForceIgnoringConstraints(s, system_.getMobilityForces(s, Stage::Dynamics),
                                               system_.getRigidBodyForces(s, Stage::Dynamics), Vector(),
                                               residual_);
  M_.resize(static_cast<size_t>(n) * n);
  if (kin_) {
    kin_->Update(s);
    kin_->MassMatrix(M_.data());
  } else {
    Matrix Ms;
    matter_.calcM(s, Ms);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M_[i * n + j] = Ms(i, j);
  }
  std::vector<double> a(n), u0(n), scale(n);
  for (int i = 0; i < n; ++i) {
    a[i] = -residual_[i];
    u0[i] = s.getU()[i];
    scale[i] = 1 / M_[i * n + i];  // merit weights: R' diag(M)^-1 R, an energy scale per row
  }

  // Contacts that may touch during this sub-step, with their Jacobians at the sphere's lowest
  // point (nonzero columns only).
  active_.clear();
  for (size_t c = 0; c < contacts_.size(); ++c) {
    force_[c] = Vec3(0);
    const PointContact& sc = contacts_[c];
    const MobilizedBody& b = matter_.getMobilizedBody(sc.body);
    Vec3 point;
    const double depth0 = sc.shape.Lowest(b.getBodyTransform(s), &point);
    // The lowest point's material velocity (for a sphere, its centre's vertical velocity).
    const double vz0 = sc.shape.kind == ContactShape::Kind::kSphere
                           ? b.findStationVelocityInGround(s, sc.shape.centre)[2]
                           : b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, point))[2];
    if (std::max(depth0, depth0 - 2 * h * vz0) <= 0) continue;
    Active ac;
    ac.index = c;
    ac.depth0 = depth0;
    if (kin_) {
      kin_->StationJacobian(sc.body, point, &ac.columns);
    } else {
      RowVector_<Vec3> JS;
      matter_.calcStationJacobian(s, sc.body, b.findStationAtGroundPoint(s, point), JS);
      for (int j = 0; j < n; ++j)
        if (JS[j] != Vec3(0)) ac.columns.emplace_back(j, JS[j]);
    }
    active_.push_back(std::move(ac));
  }

  const Vector q0 = s.getQ();
  const int nq = q0.size();
  Vector uv(n), qdot(nq);
  std::vector<double> qt(nq), fj(n), Kj(n), Dj(n), q0v(nq);
  for (int i = 0; i < nq; ++i) q0v[i] = q0[i];
  std::vector<double> A(static_cast<size_t>(n) * n), R(n), du(n);
  // Residual at u, its merit and (if jac) the Newton matrix A = dR/du.
  auto evaluate = [&](const std::vector<double>& u, bool jac) {
    for (int i = 0; i < n; ++i) {
      double mu = 0;
      for (int j = 0; j < n; ++j) mu += M_[i * n + j] * (u[j] - u0[j]);
      R[i] = mu - h * a[i];
    }
    if (jac) A = M_;
    if (joints_) {
      for (int i = 0; i < n; ++i) uv[i] = u[i];
      matter_.multiplyByN(s, false, uv, qdot);
      const double* qd = &qdot[0];
      for (int i = 0; i < nq; ++i) qt[i] = q0v[i] + h * qd[i];
      std::fill(fj.begin(), fj.end(), 0.0);
      std::fill(Kj.begin(), Kj.end(), 0.0);
      std::fill(Dj.begin(), Dj.end(), 0.0);
      joints_->Evaluate(s, qt.data(), u.data(), fj.data(), Kj.data(), Dj.data());
      for (int i = 0; i < n; ++i) {
        R[i] -= h * fj[i];
        if (jac) A[i * n + i] -= h * (h * Kj[i] + Dj[i]);
      }
    }
    for (Active& ac : active_) {
      Vec3 v(0);
      for (const auto& [j, c] : ac.columns) v += c * u[j];
      ContactLawForce(law_, contacts_[ac.index].mu, ac.depth0, h, v, &ac.F, ac.G);
      if (ac.F[2] == 0) continue;
      for (const auto& [i, ci] : ac.columns) {
        R[i] -= h * (ci[0] * ac.F[0] + ci[1] * ac.F[1] + ci[2] * ac.F[2]);
        if (!jac) continue;
        // A -= h J' G J over the contact's columns.
        double cg[3];  // ci' G
        for (int k = 0; k < 3; ++k) cg[k] = ci[0] * ac.G[0][k] + ci[1] * ac.G[1][k] + ci[2] * ac.G[2][k];
        for (const auto& [j, cj] : ac.columns) A[i * n + j] -= h * (cg[0] * cj[0] + cg[1] * cj[1] + cg[2] * cj[2]);
      }
    }
    double phi = 0;
    for (int i = 0; i < n; ++i) phi += R[i] * R[i] * scale[i];
    return phi;
  };

  std::vector<double> u = u0, trial(n);
  bool converged = false;
  double last_du = 0;
  double phi = evaluate(u, true);
  for (int it = 0; it < settings_.max_newton_iterations; ++it) {
    ++stats_.newton_iterations;
    for (int i = 0; i < n; ++i) du[i] = -R[i];
    if (!LuSolve(n, A.data(), du.data())) break;
    double alpha = 1, phi_trial = 0;
    for (int ls = 0; ls < 10; ++ls) {
      for (int i = 0; i < n; ++i) trial[i] = u[i] + alpha * du[i];
      phi_trial = evaluate(trial, true);
      if (phi_trial <= (1 - 1e-4 * alpha) * phi || phi == 0) break;
      alpha *= 0.5;
    }
    u = trial;
    phi = phi_trial;
    last_du = 0;
    double unorm = 0;
    for (int i = 0; i < n; ++i) {
      last_du = std::max(last_du, std::abs(alpha * du[i]));
      unorm = std::max(unorm, std::abs(u[i]));
    }
    if (!std::isfinite(last_du)) break;
    if (last_du < settings_.velocity_tolerance * (1 + unorm)) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    // Name the largest residual row: a contact's or a joint's mobility.
    evaluate(u, false);
    int worst = 0;
    for (int i = 1; i < n; ++i)
      if (!(std::abs(R[i]) <= std::abs(R[worst]))) worst = i;
    std::string where = joints_ ? joints_->MobilityName(worst) : "";
    double best = 0;
    for (const Active& ac : active_)
      for (const auto& [j, c] : ac.columns)
        if (j == worst && c.norm() > best) {
          best = c.norm();
          where = "contact " + contacts_[ac.index].name;
        }
    char buf[200];
    std::snprintf(buf, sizeof buf, "residual %.3g at mobility %d (%s), last update %.3g after %d iterations",
                  std::abs(R[worst]), worst, where.empty() ? "body" : where.c_str(), last_du,
                  settings_.max_newton_iterations);
    *why = buf;
    return false;
  }
  // Accept: the forces that acted (evaluated at the accepted u), then q1 = q0 + h N(q0) u1.
  for (const Active& ac : active_) force_[ac.index] = Vec3(ac.F[0], ac.F[1], ac.F[2]);
  for (int i = 0; i < n; ++i) uv[i] = u[i];
  matter_.multiplyByN(s, false, uv, qdot);
  Vector q1 = q0;
  for (int i = 0; i < q1.size(); ++i) q1[i] += h * qdot[i];
  s.updTime() += h;
  system_.realize(s, Stage::Time);
  if (kin_) kin_->NormalizeQuaternions(&q1[0]);
  s.updQ() = q1;
  s.updU() = uv;
  if (!kin_) matter_.normalizeQuaternions(s);
  ++stats_.substeps;
  return true;
}

}  // namespace salamander::step
