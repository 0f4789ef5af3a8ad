// The salamander as a Simbody system (DESIGN 4-6, 8).
//
// Tree: the free root is trunk2; the axial chain runs to the head and to the tail tip from it.
// Axial yaw joints are Pins about the vertical axis; trunk0-tail7 is a Universal (yaw, then
// pitch about the yawed lateral axis); each hip/shoulder is a Universal (protraction about
// the body-fixed vertical axis, then abduction about the horizontal axis perpendicular to the
// thigh); each knee/elbow a Pin about an axis fixed in the thigh, parallel to the trunk at rest.
//
// Solids: axial segments are elliptic cylinders (length along x, width along y, height along z)
// of uniform density, frame at the centre; thighs and shanks are solid cylinders, frame at the
// proximal joint. The foot is a contact sphere of the shank's radius at the shank tip (no mass).
//
// All forces of the model (muscles, joint stops, the passive tail pitch spring, ground contact,
// water drag and buoyancy, test forces) are one Force::Custom element; activations are a
// discrete state variable (sample-and-hold over one control step).
#include "salamander/simulation.hpp"

#include <Simbody.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace salamander {

using namespace SimTK;


namespace {

constexpr double kGravity = 9.81;

// Inertia of an elliptic cylinder about its centre: axis x, semi-axes a (y), b (z).
Inertia EllipticCylinderInertia(double m, double L, double a, double b) {
  return Inertia(m * (a * a + b * b) / 4, m * (L * L / 12 + b * b / 4),
                 m * (L * L / 12 + a * a / 4));
}

// Inertia of a solid cylinder about its centre with unit axis d (radius r, length L).
Inertia CylinderInertia(double m, double L, double r, const UnitVec3& d) {
  const double ia = m * r * r / 2, it = m * (3 * r * r + L * L) / 12, k = ia - it;
  // I = it 1 + (ia - it) d d^T, written out (Simbody's Mat33(1) trips gcc's -Warray-bounds).
  return Inertia(Vec3(it + k * d[0] * d[0], it + k * d[1] * d[1], it + k * d[2] * d[2]),
                 Vec3(k * d[0] * d[1], k * d[0] * d[2], k * d[1] * d[2]));
}

struct JointInfo {
  std::string name;
  MobilizedBodyIndex mobod;
  int qi = 0;             // which q of the mobilizer
  int q = -1, u = -1;     // its index in the system's q and u (set once the model is realized)
  double sign = 1;        // angle = offset + sign * q
  double offset = 0;
  double rest = 0;
  double lo = -Infinity, hi = Infinity;
  int muscle_pos = -1, muscle_neg = -1;  // muscle pulling +angle / -angle
  MuscleParams mp;
  bool passive_spring = false;  // tail pitch: gamma/delta only, no muscles
};

struct ContactPoint {
  std::string name;
  MobilizedBodyIndex body;
  Vec3 centre;  // sphere centre in the body frame
  double radius;
  double mu;
  int limb;  // 0..3 for feet, -1 for the tail
};

struct LegGeom {
  UnitVec3 thigh_dir, shank_dir;  // in thigh/shank frames (equal at rest)
  double thigh_len, shank_len, radius;
};

}  // namespace

class ModelForces : public Force::Custom::Implementation {
 public:
  explicit ModelForces(Simulation::Impl* sim) : sim_(sim) {}
  void calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                 Vector& mobility_forces) const override;
  Real calcPotentialEnergy(const State&) const override { return 0; }
  void realizeTopology(State& s) const override;
  void realizeVelocity(const State& s) const override;

 private:
  Simulation::Impl* sim_;
};

struct Simulation::Impl {
  ModelParams model;
  SimulationSettings settings;
  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  GeneralForceSubsystem forces{system};
  Force::Gravity gravity;  // a handle; the force subsystem owns the element
  std::vector<MobilizedBody> segments;  // 15 axial then 8 leg segments, SegmentNames() order
  std::vector<double> seg_len, seg_a, seg_b;  // axial: length, semi-width, semi-height
  std::array<LegGeom, 4> legs;
  std::vector<JointInfo> joints;
  std::vector<ContactPoint> contacts;
  std::vector<std::string> joint_names = JointNames(), muscle_names = MuscleNames(),
                           segment_names = SegmentNames();
  std::map<std::string, size_t> muscle_index, joint_index, segment_index;
  mutable DiscreteVariableIndex act_var;
  mutable DiscreteVariableIndex anchor_var;  // elastic friction: ground anchor (x, y) per contact
  bool elastic = false;
  std::vector<Vec3> external_force;  // per segment
  double total_mass = 0;
  State state;
  std::unique_ptr<Integrator> integ;
  bool initialized = false;
  bool dirty = false;
  Stage dirty_stage = Stage::Infinity;
  std::vector<double> activations;
  int64_t tick = 0;
  double heading = 0;
  double muscle_work = 0;
  double root_z0 = 0;

  Impl(const ModelParams& m, const SimulationSettings& s) : model(m), settings(s) {}

