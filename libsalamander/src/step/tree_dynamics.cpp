// gcc 12 reports SimTK's Mat33/Rotation fill loops (Vec.h) as out of bounds when they are
// value-initialised in a vector (a known false positive; implicit_stepper.hpp avoids Mat33 for
// the same reason). This unit's 3x3 arithmetic is SimTK's own.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include "step/tree_dynamics.hpp"

#include <cmath>
#include <stdexcept>

namespace salamander::step {

using namespace SimTK;

namespace {

// |d|^2 E - d d': the parallel-axis term per unit mass.
Mat33 Shift(const Vec3& d) {
  const double d2 = dot(d, d);
  Mat33 S;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S(i, j) = (i == j ? d2 : 0.0) - d[i] * d[j];
  return S;
}

Mat33 Rotated(const Rotation& R, const Mat33& I_B) { return R.asMat33() * I_B * ~R.asMat33(); }

}  // namespace

bool TreeDynamics::Supports(const SimbodyMatterSubsystem& matter) {
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    if (!MobilizedBody::Pin::isInstanceOf(mb) && !MobilizedBody::Universal::isInstanceOf(mb) &&
        !MobilizedBody::Free::isInstanceOf(mb))
      return false;
  }
  return true;
}

TreeDynamics::TreeDynamics(const SimbodyMatterSubsystem& matter, const State& s) : matter_(matter) {
  nq_ = s.getNQ();
  nu_ = s.getNU();
  const int nb = matter.getNumBodies();
  layout_.resize(nb);
  path_.assign(nb, {});
  children_.assign(nb, {});
  body_of_.assign(nu_, 0);
  axis_in_body_.assign(nu_, 0);
  for (MobilizedBodyIndex b(1); b < nb; ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    Layout& L = layout_[b];
    L.parent = mb.getParentMobilizedBody().getMobilizedBodyIndex();
    if (L.parent >= b) throw std::logic_error("tree dynamics: a parent numbered after its child");
    children_[L.parent].push_back(b);
    L.kind = MobilizedBody::Pin::isInstanceOf(mb)         ? Kind::kPin
             : MobilizedBody::Universal::isInstanceOf(mb) ? Kind::kUniversal
             : MobilizedBody::Free::isInstanceOf(mb)      ? Kind::kFree
                                                          : throw std::logic_error("tree dynamics: unsupported mobilizer");
    L.q0 = mb.getFirstQIndex(s);
    L.u0 = mb.getFirstUIndex(s);
    L.nu = mb.getNumU(s);
    if (L.kind == Kind::kFree) {
      if (mb.getNumQ(s) != 7) throw std::logic_error("tree dynamics: a Free mobilizer without quaternions");
      quaternion_q_.push_back(L.q0);
    }
    L.X_PF = mb.getDefaultInboardFrame();
    L.X_MB = ~mb.getDefaultOutboardFrame();
    const MassProperties& mp = mb.getBody().getDefaultRigidBodyMassProperties();
    L.mass = mp.getMass();
    L.com_B = mp.getMassCenter();
    L.Ic_B = mp.calcCentralInertia().toMat33();
    path_[b] = path_[L.parent];
    for (int k = 0; k < L.nu; ++k) {
      body_of_[L.u0 + k] = b;
      path_[b].push_back(L.u0 + k);
    }
    if (L.kind == Kind::kUniversal) axis_in_body_[L.u0 + 1] = 1;
  }
  X_GB_.assign(nb, Transform());
  R_GF_.assign(nb, Rotation());
  for (auto* v : {&o_M_, &c_, &cc_, &w_b_, &v_b_, &alpha_, &acc_, &F_, &N_}) v->assign(nb, Vec3(0));
  I_G_.assign(nb, Mat33(0));
  Icomp_.assign(nb, Mat33(0));
  mcomp_.assign(nb, 0.0);
  w_.assign(nu_, Vec3(0));
  v_.assign(nu_, Vec3(0));
  qcur_.assign(nq_, 0.0);
  ucur_.assign(nu_, 0.0);
}

