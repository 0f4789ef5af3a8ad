#include "step/implicit_stepper.hpp"


#include <memory>
#include <stdexcept>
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
                                 ContactLaw law, const JointForceModel* joints, ImplicitSettings settings,
                                 const Force::Gravity* gravity)
    : system_(system),
      matter_(system.getMatterSubsystem()),
      contacts_(std::move(contacts)),
      law_(law),
      joints_(joints),
      settings_(settings),
      force_(contacts_.size(), Vec3(0)),
      own_kinematics_(TreeDynamics::Supports(matter_)),
      gravity_(gravity) {
  if (settings_.multirate && !own_kinematics_)
    throw std::invalid_argument("the multi-rate implicit tick needs a tree of Pin, Universal and Free mobilizers");
  for (const PointContact& c : contacts_) {
    const auto it = std::find(slot_body_.begin(), slot_body_.end(), c.body);
    slot_of_contact_.push_back(static_cast<int>(it - slot_body_.begin()));
    if (it == slot_body_.end()) slot_body_.push_back(c.body);
  }
  slot_X_.resize(slot_body_.size());
  slot_V_.resize(slot_body_.size());
}

void ImplicitStepper::Advance(State& s, double dt, int substeps) {
  if (settings_.multirate) {
    AdvanceMultirate(s, dt, substeps);
    return;
  }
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

// In-place LU with partial pivoting of the n x n row-major matrix A (the row swaps in piv).
// False if singular. Small dense systems (n is the tree's mobility count, ~40): at this size
// this plain loop, vectorised by the compiler, took fewer instructions than Eigen's
// PartialPivLU (measured with callgrind on walking, 2026-12-22).
bool LuFactor(int n, double* A, int* piv) {
  for (int k = 0; k < n; ++k) {
    int p = k;
    double best = std::abs(A[k * n + k]);
    for (int i = k + 1; i < n; ++i)
      if (std::abs(A[i * n + k]) > best) {
        best = std::abs(A[i * n + k]);
        p = i;
      }
    if (!(best > 0)) return false;
    piv[k] = p;
    if (p != k)
      for (int j = 0; j < n; ++j) std::swap(A[k * n + j], A[p * n + j]);
    const double inv = 1 / A[k * n + k];
    for (int i = k + 1; i < n; ++i) {
      double* ri = A + i * n;
      const double f = ri[k] * inv;
      ri[k] = f;
      if (f == 0) continue;
      const double* rk = A + k * n;
      for (int j = k + 1; j < n; ++j) ri[j] -= f * rk[j];
    }
  }
  return true;
}

// Solves A x = b into b with LuFactor's result.
void LuSolve(int n, const double* LU, const int* piv, double* b) {
  // The row swaps first, all of them (the factors' rows were swapped whole), then L y = P b.
  for (int k = 0; k < n; ++k)
    if (piv[k] != k) std::swap(b[k], b[piv[k]]);
  for (int k = 0; k < n; ++k) {
    const double bk = b[k];
    if (bk != 0)
      for (int i = k + 1; i < n; ++i) b[i] -= LU[i * n + k] * bk;
  }
  for (int i = n - 1; i >= 0; --i) {
    double x = b[i];
    for (int j = i + 1; j < n; ++j) x -= LU[i * n + j] * b[j];
    b[i] = x / LU[i * n + i];
  }
}

}  // namespace