  SubsystemIndex force_subsys() const { return forces.getMySubsystemIndex(); }
  const State& S() const { return initialized ? integ->getAdvancedState() : state; }
  State& MutS(Stage stage) {
    if (initialized) {
      dirty = true;
      dirty_stage = std::min(dirty_stage, stage);
      return integ->updAdvancedState();
    }
    return state;
  }
  const Vector& Activations(const State& s) const {
    return Value<Vector>::downcast(s.getDiscreteVariable(force_subsys(), act_var)).get();
  }
  double Angle(const State& s, const JointInfo& j) const {
    return j.offset + j.sign * s.getQ()[j.q];
  }
  double Rate(const State& s, const JointInfo& j) const { return j.sign * s.getU()[j.u]; }
  const Vector& Anchors(const State& s) const {
    return Value<Vector>::downcast(s.getDiscreteVariable(force_subsys(), anchor_var)).get();
  }
  // Net muscle-pair (or passive spring) torque in the joint's angle sense.
  double MuscleTorque(const State& s, const Vector& E, const JointInfo& j) const {
    const double d = Angle(s, j) - j.rest, w = Rate(s, j);
    if (j.passive_spring) return -j.mp.gamma * d - j.mp.delta * w;
    const double ea = E[j.muscle_pos], eb = E[j.muscle_neg];
    return j.mp.alpha * (ea - eb) - (j.mp.beta * (ea + eb) + j.mp.gamma) * d -
           (j.mp.delta + model.extra_damping) * w;
  }
  double StopTorque(const State& s, const JointInfo& j) const {
    const double a = Angle(s, j), w = Rate(s, j);
    if (a > j.hi) return -model.stop_stiffness * (a - j.hi) - (w > 0 ? model.stop_damping * w : 0);
    if (a < j.lo) return -model.stop_stiffness * (a - j.lo) - (w < 0 ? model.stop_damping * w : 0);
    return 0;
  }
  double MusclePower(const State& s) const {
    const Vector& E = Activations(s);
    double p = 0;
    for (const auto& j : joints)
      if (!j.passive_spring) p += std::max(0.0, MuscleTorque(s, E, j) * Rate(s, j));
    return p;
  }
  // Contact of one sphere with the ground plane z = 0: force on the body at the contact point.
  bool ContactForce(const State& s, size_t ci, Vec3* point, Vec3* force) const {
    const ContactPoint& c = contacts[ci];
    const MobilizedBody& b = matter.getMobilizedBody(c.body);
    const Vec3 p = b.findStationLocationInGround(s, c.centre);
    const double depth = c.radius - p[2];
    if (depth <= 0) return false;
    const Vec3 cp = p - Vec3(0, 0, c.radius);
    const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, cp));
    const double fn = std::max(0.0, model.contact_stiffness * std::pow(depth, 1.5) *
                                        (1 - 1.5 * model.contact_dissipation * v[2]));
    Vec3 f(0, 0, fn);
    if (elastic) {
      // Spring-damper to the anchor, capped at mu F_n (the anchor slides after the step).
      const Vector& A = Anchors(s);
      const double ax = std::isfinite(A[2 * ci]) ? A[2 * ci] : cp[0];
      const double ay = std::isfinite(A[2 * ci + 1]) ? A[2 * ci + 1] : cp[1];
      double fx = -model.friction_stiffness * (cp[0] - ax) - model.friction_damping * v[0];
      double fy = -model.friction_stiffness * (cp[1] - ay) - model.friction_damping * v[1];
      const double ft = std::sqrt(fx * fx + fy * fy), lim = c.mu * fn;
      if (ft > lim) {
        fx *= lim / ft;
        fy *= lim / ft;
      }
      f[0] = fx;
      f[1] = fy;
    } else {
      const double vt = std::sqrt(v[0] * v[0] + v[1] * v[1]);
      const double scale = c.mu * fn / std::max(vt, model.transition_velocity);
      f[0] = -scale * v[0];
      f[1] = -scale * v[1];
    }
    *point = cp;
    *force = f;
    return true;
  }
  Vec3 WaterForce(const State& s, size_t seg) const {
    const MobilizedBody& b = segments[seg];
    const Rotation& R = b.getBodyRotation(s);
    const double rho = model.water_density;
    if (seg < 15) {
      const Vec3 v = ~R * b.findStationVelocityInGround(s, Vec3(0));
      const double L = seg_len[seg], w = 2 * seg_a[seg], h = 2 * seg_b[seg];
      const Vec3 area(M_PI * w * h / 4, L * h, L * w);
      const Vec3 coef(model.drag_along, model.drag_across, model.drag_across);
      Vec3 f;
      for (int k = 0; k < 3; ++k) f[k] = -0.5 * rho * coef[k] * area[k] * v[k] * std::abs(v[k]);
      return R * f;
    }
    const LegGeom& g = legs[(seg - 15) / 2];
    const bool thigh = ((seg - 15) % 2) == 0;
    const double L = thigh ? g.thigh_len : g.shank_len, d = 2 * g.radius;
    const UnitVec3& dir = thigh ? g.thigh_dir : g.shank_dir;
    const Vec3 centre = Vec3(dir) * (L / 2);
    const Vec3 v = ~R * b.findStationVelocityInGround(s, centre);
    const double va = dot(v, Vec3(dir));
    const Vec3 vc = v - va * Vec3(dir);
    const Vec3 f = -0.5 * rho * model.drag_along * (M_PI * d * d / 4) * va * std::abs(va) * Vec3(dir) -
                   0.5 * rho * model.drag_across * (L * d) * vc.norm() * vc;
    return R * f;
  }
  Vec3 SegmentCentreStation(size_t seg) const {
    if (seg < 15) return Vec3(0);
    const LegGeom& g = legs[(seg - 15) / 2];
    const bool thigh = ((seg - 15) % 2) == 0;
    return thigh ? Vec3(g.thigh_dir) * (g.thigh_len / 2) : Vec3(g.shank_dir) * (g.shank_len / 2);
  }
  double LowestZ(const State& s, size_t seg) const {
    const Transform& X = segments[seg].getBodyTransform(s);
    const Mat33& R = X.R().asMat33();
    return X.p()[2] - (std::abs(R(2, 0)) * seg_len[seg] / 2 +
                       std::sqrt(std::pow(seg_a[seg] * R(2, 1), 2) + std::pow(seg_b[seg] * R(2, 2), 2)));
  }
  double Heading(const State& s) const {
    const Vec3 d = segments[2].getBodyOriginLocation(s) - segments[6].getBodyOriginLocation(s);
    return std::atan2(d[1], d[0]);
  }

  void Build();
  void Place();
  void MakeIntegrator();
  void CheckHealth();
};

void ModelForces::realizeTopology(State& s) const {
  sim_->act_var = s.allocateDiscreteVariable(sim_->force_subsys(), Stage::Dynamics,
                                             new Value<Vector>(Vector(52, 0.0)));
  const int n = static_cast<int>(2 * sim_->contacts.size());
  sim_->anchor_var = s.allocateAutoUpdateDiscreteVariable(
      sim_->force_subsys(), Stage::Dynamics, new Value<Vector>(Vector(n, NaN)), Stage::Velocity);
}

void ModelForces::realizeVelocity(const State& s) const {
  const Simulation::Impl& m = *sim_;
  if (!m.elastic) return;
  // The anchors after this step: where the contact sticks, unchanged; where the spring exceeds
  // mu F_n, moved towards the contact point until it holds exactly mu F_n; off the ground, none.
  const Vector& A = m.Anchors(s);
  Vector& next = Value<Vector>::updDowncast(
                     s.updDiscreteVarUpdateValue(m.force_subsys(), m.anchor_var)).upd();
  for (size_t ci = 0; ci < m.contacts.size(); ++ci) {
    const int ix = static_cast<int>(2 * ci), iy = ix + 1;
    Vec3 p, f;
    if (m.settings.environment != Environment::kGround || !m.ContactForce(s, ci, &p, &f)) {
      next[ix] = next[iy] = NaN;
      continue;
    }
    double ax = std::isfinite(A[ix]) ? A[ix] : p[0], ay = std::isfinite(A[iy]) ? A[iy] : p[1];
    const double dx = p[0] - ax, dy = p[1] - ay, d = std::sqrt(dx * dx + dy * dy);
    const double dmax = m.contacts[ci].mu * f[2] / m.model.friction_stiffness;
    if (d > dmax) {
      ax = p[0] - dx * dmax / d;
      ay = p[1] - dy * dmax / d;
    }
    next[ix] = ax;
    next[iy] = ay;
  }
  s.markDiscreteVarUpdateValueRealized(m.force_subsys(), m.anchor_var);
}