void TreeDynamics::SetQ(const double* q) {
  for (int i = 0; i < nq_; ++i) qcur_[i] = q[i];
  const int nb = static_cast<int>(layout_.size());
  for (int b = 1; b < nb; ++b) {
    const Layout& L = layout_[b];
    const Transform X_GF = X_GB_[L.parent] * L.X_PF;
    Transform X_FM;
    const double* qb = q + L.q0;
    if (L.kind == Kind::kPin) {
      X_FM.updR().setRotationFromAngleAboutZ(qb[0]);
    } else if (L.kind == Kind::kUniversal) {
      X_FM.updR().setRotationFromTwoAnglesTwoAxes(BodyRotationSequence, qb[0], XAxis, qb[1], YAxis);
    } else {
      const double n = std::sqrt(qb[0] * qb[0] + qb[1] * qb[1] + qb[2] * qb[2] + qb[3] * qb[3]);
      X_FM.updR().setRotationFromQuaternion(Quaternion(Vec4(qb[0], qb[1], qb[2], qb[3]) / n, true));
      X_FM.updP() = Vec3(qb[4], qb[5], qb[6]);
    }
    const Transform X_GM = X_GF * X_FM;
    X_GB_[b] = X_GM * L.X_MB;
    R_GF_[b] = X_GF.R();
    o_M_[b] = X_GM.p();
    const Vec3& o = X_GB_[b].p();
    const Vec3 r = o - X_GM.p();
    auto rotation = [&](int u, const Vec3& axis) {
      w_[u] = axis;
      v_[u] = axis % r;
    };
    if (L.kind == Kind::kPin) {
      rotation(L.u0, Vec3(X_GF.R().z()));
    } else if (L.kind == Kind::kUniversal) {
      rotation(L.u0, Vec3(X_GF.R().x()));
      rotation(L.u0 + 1, Vec3(X_GM.R().y()));
    } else {
      for (int k = 0; k < 3; ++k) {
        rotation(L.u0 + k, Vec3(X_GF.R().col(k)));
        w_[L.u0 + 3 + k] = Vec3(0);
        v_[L.u0 + 3 + k] = Vec3(X_GF.R().col(k));
      }
    }
    c_[b] = X_GB_[b] * L.com_B;
    I_G_[b] = Rotated(X_GB_[b].R(), L.Ic_B);
  }
  // Composites, leaves first: mass, mass centre and central inertia of each subtree.
  for (int b = nb - 1; b >= 1; --b) {
    double m = layout_[b].mass;
    Vec3 mc = m * c_[b];
    for (int ch : children_[b]) {
      m += mcomp_[ch];
      mc += mcomp_[ch] * cc_[ch];
    }
    mcomp_[b] = m;
    cc_[b] = m > 0 ? mc / m : X_GB_[b].p();
    Mat33 I = I_G_[b] + layout_[b].mass * Shift(c_[b] - cc_[b]);
    for (int ch : children_[b]) I += Icomp_[ch] + mcomp_[ch] * Shift(cc_[ch] - cc_[b]);
    Icomp_[b] = I;
  }
}

void TreeDynamics::SetU(const double* u) {
  for (int i = 0; i < nu_; ++i) ucur_[i] = u[i];
  const int nb = static_cast<int>(layout_.size());
  for (int b = 1; b < nb; ++b) {
    const Layout& L = layout_[b];
    const int p = L.parent;
    const Vec3& o = X_GB_[b].p();
    Vec3 w = w_b_[p], v = v_b_[p] + w_b_[p] % (o - X_GB_[p].p());
    for (int k = 0; k < L.nu; ++k) {
      const int i = L.u0 + k;
      w += w_[i] * u[i];
      v += v_[i] * u[i];
    }
    w_b_[b] = w;
    v_b_[b] = v;
  }
}

void TreeDynamics::MassMatrix(double* M) const {
  for (int i = 0; i < nu_ * nu_; ++i) M[i] = 0;
  for (int i = 0; i < nu_; ++i) {
    const int bi = body_of_[i];
    const Vec3& oi = X_GB_[bi].p();
    const Vec3 d = cc_[bi] - oi;
    const double m = mcomp_[bi];
    for (int j : path_[bi]) {
      // Column j shifted to body i's origin, and the momentum of i's subtree moving with it.
      const Vec3 vj = v_[j] + w_[j] % (oi - X_GB_[body_of_[j]].p());
      const Vec3 L = m * (vj + w_[j] % d);
      const Vec3 H = Icomp_[bi] * w_[j] + d % L;
      const double mij = dot(w_[i], H) + dot(v_[i], L);
      M[i * nu_ + j] = mij;
      M[j * nu_ + i] = mij;
    }
  }
}