bool ImplicitStepper::SubStep(State& s, double h, std::string* why) {
  system_.realize(s, Stage::Dynamics);
  ++stats_.realizations;
  const int n = s.getNU();
  if (!dyn_ && own_kinematics_) dyn_ = std::make_unique<TreeDynamics>(matter_, s);
  // Explicit generalized forces minus the bias forces: -(C - f_applied).
  matter_.calcResidualForceIgnoringConstraints(s, system_.getMobilityForces(s, Stage::Dynamics),
                                               system_.getRigidBodyForces(s, Stage::Dynamics), Vector(),
                                               residual_);
  M_.resize(static_cast<size_t>(n) * n);
  if (dyn_) {
    dyn_->SetQ(&s.getQ()[0]);
    dyn_->MassMatrix(M_.data());
  } else {
    Matrix Ms;
    matter_.calcM(s, Ms);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M_[i * n + j] = Ms(i, j);
  }
  const size_t un = static_cast<size_t>(n);
  for (auto* v : {&a_, &u0_, &scale_, &fj_, &Kj_, &Dj_, &R_, &du_, &u_, &trial_}) v->resize(un);
  std::vector<double>&a = a_, &u0 = u0_, &scale = scale_;
  for (int i = 0; i < n; ++i) {
    a[i] = -residual_[i];
    u0[i] = s.getU()[i];
    scale[i] = 1 / M_[i * n + i];  // merit weights: R' diag(M)^-1 R, an energy scale per row
  }

  // Contacts that may touch during this sub-step, with their Jacobians at the sphere's lowest
  // point (nonzero columns only).
  for (size_t k = 0; k < slot_body_.size(); ++k) {
    const MobilizedBody& b = matter_.getMobilizedBody(slot_body_[k]);
    slot_X_[k] = b.getBodyTransform(s);
    slot_V_[k] = b.getBodyVelocity(s);
  }
  CollectContacts(s, h);
  const Vector q0 = s.getQ();
  const int nq = q0.size();
  if (!Newton(s, h, &q0[0], nq, false, why)) return false;
  const auto active = [this] { return std::make_pair(active_.begin(), active_.begin() + static_cast<std::ptrdiff_t>(n_active_)); };
  std::vector<double>& u = u_;
  Vector& uv = uv_;
  Vector& qdot = qdot_;
  // Accept: the forces that acted (evaluated at the accepted u), then q1 = q0 + h N(q0) u1.
  for (auto [it, end] = active(); it != end; ++it) force_[it->index] = Vec3(it->F[0], it->F[1], it->F[2]);
  for (int i = 0; i < n; ++i) uv[i] = u[i];
  matter_.multiplyByN(s, false, uv, qdot);
  Vector q1 = q0;
  for (int i = 0; i < q1.size(); ++i) q1[i] += h * qdot[i];
  s.updTime() += h;
  system_.realize(s, Stage::Time);
  if (dyn_) dyn_->NormalizeQuaternions(&q1[0]);
  s.updQ() = q1;
  s.updU() = uv;
  if (!dyn_) matter_.normalizeQuaternions(s);
  ++stats_.substeps;
  return true;
}

void ImplicitStepper::CollectContacts(const State& s, double h) {
  n_active_ = 0;
  for (size_t c = 0; c < contacts_.size(); ++c) {
    force_[c] = Vec3(0);
    const PointContact& sc = contacts_[c];
    const int slot = slot_of_contact_[c];
    const Transform& X = slot_X_[slot];
    const SpatialVec& V = slot_V_[slot];
    Vec3 point;
    const double depth0 = sc.shape.Lowest(X, &point);
    // The lowest point's material velocity (for a sphere, its centre's): v_B + w x r.
    const Vec3 r = sc.shape.kind == ContactShape::Kind::kSphere ? X.R() * sc.shape.centre : point - X.p();
    const double vz0 = V[1][2] + V[0][0] * r[1] - V[0][1] * r[0];
    if (std::max(depth0, depth0 - 2 * h * vz0) <= 0) continue;
    if (n_active_ == active_.size()) active_.emplace_back();
    Active& ac = active_[n_active_++];
    ac.index = c;
    ac.depth0 = depth0;
    ac.columns.clear();
    if (dyn_) {
      dyn_->StationJacobian(sc.body, point, &ac.columns);
    } else {
      const MobilizedBody& b = matter_.getMobilizedBody(sc.body);
      RowVector_<Vec3> JS;
      matter_.calcStationJacobian(s, sc.body, b.findStationAtGroundPoint(s, point), JS);
      for (int j = 0; j < JS.size(); ++j)
        if (JS[j] != Vec3(0)) ac.columns.emplace_back(j, JS[j]);
    }
  }
}