void ModelForces::calcForce(const State& s, Vector_<SpatialVec>& body_forces, Vector_<Vec3>&,
                            Vector& mobility_forces) const {
  const Simulation::Impl& m = *sim_;
  const Vector& E = m.Activations(s);
  for (const JointInfo& j : m.joints) {
    double tau = m.MuscleTorque(s, E, j);
    if (j.lo > -Infinity) tau += m.StopTorque(s, j);
    mobility_forces[j.u] += j.sign * tau;
  }
  if (m.settings.environment == Environment::kGround) {
    for (size_t ci = 0; ci < m.contacts.size(); ++ci) {
      const ContactPoint& c = m.contacts[ci];
      Vec3 p, f;
      if (!m.ContactForce(s, ci, &p, &f)) continue;
      const MobilizedBody& b = m.matter.getMobilizedBody(c.body);
      b.applyForceToBodyPoint(s, b.findStationAtGroundPoint(s, p), f, body_forces);
    }
  } else {
    for (size_t i = 0; i < m.segments.size(); ++i) {
      const MobilizedBody& b = m.segments[i];
      const Vec3 station = m.SegmentCentreStation(i);
      b.applyForceToBodyPoint(s, station, m.WaterForce(s, i), body_forces);
      // Buoyancy cancels the gravity in force now (none when a test turned gravity off).
      const double g = m.gravity.getMagnitude(s);
      if (m.model.neutrally_buoyant && g > 0)
        b.applyForceToBodyPoint(s, station, Vec3(0, 0, b.getBodyMass(s) * g), body_forces);
    }
  }
  for (size_t i = 0; i < m.segments.size(); ++i)
    if (m.external_force[i] != Vec3(0))
      m.segments[i].applyForceToBodyPoint(s, m.SegmentCentreStation(i), m.external_force[i],
                                          body_forces);
}