void TreeDynamics::StationJacobian(MobilizedBodyIndex body, const Vec3& p,
                                   std::vector<std::pair<int, Vec3>>* columns) const {
  columns->clear();
  for (int j : path_[body]) columns->emplace_back(j, v_[j] + w_[j] % (p - X_GB_[body_of_[j]].p()));
}

void TreeDynamics::BiasForces(const Vec3& g, double* tau) {
  const int nb = static_cast<int>(layout_.size());
  // Outward: accelerations with u' = 0 and the ground accelerating at -g.
  alpha_[0] = Vec3(0);
  acc_[0] = -g;
  for (int b = 1; b < nb; ++b) {
    const Layout& L = layout_[b];
    const int p = L.parent;
    const Vec3 &wp = w_b_[p], &wb = w_b_[b];
    Vec3 alpha = alpha_[p];
    for (int k = 0; k < L.nu; ++k) {
      const int i = L.u0 + k;
      if (w_[i] == Vec3(0)) continue;
      alpha += ((axis_in_body_[i] ? wb : wp) % w_[i]) * ucur_[i];
    }
    // The M origin as a point of the parent, plus (Free) its velocity in F.
    const Vec3 d = o_M_[b] - X_GB_[p].p();
    Vec3 aM = acc_[p] + alpha_[p] % d + wp % (wp % d);
    if (L.kind == Kind::kFree) {
      const Vec3 vrel = R_GF_[b] * Vec3(ucur_[L.u0 + 3], ucur_[L.u0 + 4], ucur_[L.u0 + 5]);
      aM += 2.0 * (wp % vrel);
    }
    const Vec3 e = X_GB_[b].p() - o_M_[b];
    alpha_[b] = alpha;
    acc_[b] = aM + alpha % e + wb % (wb % e);
  }
  // The force each body needs (about its origin), summed inward over subtrees.
  for (int b = nb - 1; b >= 1; --b) {
    const Vec3& o = X_GB_[b].p();
    const Vec3 r = c_[b] - o;
    const Vec3 &wb = w_b_[b], &al = alpha_[b];
    const Vec3 ac = acc_[b] + al % r + wb % (wb % r);
    Vec3 F = layout_[b].mass * ac;
    Vec3 N = I_G_[b] * al + wb % (I_G_[b] * wb) + r % F;
    for (int ch : children_[b]) {
      F += F_[ch];
      N += N_[ch] + (X_GB_[ch].p() - o) % F_[ch];
    }
    F_[b] = F;
    N_[b] = N;
  }
  for (int i = 0; i < nu_; ++i) {
    const int b = body_of_[i];
    tau[i] = dot(w_[i], N_[b]) + dot(v_[i], F_[b]);
  }
}

void TreeDynamics::MultiplyByN(const double* u, double* qdot) const {
  const int nb = static_cast<int>(layout_.size());
  for (int b = 1; b < nb; ++b) {
    const Layout& L = layout_[b];
    if (L.kind != Kind::kFree) {
      for (int k = 0; k < L.nu; ++k) qdot[L.q0 + k] = u[L.u0 + k];
      continue;
    }
    // Quaternion rate for the angular velocity in F: q' = 1/2 (0, w) * q.
    const double* q = qcur_.data() + L.q0;
    const double w0 = u[L.u0], w1 = u[L.u0 + 1], w2 = u[L.u0 + 2];
    double* qd = qdot + L.q0;
    qd[0] = 0.5 * (-w0 * q[1] - w1 * q[2] - w2 * q[3]);
    qd[1] = 0.5 * (w0 * q[0] + w1 * q[3] - w2 * q[2]);
    qd[2] = 0.5 * (-w0 * q[3] + w1 * q[0] + w2 * q[1]);
    qd[3] = 0.5 * (w0 * q[2] - w1 * q[1] + w2 * q[0]);
    for (int k = 0; k < 3; ++k) qd[4 + k] = u[L.u0 + 3 + k];
  }
}

void TreeDynamics::NormalizeQuaternions(double* q) const {
  for (int i : quaternion_q_) {
    const double norm = std::sqrt(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] + q[i + 3] * q[i + 3]);
    for (int k = 0; k < 4; ++k) q[i + k] /= norm;
  }
}

}  // namespace salamander::step

#pragma GCC diagnostic pop
