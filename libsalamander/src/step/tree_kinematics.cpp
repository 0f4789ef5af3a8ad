#include "step/tree_kinematics.hpp"

#include <cmath>
#include <stdexcept>

namespace salamander::step {

using namespace SimTK;

bool TreeKinematics::Supports(const SimbodyMatterSubsystem& matter) {
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    if (!MobilizedBody::Pin::isInstanceOf(mb) && !MobilizedBody::Universal::isInstanceOf(mb) &&
        !MobilizedBody::Free::isInstanceOf(mb))
      return false;
  }
  return true;
}

TreeKinematics::TreeKinematics(const SimbodyMatterSubsystem& matter, const State& s) : matter_(matter) {
  nu_ = s.getNU();
  body_of_.assign(nu_, MobilizedBodyIndex(0));
  path_.assign(matter.getNumBodies(), {});
  kind_.assign(matter.getNumBodies(), Kind::kPin);
  // Bodies are numbered so that a parent comes before its children.
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter.getMobilizedBody(b);
    const MobilizedBodyIndex parent = mb.getParentMobilizedBody().getMobilizedBodyIndex();
    if (parent >= b) throw std::logic_error("tree kinematics: a parent numbered after its child");
    path_[b] = path_[parent];
    kind_[b] = MobilizedBody::Pin::isInstanceOf(mb)         ? Kind::kPin
               : MobilizedBody::Universal::isInstanceOf(mb) ? Kind::kUniversal
                                                            : Kind::kFree;
    if (kind_[b] == Kind::kFree) {
      if (mb.getNumQ(s) != 7) throw std::logic_error("tree kinematics: a Free mobilizer without quaternions");
      quaternion_q_.push_back(mb.getFirstQIndex(s));
    }
    for (int k = 0; k < mb.getNumU(s); ++k) {
      const int u = mb.getFirstUIndex(s) + k;
      body_of_[u] = b;
      path_[b].push_back(u);
    }
  }
  w_.assign(nu_, Vec3(0));
  v_.assign(nu_, Vec3(0));
  origin_.assign(matter.getNumBodies(), Vec3(0));
}

void TreeKinematics::Update(const State& s) {
  for (MobilizedBodyIndex b(1); b < matter_.getNumBodies(); ++b) {
    const MobilizedBody& mb = matter_.getMobilizedBody(b);
    const Transform& X_GB = mb.getBodyTransform(s);
    origin_[b] = X_GB.p();
    const Transform X_GF = mb.getParentMobilizedBody().getBodyTransform(s) * mb.getInboardFrame(s);
    const Transform X_GM = X_GB * mb.getOutboardFrame(s);
    const int u0 = mb.getFirstUIndex(s);
    // Rotation about an axis through the mobilizer's M origin: at the body origin v = w x r.
    const Vec3 r = X_GB.p() - X_GM.p();
    auto rotation = [&](int u, const Vec3& axis) {
      w_[u] = axis;
      v_[u] = axis % r;
    };
    if (kind_[b] == Kind::kPin) {
      rotation(u0, Vec3(X_GF.R().z()));
    } else if (kind_[b] == Kind::kUniversal) {
      // About F's x, then about the new y (M's y).
      rotation(u0, Vec3(X_GF.R().x()));
      rotation(u0 + 1, Vec3(X_GM.R().y()));
    } else {
      // Free: w_FM then v_FM, both in F.
      for (int k = 0; k < 3; ++k) {
        rotation(u0 + k, Vec3(X_GF.R().col(k)));
        w_[u0 + 3 + k] = Vec3(0);
        v_[u0 + 3 + k] = Vec3(X_GF.R().col(k));
      }
    }
  }
  matter_.calcCompositeBodyInertias(s, composite_);
}

void TreeKinematics::NormalizeQuaternions(double* q) const {
  for (int i : quaternion_q_) {
    const double norm = std::sqrt(q[i] * q[i] + q[i + 1] * q[i + 1] + q[i + 2] * q[i + 2] + q[i + 3] * q[i + 3]);
    for (int k = 0; k < 4; ++k) q[i + k] /= norm;
  }
}

void TreeKinematics::MassMatrix(double* M) const {
  for (int i = 0; i < nu_ * nu_; ++i) M[i] = 0;
  for (int i = 0; i < nu_; ++i) {
    const MobilizedBodyIndex bi = body_of_[i];
    const Vec3& oi = origin_[bi];
    for (int j : path_[bi]) {
      // Column j shifted to body i's origin, times the composite inertia of i's subtree.
      const Vec3 vj = v_[j] + w_[j] % (oi - origin_[body_of_[j]]);
      const SpatialVec h = composite_[bi] * SpatialVec(w_[j], vj);
      const double mij = dot(w_[i], h[0]) + dot(v_[i], h[1]);
      M[i * nu_ + j] = mij;
      M[j * nu_ + i] = mij;
    }
  }
}

void TreeKinematics::StationJacobian(MobilizedBodyIndex body, const Vec3& p,
                                     std::vector<std::pair<int, Vec3>>* columns) const {
  columns->clear();
  for (int j : path_[body]) columns->emplace_back(j, v_[j] + w_[j] % (p - origin_[body_of_[j]]));
}

}  // namespace salamander::step