void Simulation::Impl::Build() {
  for (size_t i = 0; i < muscle_names.size(); ++i) muscle_index[muscle_names[i]] = i;
  for (size_t i = 0; i < joint_names.size(); ++i) joint_index[joint_names[i]] = i;
  for (size_t i = 0; i < segment_names.size(); ++i) segment_index[segment_names[i]] = i;
  if (model.segments.size() != 15) throw std::invalid_argument("model needs 15 segments");

  gravity = Force::Gravity(forces, matter, -ZAxis, kGravity);
  segments.resize(23);
  seg_len.assign(23, 0);
  seg_a.assign(23, 0);
  seg_b.assign(23, 0);
  auto axial_body = [&](size_t i) {
    const SegmentParams& p = model.segments[i];
    seg_len[i] = p.length_m;
    seg_a[i] = p.width_m / 2;
    seg_b[i] = p.height_m / 2;
    Body::Rigid body(MassProperties(p.mass_kg, Vec3(0),
                                    EllipticCylinderInertia(p.mass_kg, p.length_m, seg_a[i], seg_b[i])));
    return body;
  };
  const std::vector<std::string> axial = AxialJointNames();
  std::map<std::string, JointInfo> by_name;

  // Root: trunk2 (index 4).
  segments[4] = MobilizedBody::Free(matter.Ground(), Transform(), axial_body(4), Transform());
  // Towards the head: child is the rostral segment; angle = +q (head turns left = bends left).
  for (int i = 3; i >= 0; --i) {
    const double Lp = model.segments[i + 1].length_m, Lc = model.segments[i].length_m;
    segments[i] = MobilizedBody::Pin(segments[i + 1], Transform(Vec3(Lp / 2, 0, 0)), axial_body(i),
                                     Transform(Vec3(-Lc / 2, 0, 0)));
    // joint named after the caudal segment: between segment i and i+1 -> name of i+1
    JointInfo j;
    j.name = i == 0 ? "neck" : model.segments[i + 1].name;
    j.mobod = segments[i].getMobilizedBodyIndex();
    j.sign = +1;
    by_name[j.name] = j;
  }
  // Towards the tail: child is the caudal segment; angle = -q.
  for (size_t i = 5; i < 15; ++i) {
    const double Lp = model.segments[i - 1].length_m, Lc = model.segments[i].length_m;
    if (model.segments[i].name == "tail7") {
      // F: x up, y left, z backward; a Universal yaws about x, then pitches about the new y.
      const Rotation R(Mat33(0, 0, -1, 0, 1, 0, 1, 0, 0), true);
      segments[i] = MobilizedBody::Universal(segments[i - 1], Transform(R, Vec3(-Lp / 2, 0, 0)),
                                             axial_body(i), Transform(R, Vec3(Lc / 2, 0, 0)));
      JointInfo y;
      y.name = "tail7";
      y.mobod = segments[i].getMobilizedBodyIndex();
      y.qi = 0;
      y.sign = -1;
      by_name[y.name] = y;
      JointInfo p;
      p.name = "tail_pitch";
      p.mobod = y.mobod;
      p.qi = 1;
      p.sign = -1;  // positive pitch about the lateral axis lifts the tail: slant down = -q
      by_name[p.name] = p;
    } else {
      segments[i] = MobilizedBody::Pin(segments[i - 1], Transform(Vec3(-Lp / 2, 0, 0)),
                                       axial_body(i), Transform(Vec3(Lc / 2, 0, 0)));
      JointInfo j;
      j.name = model.segments[i].name;
      j.mobod = segments[i].getMobilizedBodyIndex();
      j.sign = -1;
      by_name[j.name] = j;
    }
  }
  for (const auto& name : axial) {
    JointInfo j = by_name.at(name);
    const size_t k = &name - &axial[0];
    j.muscle_pos = static_cast<int>(muscle_index.at(name + "_left"));
    j.muscle_neg = static_cast<int>(muscle_index.at(name + "_right"));
    if (name == "neck" || name.rfind("trunk", 0) == 0) {
      j.mp = model.trunk;
    } else {
      j.mp = model.tail[k - 6];
    }
    joints.push_back(j);
  }
  {
    JointInfo p = by_name.at("tail_pitch");
    p.rest = model.tail_pitch_rest_rad;
    p.lo = model.tail_pitch_min_rad;
    p.hi = model.tail_pitch_max_rad;
    p.passive_spring = true;
    p.mp.gamma = model.tail_pitch_stiffness;
    p.mp.delta = model.tail_pitch_damping;
    joints.push_back(p);
  }

  // Legs.
  const char* limb_names[4] = {"lf", "rf", "lh", "rh"};
  for (int l = 0; l < 4; ++l) {
    const bool fore = l < 2;
    const double side = (l % 2 == 0) ? 1.0 : -1.0;  // left +y
    const LegPairParams& lp = fore ? model.fore : model.hind;
    size_t parent = 0;
    while (model.segments[parent].name != lp.segment) ++parent;
    const double a = seg_a[parent], b = seg_b[parent];
    const Vec3 hip(0, side * a * std::cos(model.attach_angle_rad), -b * std::sin(model.attach_angle_rad));
    // Hip frame F: x up (protraction axis), y forward (abduction axis after the yaw), z left.
    const Rotation RF(Mat33(0, 1, 0, 0, 0, 1, 1, 0, 0), true);
    const double e = model.thigh_elevation_rad;
    LegGeom& g = legs[l];
    g.thigh_len = lp.thigh.length_m;
    g.shank_len = lp.shank.length_m;
    g.radius = lp.shank.diameter_m / 2;
    // Thigh frame = hip F frame at rest (x up, y forward, z left).
    g.thigh_dir = UnitVec3(std::sin(e), 0, side * std::cos(e));
    const double s_ang = e - (M_PI - model.knee_rest_rad);  // shank angle above horizontal
    g.shank_dir = UnitVec3(std::sin(s_ang), 0, side * std::cos(s_ang));
    const double rt = lp.thigh.diameter_m / 2, rs = lp.shank.diameter_m / 2;
    Body::Rigid thigh(MassProperties(lp.thigh.mass_kg, Vec3(g.thigh_dir) * (g.thigh_len / 2),
                                     CylinderInertia(lp.thigh.mass_kg, g.thigh_len, rt, g.thigh_dir)
                                         .shiftFromMassCenter(-Vec3(g.thigh_dir) * (g.thigh_len / 2),
                                                              lp.thigh.mass_kg)));
    Body::Rigid shank(MassProperties(lp.shank.mass_kg, Vec3(g.shank_dir) * (g.shank_len / 2),
                                     CylinderInertia(lp.shank.mass_kg, g.shank_len, rs, g.shank_dir)
                                         .shiftFromMassCenter(-Vec3(g.shank_dir) * (g.shank_len / 2),
                                                              lp.shank.mass_kg)));
    MobilizedBody::Universal th(segments[parent], Transform(RF, hip), thigh, Transform());
    // Knee axis: the thigh frame's y (forward); the Pin turns about z, so rotate x by -90 deg.
    const Rotation RK(-M_PI / 2, XAxis);
    MobilizedBody::Pin sh(th, Transform(RK, Vec3(g.thigh_dir) * g.thigh_len), shank, Transform(RK));
    segments[15 + 2 * l] = th;
    segments[16 + 2 * l] = sh;
    const std::string ln = limb_names[l];
    // Left: +q0 (CCW from above) swings the leg back: protraction = -q0; right the reverse.
    JointInfo pro;
    pro.name = ln + "_protraction";
    pro.mobod = th.getMobilizedBodyIndex();
    pro.qi = 0;
    pro.sign = -side;
    pro.lo = -model.protraction_range_rad;
    pro.hi = model.protraction_range_rad;
    pro.muscle_pos = static_cast<int>(muscle_index.at(ln + "_protractor"));
    pro.muscle_neg = static_cast<int>(muscle_index.at(ln + "_retractor"));
    pro.mp = model.protractor_retractor;
    JointInfo abd;
    abd.name = ln + "_abduction";
    abd.mobod = th.getMobilizedBodyIndex();
    abd.qi = 1;
    abd.sign = side;  // rotation about forward: left -> up lifts the left leg
    abd.lo = model.abduction_min_rad;
    abd.hi = model.abduction_max_rad;
    abd.muscle_pos = static_cast<int>(muscle_index.at(ln + "_abductor"));
    abd.muscle_neg = static_cast<int>(muscle_index.at(ln + "_adductor"));
    abd.mp = model.abductor_adductor;
    JointInfo knee;
    knee.name = ln + (fore ? "_elbow" : "_knee");
    knee.mobod = sh.getMobilizedBodyIndex();
    knee.qi = 0;
    knee.sign = side;  // rotation about forward straightens the left leg
    knee.offset = model.knee_rest_rad;
    knee.rest = model.knee_rest_rad;
    knee.lo = model.knee_min_rad;
    knee.hi = model.knee_max_rad;
    knee.muscle_pos = static_cast<int>(muscle_index.at(ln + "_extensor"));
    knee.muscle_neg = static_cast<int>(muscle_index.at(ln + "_flexor"));
    knee.mp = model.extensor_flexor;
    joints.push_back(pro);
    joints.push_back(abd);
    joints.push_back(knee);
    contacts.push_back({ln + "_foot", sh.getMobilizedBodyIndex(), Vec3(g.shank_dir) * g.shank_len,
                        g.radius, model.foot_friction, l});
  }
  // Order joints as JointNames().
  std::vector<JointInfo> ordered;
  for (const auto& n : joint_names)
    for (const auto& j : joints)
      if (j.name == n) ordered.push_back(j);
  if (ordered.size() != joint_names.size()) throw std::logic_error("joint table incomplete");
  joints = ordered;

  // Tail contact: a sphere of half the segment height at the rear end of every tail segment.
  for (size_t i = 7; i < 15; ++i)
    contacts.push_back({model.segments[i].name, segments[i].getMobilizedBodyIndex(),
                        Vec3(-seg_len[i] / 2, 0, 0), seg_b[i], model.tail_friction, -1});

  external_force.assign(23, Vec3(0));
  elastic = model.friction_model == "elastic";
  Force::Custom(forces, new ModelForces(this));
  state = system.realizeTopology();
  total_mass = matter.calcSystemMass(system.getDefaultState());
  activations.assign(52, 0.0);
}