bool ImplicitStepper::Newton(const State& s, double h, const double* q0, int nq, bool own_n, std::string* why) {
  const auto active = [this] { return std::make_pair(active_.begin(), active_.begin() + static_cast<std::ptrdiff_t>(n_active_)); };

  const int n = static_cast<int>(u0_.size());
  const size_t un = static_cast<size_t>(n);
  const std::vector<double>&a = a_, &u0 = u0_, &scale = scale_;
  uv_.resize(n);
  qdot_.resize(nq);
  qt_.resize(static_cast<size_t>(nq));
  q0v_.resize(static_cast<size_t>(nq));
  A_.resize(un * un);
  Vector &uv = uv_, &qdot = qdot_;
  std::vector<double>&qt = qt_, &fj = fj_, &Kj = Kj_, &Dj = Dj_, &q0v = q0v_, &A = A_, &R = R_, &du = du_;
  for (int i = 0; i < nq; ++i) q0v[i] = q0[i];
  qd_.resize(static_cast<size_t>(nq));
  // Residual at u, its merit and (if jac) the Newton matrix A = dR/du.
  auto evaluate = [&](const std::vector<double>& u, bool jac) {
    for (int i = 0; i < n; ++i) {
      double mu = 0;
      for (int j = 0; j < n; ++j) mu += M_[i * n + j] * (u[j] - u0[j]);
      R[i] = mu - h * a[i];
    }
    if (jac) A = M_;
    if (joints_) {
      const double* qd = qd_.data();
      if (own_n) {
        dyn_->MultiplyByN(u.data(), qd_.data());
      } else {
        for (int i = 0; i < n; ++i) uv[i] = u[i];
        matter_.multiplyByN(s, false, uv, qdot);
        qd = &qdot[0];
      }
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
    for (auto [it, end] = active(); it != end; ++it) {
      Active& ac = *it;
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

  std::vector<double>&u = u_, &trial = trial_;
  u = u0;
  piv_.resize(un);
  bool converged = false;
  double last_du = 0, prev_du = 0;
  // Simplified Newton: the matrix is factored at the start and again only when the iteration
  // stops contracting fast (|du| falling by less than 4x, or the line search cutting the step);
  // otherwise the factors are reused. The converged u meets the same tolerance either way.
  double phi = evaluate(u, true);
  bool factored = false;
  for (int it = 0; it < settings_.max_newton_iterations; ++it) {
    ++stats_.newton_iterations;
    if (!factored) {
      ++stats_.factorizations;
      if (!LuFactor(n, A.data(), piv_.data())) break;
      factored = true;
    }
    for (int i = 0; i < n; ++i) du[i] = -R[i];
    LuSolve(n, A.data(), piv_.data(), du.data());
    double alpha = 1, phi_trial = 0;
    for (int ls = 0; ls < 10; ++ls) {
      for (int i = 0; i < n; ++i) trial[i] = u[i] + alpha * du[i];
      phi_trial = evaluate(trial, false);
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
    if (alpha < 1 || (it > 0 && last_du > 0.25 * prev_du)) {
      phi = evaluate(u, true);  // the matrix at the current u, factored next iteration
      factored = false;
    }
    prev_du = last_du;
  }
  if (!converged) {
    // Name the largest residual row: a contact's or a joint's mobility.
    evaluate(u, false);
    int worst = 0;
    for (int i = 1; i < n; ++i)
      if (!(std::abs(R[i]) <= std::abs(R[worst]))) worst = i;
    std::string where = joints_ ? joints_->MobilityName(worst) : "";
    double best = 0;
    for (auto [it, end] = active(); it != end; ++it)
      for (const auto& [j, c] : it->columns)
        if (j == worst && c.norm() > best) {
          best = c.norm();
          where = "contact " + contacts_[it->index].name;
        }
    char buf[200];
    std::snprintf(buf, sizeof buf, "residual %.3g at mobility %d (%s), last update %.3g after %d iterations",
                  std::abs(R[worst]), worst, where.empty() ? "body" : where.c_str(), last_du,
                  settings_.max_newton_iterations);
    *why = buf;
    return false;
  }
  return true;
}


void ImplicitStepper::AdvanceMultirate(State& s, double dt, int substeps) {
  // One realization: the applied forces other than the stepper's own (water, external) at the
  // tick's start, as generalized forces f_other = f_applied - G(q0), held over the tick.
  system_.realize(s, Stage::Dynamics);
  ++stats_.realizations;
  if (!dyn_) dyn_ = std::make_unique<TreeDynamics>(matter_, s);
  const int n = s.getNU(), nq = s.getNQ();
  matter_.calcResidualForceIgnoringConstraints(s, system_.getMobilityForces(s, Stage::Dynamics),
                                               system_.getRigidBodyForces(s, Stage::Dynamics), Vector(),
                                               residual_);
  qm_.resize(static_cast<size_t>(nq));
  um_.resize(static_cast<size_t>(n));
  fother_.resize(static_cast<size_t>(n));
  tau_.resize(static_cast<size_t>(n));
  for (int i = 0; i < nq; ++i) qm_[i] = s.getQ()[i];
  for (int i = 0; i < n; ++i) um_[i] = s.getU()[i];
  const Vec3 g = gravity_ ? gravity_->getGravityVector(s) : Vec3(0);
  dyn_->SetQ(qm_.data());
  dyn_->SetU(um_.data());
  dyn_->BiasForces(g, tau_.data());
  // residual = C - f_applied and tau = C - G, so f_applied - G = tau - residual.
  for (int i = 0; i < n; ++i) fother_[i] = tau_[i] - residual_[i];

  const double t0 = s.getTime(), h = dt / substeps;
  double t = t0;
  for (int k = 0; k < substeps; ++k) {
    const double hk = k + 1 == substeps ? t0 + dt - t : h;
    std::string why;
    qstart_ = qm_;
    ustart_ = um_;
    if (SubStepOwn(s, hk, &why)) {
      t += hk;
      continue;
    }
    bool done = false;
    for (int level = 1; level <= settings_.max_halvings && !done; ++level) {
      ++stats_.retries;
      qm_ = qstart_;
      um_ = ustart_;
      const int pieces = 1 << level;
      done = true;
      for (int p = 0; p < pieces && done; ++p) done = SubStepOwn(s, hk / pieces, &why);
    }
    if (!done) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "t=%.6f s: implicit step failed to converge (sub-step %.3g s, halved %d times): ",
                    t, hk, settings_.max_halvings);
      system_.realize(s, Stage::Velocity);
      throw DivergenceError(buf + why);
    }
    t += hk;
  }
  s.updTime() = t0 + dt;
  Vector& q = s.updQ();
  for (int i = 0; i < nq; ++i) q[i] = qm_[i];
  Vector& u = s.updU();
  for (int i = 0; i < n; ++i) u[i] = um_[i];
  system_.realize(s, Stage::Velocity);
}

bool ImplicitStepper::SubStepOwn(const State& s, double h, std::string* why) {
  const int n = static_cast<int>(um_.size()), nq = static_cast<int>(qm_.size());
  const size_t un = static_cast<size_t>(n);
  dyn_->SetQ(qm_.data());
  dyn_->SetU(um_.data());
  const Vec3 g = gravity_ ? gravity_->getGravityVector(s) : Vec3(0);
  dyn_->BiasForces(g, tau_.data());
  M_.resize(un * un);
  dyn_->MassMatrix(M_.data());
  for (auto* v : {&a_, &u0_, &scale_, &fj_, &Kj_, &Dj_, &R_, &du_, &u_, &trial_}) v->resize(un);
  for (int i = 0; i < n; ++i) {
    a_[i] = fother_[i] - tau_[i];
    u0_[i] = um_[i];
    scale_[i] = 1 / M_[i * n + i];
  }
  for (size_t k = 0; k < slot_body_.size(); ++k) {
    slot_X_[k] = dyn_->BodyTransform(slot_body_[k]);
    slot_V_[k] = dyn_->BodyVelocity(slot_body_[k]);
  }
  CollectContacts(s, h);
  if (!Newton(s, h, qm_.data(), nq, true, why)) return false;
  for (size_t k = 0; k < n_active_; ++k) force_[active_[k].index] = Vec3(active_[k].F[0], active_[k].F[1], active_[k].F[2]);
  qd_.resize(static_cast<size_t>(nq));
  dyn_->MultiplyByN(u_.data(), qd_.data());
  for (int i = 0; i < nq; ++i) qm_[i] += h * qd_[i];
  dyn_->NormalizeQuaternions(qm_.data());
  um_ = u_;
  ++stats_.substeps;
  return true;
}

}  // namespace salamander::step