void Simulation::Impl::Place() {
  State& s = state;
  system.realizeModel(s);
  for (JointInfo& j : joints) {
    const MobilizedBody& b = matter.getMobilizedBody(j.mobod);
    j.q = b.getFirstQIndex(s) + j.qi;
    j.u = b.getFirstUIndex(s) + j.qi;
  }
  std::mt19937_64 rng(settings.seed);
  std::uniform_real_distribution<double> joint_noise(-M_PI / 180, M_PI / 180);
  std::uniform_real_distribution<double> height_noise(-0.5e-3, 0.5e-3);
  // Rest posture, then the seed's perturbation (joints +/-1 deg, release height +/-0.5 mm).
  for (const JointInfo& j : joints) {
    double a = j.rest;
    if (j.name == "tail_pitch") continue;
    if (settings.perturb) a += joint_noise(rng);
    matter.getMobilizedBody(j.mobod).setOneQ(s, j.qi, (a - j.offset) / j.sign);
  }
  const double dz = settings.perturb ? height_noise(rng) : 0.0;
  // Standing height: the lower pair of feet just touches the ground, 0.5 mm above it.
  segments[4].setQToFitTransform(s, Transform(Vec3(0, 0, 0.1)));
  system.realize(s, Stage::Position);
  double min_foot = Infinity;
  for (const auto& c : contacts)
    if (c.limb >= 0)
      min_foot = std::min(min_foot,
                          matter.getMobilizedBody(c.body).findStationLocationInGround(s, c.centre)[2] - c.radius);
  root_z0 = 0.1 - min_foot + 0.5e-3 + (settings.environment == Environment::kGround ? dz : 0.0);
  segments[4].setQToFitTransform(s, Transform(Vec3(0, 0, root_z0)));
  // Tail pitch: its rest angle, or less so that the tail tip starts clear of the ground.
  const JointInfo* pitch = nullptr;
  for (const auto& j : joints)
    if (j.name == "tail_pitch") pitch = &j;
  double angle = pitch->rest;
  for (; angle > pitch->lo - 3 * M_PI / 180; angle -= 0.1 * M_PI / 180) {
    matter.getMobilizedBody(pitch->mobod).setOneQ(s, pitch->qi, (angle - pitch->offset) / pitch->sign);
    system.realize(s, Stage::Position);
    double lowest = Infinity;
    for (const auto& c : contacts)
      if (c.limb < 0)
        lowest = std::min(lowest,
                          matter.getMobilizedBody(c.body).findStationLocationInGround(s, c.centre)[2] - c.radius);
    if (lowest > 0 || settings.environment == Environment::kWater) break;
  }
  system.realize(s, Stage::Velocity);
  heading = Heading(s);
}

void Simulation::Impl::MakeIntegrator() {
  const IntegratorSettings& is = settings.integrator;
  if (is.method == "semi_explicit_euler2") {
    integ = std::make_unique<SemiExplicitEuler2Integrator>(system);
  } else if (is.method == "semi_explicit_euler") {
    if (!(is.fixed_step_s > 0))
      throw std::invalid_argument(
          "integrator 'semi_explicit_euler' has no error control: set simulation.fixed_step_s");
    integ = std::make_unique<SemiExplicitEulerIntegrator>(system, is.fixed_step_s);
  } else if (is.method == "rk_merson") {
    integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
  } else if (is.method == "rk3") {
    integ = std::make_unique<RungeKutta3Integrator>(system);
  } else if (is.method == "cpodes") {
    integ = std::make_unique<CPodesIntegrator>(system, CPodes::BDF, CPodes::Newton);
  } else if (is.method == "verlet") {
    integ = std::make_unique<VerletIntegrator>(system);
  } else {
    throw std::invalid_argument("unknown integrator '" + is.method + "'; known: " + IntegratorMethodList());
  }
  if (!(is.accuracy > 0 && is.accuracy < 1))
    throw std::invalid_argument("integrator accuracy must be in (0, 1)");
  integ->setAccuracy(is.accuracy);
  integ->setAllowInterpolation(false);
  integ->setReturnEveryInternalStep(false);
  // stepTo() hands control back after this many internal steps, so a stall is seen at once.
  integ->setInternalStepLimit(is.max_steps_per_tick + 1);
  integ->setMaximumStepSize(is.max_step_s > 0 ? is.max_step_s : settings.control_step_s);
  if (is.fixed_step_s > 0) {
    const double n = settings.control_step_s / is.fixed_step_s;
    if (std::abs(n - std::round(n)) > 1e-9 || n < 1)
      throw std::invalid_argument("fixed integrator step must divide the control step");
    integ->setFixedStepSize(is.fixed_step_s);
  }
}

void Simulation::Impl::CheckHealth() {
  const State& s = integ->getAdvancedState();
  char buf[256];
  // Non-finite coordinates or speeds: name the segment whose mobilizer holds them.
  for (size_t b = 0; b < segments.size(); ++b) {
    const MobilizedBody& mb = segments[b];
    const int q0 = mb.getFirstQIndex(s), nq = mb.getNumQ(s);
    const int u0 = mb.getFirstUIndex(s), nu = mb.getNumU(s);
    bool bad = false;
    for (int i = q0; i < q0 + nq; ++i) bad |= !std::isfinite(s.getQ()[i]);
    for (int i = u0; i < u0 + nu; ++i) bad |= !std::isfinite(s.getU()[i]);
    if (bad) {
      std::snprintf(buf, sizeof buf,
                    "t=%.6f s: non-finite state at segment %s (its joint with the parent); the trial diverged",
                    s.getTime(), segment_names[b].c_str());
      throw DivergenceError(buf);
    }
  }
  system.realize(s, Stage::Velocity);
  const double ke = matter.calcKineticEnergy(s);
  double length = 0;
  for (size_t i = 0; i < 15; ++i) length += seg_len[i];
  const double limit = 100 * total_mass * kGravity * length;
  if (!(ke <= limit)) {
    // Name the fastest segment: where the energy went.
    size_t fastest = 0;
    double vmax = -1;
    for (size_t b = 0; b < segments.size(); ++b) {
      const double v = segments[b].findStationVelocityInGround(s, SegmentCentreStation(b)).norm();
      if (v > vmax) {
        vmax = v;
        fastest = b;
      }
    }
    std::snprintf(buf, sizeof buf,
                  "t=%.6f s: kinetic energy %.3g J exceeds 100 m g L = %.3g J (fastest segment %s at "
                  "%.3g m/s); the trial diverged",
                  s.getTime(), ke, limit, segment_names[fastest].c_str(), vmax);
    throw DivergenceError(buf);
  }
  if (settings.environment == Environment::kGround) {
    for (size_t i = 0; i < 15; ++i) {
      const double z = LowestZ(s, i);
      if (z < -1e-3) {
        std::snprintf(buf, sizeof buf, "t=%.6f s: segment %s sank to z = %.2f mm (limit -1 mm)",
                      s.getTime(), segment_names[i].c_str(), z * 1e3);
        throw DivergenceError(buf);
      }
    }
  }
}

Simulation::Simulation(const ModelParams& model, const SimulationSettings& settings)
    : impl_(std::make_unique<Impl>(model, settings)) {
  if (!(settings.control_step_s > 0 && settings.control_step_s <= 0.1))
    throw std::invalid_argument("control step must be in (0, 0.1] s");
  impl_->Build();
  impl_->Place();
  impl_->MakeIntegrator();
}

Simulation::~Simulation() = default;

const std::vector<std::string>& Simulation::joint_names() const { return impl_->joint_names; }
const std::vector<std::string>& Simulation::muscle_names() const { return impl_->muscle_names; }
const std::vector<std::string>& Simulation::segment_names() const { return impl_->segment_names; }

namespace {
template <class Map>
size_t Lookup(const Map& m, const std::string& name, const char* what) {
  auto it = m.find(name);
  if (it == m.end()) {
    std::string known;
    for (const auto& kv : m) known += (known.empty() ? "" : ", ") + kv.first;
    throw std::out_of_range(std::string("unknown ") + what + " '" + name + "'; known: " + known);
  }
  return it->second;
}
}  // namespace

size_t Simulation::MuscleIndex(const std::string& name) const {
  return Lookup(impl_->muscle_index, name, "muscle");
}
size_t Simulation::JointIndex(const std::string& name) const {
  return Lookup(impl_->joint_index, name, "joint");
}

void Simulation::SetActivation(size_t index, double E) {
  if (index >= impl_->activations.size())
    throw std::out_of_range("muscle index " + std::to_string(index) + " out of range (52 muscles)");
  if (!(E >= 0 && E <= 1))
    throw std::invalid_argument("activation of " + impl_->muscle_names[index] + " is " +
                                std::to_string(E) + "; expected a value in [0, 1]");
  impl_->activations[index] = E;
}
void Simulation::SetActivation(const std::string& muscle, double E) {
  SetActivation(MuscleIndex(muscle), E);
}
void Simulation::SetActivations(const std::vector<double>& E) {
  if (E.size() != impl_->activations.size())
    throw std::invalid_argument("expected " + std::to_string(impl_->activations.size()) +
                                " activations, got " + std::to_string(E.size()));
  for (size_t i = 0; i < E.size(); ++i) SetActivation(i, E[i]);
}
const std::vector<double>& Simulation::activations() const { return impl_->activations; }

void Simulation::Step() {
  Impl& m = *impl_;
  // Sample-and-hold: the activations become the discrete state for this step.
  {
    State& s = m.MutS(Stage::Dynamics);
    Vector& E = Value<Vector>::updDowncast(s.updDiscreteVariable(m.force_subsys(), m.act_var)).upd();
    for (size_t i = 0; i < m.activations.size(); ++i) E[static_cast<int>(i)] = m.activations[i];
  }
  if (!m.initialized) {
    m.integ->initialize(m.state);
    m.initialized = true;
    m.dirty = false;
  } else if (m.dirty) {
    m.integ->reinitialize(m.dirty_stage, false);
  }
  m.dirty = false;
  m.dirty_stage = Stage::Infinity;
  const double dt = m.settings.control_step_s;
  const double t_next = static_cast<double>(m.tick + 1) * dt;
  const double p0 = m.MusclePower(m.integ->getAdvancedState());
  const int64_t steps0 = m.integ->getNumStepsTaken();
  try {
    while (m.integ->getAdvancedState().getTime() < t_next) {
      m.integ->stepTo(t_next);
      if (m.integ->getNumStepsTaken() - steps0 > m.settings.integrator.max_steps_per_tick) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "t=%.6f s: integrator stalled (more than %d steps in one control tick)",
                      m.integ->getAdvancedState().getTime(), m.settings.integrator.max_steps_per_tick);
        throw DivergenceError(buf);
      }
      if (m.integ->getNumStepsTaken() > steps0 &&
          m.integ->getPreviousStepSizeTaken() < m.settings.integrator.min_step_s &&
          m.integ->getAdvancedState().getTime() < t_next - 1e-12) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "t=%.6f s: integrator stalled (step %.3g s below %.3g s)",
                      m.integ->getAdvancedState().getTime(), m.integ->getPreviousStepSizeTaken(),
                      m.settings.integrator.min_step_s);
        throw DivergenceError(buf);
      }
    }
  } catch (const DivergenceError&) {
    throw;
  } catch (const std::exception& e) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "t=%.6f s: integrator failed: ",
                  m.integ->getAdvancedState().getTime());
    throw DivergenceError(buf + std::string(e.what()));
  }
  ++m.tick;
  m.CheckHealth();
  const State& s = m.integ->getAdvancedState();
  m.muscle_work += 0.5 * (p0 + m.MusclePower(s)) * dt;
  const double h = m.Heading(s);
  m.heading += std::remainder(h - m.heading, 2 * M_PI);
}

void Simulation::RunUntil(double t_s) {
  const int64_t ticks = static_cast<int64_t>(std::llround(t_s / impl_->settings.control_step_s));
  while (impl_->tick < ticks) Step();
}

double Simulation::time_s() const { return static_cast<double>(impl_->tick) * impl_->settings.control_step_s; }
int64_t Simulation::tick() const { return impl_->tick; }
double Simulation::control_step_s() const { return impl_->settings.control_step_s; }
Environment Simulation::environment() const { return impl_->settings.environment; }

void Simulation::FillSample(Sample* out) const {
  const Impl& m = *impl_;
  const State& s = m.S();
  m.system.realize(s, Stage::Velocity);
  Sample& x = *out;
  x.time_s = time_s();
  x.utime = static_cast<int64_t>(std::llround(x.time_s * 1e6));
  x.segments.resize(m.segments.size());
  for (size_t i = 0; i < m.segments.size(); ++i) {
    const Transform& X = m.segments[i].getBodyTransform(s);
    const Quaternion q = X.R().convertRotationToQuaternion();
    for (int k = 0; k < 3; ++k) x.segments[i].position_m[k] = X.p()[k];
    for (int k = 0; k < 4; ++k) x.segments[i].quaternion[k] = q[k];
  }
  x.joint_angle_rad.resize(m.joints.size());
  x.joint_rate_rad_s.resize(m.joints.size());
  for (size_t i = 0; i < m.joints.size(); ++i) {
    x.joint_angle_rad[i] = m.Angle(s, m.joints[i]);
    x.joint_rate_rad_s[i] = m.Rate(s, m.joints[i]);
  }
  const Vec3 com = m.matter.calcSystemMassCenterLocationInGround(s);
  const Vec3 vcom = m.matter.calcSystemMassCenterVelocityInGround(s);
  for (int k = 0; k < 3; ++k) {
    x.com_m[k] = com[k];
    x.com_velocity_m_s[k] = vcom[k];
  }
  x.heading_rad = m.heading + std::remainder(m.Heading(s) - m.heading, 2 * M_PI);
  x.trunk_dorsal_z.resize(5);
  for (size_t i = 0; i < 5; ++i) x.trunk_dorsal_z[i] = m.segments[2 + i].getBodyRotation(s).asMat33()(2, 2);
  // Head, neck and trunk must stay clear of the ground; the tail slides on it (DESIGN 4).
  double lowest = Infinity;
  for (size_t i = 0; i < 7; ++i) lowest = std::min(lowest, m.LowestZ(s, i));
  x.lowest_body_z_m = lowest;
  const double threshold = foot_down_threshold_N();
  for (size_t ci = 0; ci < m.contacts.size(); ++ci) {
    const ContactPoint& c = m.contacts[ci];
    if (c.limb < 0) continue;
    const Vec3 p = m.matter.getMobilizedBody(c.body).findStationLocationInGround(s, c.centre);
    for (int k = 0; k < 3; ++k) x.foot_position_m[c.limb][k] = p[k];
    Vec3 cp, f;
    double fn = 0;
    if (m.settings.environment == Environment::kGround && m.ContactForce(s, ci, &cp, &f)) fn = f[2];
    x.foot_force_N[c.limb] = fn;
    x.foot_down[c.limb] = fn > threshold ? 1 : 0;
  }
  x.activation = m.activations;
  if (m.initialized) {
    const Vector& E = m.Activations(s);
    for (size_t i = 0; i < x.activation.size(); ++i) x.activation[i] = E[static_cast<int>(i)];
  }
  x.muscle_work_J = m.muscle_work;
  x.kinetic_energy_J = m.matter.calcKineticEnergy(s);
}

Sample Simulation::CurrentSample() const {
  Sample s;
  FillSample(&s);
  return s;
}

Sensors Simulation::CurrentSensors() const {
  Sample x = CurrentSample();
  Sensors s;
  s.time_s = x.time_s;
  s.joint_angle_rad = x.joint_angle_rad;
  s.joint_rate_rad_s = x.joint_rate_rad_s;
  s.com_m = x.com_m;
  s.com_velocity_m_s = x.com_velocity_m_s;
  s.heading_rad = x.heading_rad;
  s.foot_force_N = x.foot_force_N;
  s.foot_down = x.foot_down;
  return s;
}

double Simulation::total_mass_kg() const {
  return impl_->matter.calcSystemMass(impl_->S());
}
double Simulation::body_length_m() const {
  double L = 0;
  for (size_t i = 0; i < 15; ++i) L += impl_->seg_len[i];
  return L;
}
double Simulation::snout_vent_length_m() const {
  double L = 0;
  for (size_t i = 0; i < 7; ++i) L += impl_->seg_len[i];
  return L;
}
int Simulation::num_dofs() const { return impl_->S().getNU(); }
size_t Simulation::num_muscles() const { return impl_->activations.size(); }
double Simulation::foot_down_threshold_N() const {
  return impl_->model.foot_down_threshold_bw * impl_->total_mass * kGravity;
}

double Simulation::JointAngle(const std::string& joint) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Position);
  return impl_->Angle(s, impl_->joints[JointIndex(joint)]);
}
double Simulation::JointRate(const std::string& joint) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  return impl_->Rate(s, impl_->joints[JointIndex(joint)]);
}
double Simulation::JointRestAngle(const std::string& joint) const {
  return impl_->joints[JointIndex(joint)].rest;
}
std::array<double, 2> Simulation::JointRange(const std::string& joint) const {
  const JointInfo& j = impl_->joints[JointIndex(joint)];
  return {j.lo, j.hi};
}
std::vector<double> Simulation::MuscleTorques() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  Vector E(52);
  for (int i = 0; i < 52; ++i) E[i] = impl_->activations[i];
  std::vector<double> out;
  for (const auto& j : impl_->joints) out.push_back(impl_->MuscleTorque(s, E, j));
  return out;
}
double Simulation::SegmentYawInertia(const std::string& segment) const {
  const size_t i = Lookup(impl_->segment_index, segment, "segment");
  const MobilizedBody& b = impl_->segments[i];
  const MassProperties& mp = b.getBodyMassProperties(impl_->S());
  return mp.calcCentralInertia().getMoments()[2];
}
std::vector<double> Simulation::SegmentLowestZ() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Position);
  std::vector<double> z;
  for (size_t i = 0; i < 15; ++i) z.push_back(impl_->LowestZ(s, i));
  return z;
}
std::vector<std::string> Simulation::ContactsTouching() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  std::vector<std::string> out;
  for (const auto& c : impl_->contacts) {
    const Vec3 p = impl_->matter.getMobilizedBody(c.body).findStationLocationInGround(s, c.centre);
    if (p[2] < c.radius) out.push_back(c.name);
  }
  return out;
}
std::array<double, 3> Simulation::WaterForce(const std::string& segment) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  const Vec3 f = impl_->WaterForce(s, Lookup(impl_->segment_index, segment, "segment"));
  return {f[0], f[1], f[2]};
}

void Simulation::SetJointAngle(const std::string& joint, double angle_rad) {
  const JointInfo& j = impl_->joints[JointIndex(joint)];
  State& s = impl_->MutS(Stage::Position);
  impl_->matter.getMobilizedBody(j.mobod).setOneQ(s, j.qi, (angle_rad - j.offset) / j.sign);
}
void Simulation::SetJointRate(const std::string& joint, double rate) {
  const JointInfo& j = impl_->joints[JointIndex(joint)];
  State& s = impl_->MutS(Stage::Velocity);
  impl_->matter.getMobilizedBody(j.mobod).setOneU(s, j.qi, rate / j.sign);
}
void Simulation::SetGravityEnabled(bool on) {
  State& s = impl_->MutS(Stage::Instance);
  impl_->gravity.setMagnitude(s, on ? kGravity : 0.0);
}
void Simulation::SetExternalForce(const std::string& segment, const std::array<double, 3>& f) {
  const size_t i = Lookup(impl_->segment_index, segment, "segment");
  impl_->external_force[i] = Vec3(f[0], f[1], f[2]);
  impl_->MutS(Stage::Dynamics);
  if (impl_->initialized) impl_->integ->updAdvancedState().invalidateAllCacheAtOrAbove(Stage::Dynamics);
}
void Simulation::SetRootPose(const std::array<double, 3>& p, double yaw) {
  State& s = impl_->MutS(Stage::Position);
  impl_->segments[4].setQToFitTransform(s, Transform(Rotation(yaw, ZAxis), Vec3(p[0], p[1], p[2])));
}
void Simulation::SetRootVelocity(const std::array<double, 3>& v, const std::array<double, 3>& w) {
  State& s = impl_->MutS(Stage::Velocity);
  impl_->segments[4].setUToFitVelocity(s, SpatialVec(Vec3(w[0], w[1], w[2]), Vec3(v[0], v[1], v[2])));
}

std::string Simulation::SaveState() const {
  const Impl& m = *impl_;
  const State& s = m.S();
  std::ostringstream out;
  char buf[64];
  auto hex = [&](double v) {
    std::snprintf(buf, sizeof buf, " %a", v);
    out << buf;
  };
  out << "salamander-state 1\n";
  out << "tick " << m.tick << "\n";
  out << "time";
  hex(s.getTime());
  out << "\nq " << s.getNQ();
  for (int i = 0; i < s.getNQ(); ++i) hex(s.getQ()[i]);
  out << "\nu " << s.getNU();
  for (int i = 0; i < s.getNU(); ++i) hex(s.getU()[i]);
  out << "\nactivations " << m.activations.size();
  for (double a : m.activations) hex(a);
  out << "\nheld " << m.activations.size();
  if (m.initialized) {
    const Vector& E = m.Activations(s);
    for (int i = 0; i < E.size(); ++i) hex(E[i]);
  } else {
    for (double a : m.activations) hex(a);
  }
  out << "\nheading";
  hex(m.heading);
  out << "\nwork";
  hex(m.muscle_work);
  out << "\nstep";
  hex(m.initialized ? m.integ->getPredictedNextStepSize() : 0.0);
  const Vector& A = m.Anchors(s);
  out << "\nanchors " << A.size();
  for (int i = 0; i < A.size(); ++i) hex(A[i]);
  out << "\n";
  return out.str();
}

void Simulation::RestoreState(const std::string& text) {
  Impl& m = *impl_;
  std::istringstream in(text);
  std::string word;
  int version = 0;
  in >> word >> version;
  if (word != "salamander-state" || version != 1)
    throw std::invalid_argument("not a salamander state (expected 'salamander-state 1')");
  auto read = [&](const char* key) {
    in >> word;
    if (word != key) throw std::invalid_argument(std::string("state: expected '") + key + "', found '" + word + "'");
  };
  auto num = [&]() {
    std::string t;
    in >> t;
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end) throw std::invalid_argument("state: bad number '" + t + "'");
    return v;
  };
  State s = m.state;  // topology-compatible copy
  read("tick");
  int64_t tick = 0;
  in >> tick;
  read("time");
  s.setTime(num());
  read("q");
  int nq = 0;
  in >> nq;
  if (nq != s.getNQ()) throw std::invalid_argument("state: q size mismatch");
  for (int i = 0; i < nq; ++i) s.updQ()[i] = num();
  read("u");
  int nu = 0;
  in >> nu;
  if (nu != s.getNU()) throw std::invalid_argument("state: u size mismatch");
  for (int i = 0; i < nu; ++i) s.updU()[i] = num();
  read("activations");
  size_t na = 0;
  in >> na;
  if (na != m.activations.size()) throw std::invalid_argument("state: activation count mismatch");
  for (size_t i = 0; i < na; ++i) m.activations[i] = num();
  read("held");
  in >> na;
  Vector& E = Value<Vector>::updDowncast(s.updDiscreteVariable(m.force_subsys(), m.act_var)).upd();
  for (size_t i = 0; i < na; ++i) E[static_cast<int>(i)] = num();
  read("heading");
  m.heading = num();
  read("work");
  m.muscle_work = num();
  read("step");
  const double step = num();
  read("anchors");
  int nanch = 0;
  in >> nanch;
  Vector& A = Value<Vector>::updDowncast(s.updDiscreteVariable(m.force_subsys(), m.anchor_var)).upd();
  if (nanch != A.size()) throw std::invalid_argument("state: friction anchor count mismatch");
  for (int i = 0; i < nanch; ++i) A[i] = num();
  if (!in) throw std::invalid_argument("state: truncated");
  m.tick = tick;
  m.state = s;
  if (step > 0) m.integ->setInitialStepSize(step);
  m.integ->initialize(m.state);
  // initialize() projects (renormalises the root quaternion) where an uninterrupted run would
  // not have: put the saved coordinates back so the continuation is bit-identical.
  State& adv = m.integ->updAdvancedState();
  adv.updQ() = s.getQ();
  adv.updU() = s.getU();
  // ... and the friction anchors, which initialize() has already advanced once.
  Value<Vector>::updDowncast(adv.updDiscreteVariable(m.force_subsys(), m.anchor_var)).upd() =
      Value<Vector>::downcast(s.getDiscreteVariable(m.force_subsys(), m.anchor_var)).get();
  m.initialized = true;
  m.dirty = false;
}

std::string Simulation::Describe() const {
  const Impl& m = *impl_;
  std::ostringstream o;
  o << "integrator: " << m.settings.integrator.method << ", accuracy " << m.settings.integrator.accuracy
    << (m.settings.integrator.fixed_step_s > 0 ? ", fixed step " : ", max step ")
    << (m.settings.integrator.fixed_step_s > 0 ? m.settings.integrator.fixed_step_s
        : m.settings.integrator.max_step_s > 0 ? m.settings.integrator.max_step_s : m.settings.control_step_s)
    << " s; control step " << m.settings.control_step_s << " s\n";
  o << "environment: " << EnvironmentName(m.settings.environment) << "\n";
  if (m.settings.environment == Environment::kGround)
    o << "contact: point spheres (4 feet, 8 tail) on z=0, Hunt-Crossley k " << m.model.contact_stiffness
      << " N/m^1.5, c " << m.model.contact_dissipation << " s/m; "
      << (m.elastic ? "elastic" : "regularised") << " Coulomb friction mu " << m.model.foot_friction
      << " (feet), " << m.model.tail_friction << " (tail), "
      << (m.elastic ? "anchor spring " + std::to_string(m.model.friction_stiffness) + " N/m, damper " +
                          std::to_string(m.model.friction_damping) + " N s/m\n"
                    : "transition velocity " + std::to_string(m.model.transition_velocity) + " m/s\n");
  else
    o << "water: quadratic drag rho " << m.model.water_density << " kg/m^3, C across "
      << m.model.drag_across << ", along " << m.model.drag_along
      << (m.model.neutrally_buoyant ? ", neutrally buoyant" : "") << "\n";
  return o.str();
}

IntegratorStats Simulation::integrator_stats() const {
  IntegratorStats st;
  if (!impl_->initialized) return st;
  const Integrator& in = *impl_->integ;
  st.steps = in.getNumStepsTaken();
  st.attempts = in.getNumStepsAttempted();
  st.realizations = in.getNumRealizations();
  st.error_test_failures = in.getNumErrorTestFailures();
  return st;
}

}  // namespace salamander
