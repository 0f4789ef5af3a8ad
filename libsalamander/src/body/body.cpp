#include "body/body.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

namespace salamander::body {

using namespace SimTK;

namespace {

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

size_t IndexOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::logic_error("body plan has no '" + name + "'");
  return static_cast<size_t>(it - names.begin());
}

}  // namespace

BodyTree::BodyTree(const ModelParams& model, SimbodyMatterSubsystem& matter) : matter_(matter) {
  if (model.segments.size() != kNumAxialSegments)
    throw std::invalid_argument("model needs 15 segments");
  const std::vector<std::string> muscle_names = MuscleNames();
  auto muscle = [&](const std::string& name) { return static_cast<int>(IndexOf(muscle_names, name)); };

  segments.resize(kNumSegments);
  auto axial_body = [&](size_t i) {
    const SegmentParams& p = model.segments[i];
    axial[i] = {p.length_m, p.width_m / 2, p.height_m / 2};
    SimTK::Body::Rigid body(MassProperties(p.mass_kg, Vec3(0),
                                    EllipticCylinderInertia(p.mass_kg, p.length_m, axial[i].a, axial[i].b)));
    return body;
  };
  const std::vector<std::string> axial_joints = AxialJointNames();
  std::map<std::string, Joint> by_name;

  segments[kRoot] = MobilizedBody::Free(matter.Ground(), Transform(), axial_body(kRoot), Transform());
  // Towards the head: child is the rostral segment; angle = +q (head turns left = bends left).
  for (int i = static_cast<int>(kRoot) - 1; i >= 0; --i) {
    const double Lp = model.segments[i + 1].length_m, Lc = model.segments[i].length_m;
    segments[i] = MobilizedBody::Pin(segments[i + 1], Transform(Vec3(Lp / 2, 0, 0)), axial_body(i),
                                     Transform(Vec3(-Lc / 2, 0, 0)));
    // The joint between segment i and i+1 is named after the caudal one, i+1.
    Joint j;
    j.name = i == kHead ? "neck" : model.segments[i + 1].name;
    j.mobod = segments[i].getMobilizedBodyIndex();
    j.sign = +1;
    by_name[j.name] = j;
  }
  // Towards the tail: child is the caudal segment; angle = -q.
  for (size_t i = kRoot + 1; i < kNumAxialSegments; ++i) {
    const double Lp = model.segments[i - 1].length_m, Lc = model.segments[i].length_m;
    if (i == kTail7) {
      // F: x up, y left, z backward; a Universal yaws about x, then pitches about the new y.
      const Rotation R(Mat33(0, 0, -1, 0, 1, 0, 1, 0, 0), true);
      segments[i] = MobilizedBody::Universal(segments[i - 1], Transform(R, Vec3(-Lp / 2, 0, 0)),
                                             axial_body(i), Transform(R, Vec3(Lc / 2, 0, 0)));
      Joint y;
      y.name = "tail7";
      y.mobod = segments[i].getMobilizedBodyIndex();
      y.qi = 0;
      y.sign = -1;
      by_name[y.name] = y;
      Joint p;
      p.name = "tail_pitch";
      p.mobod = y.mobod;
      p.qi = 1;
      p.sign = -1;  // positive pitch about the lateral axis lifts the tail: slant down = -q
      by_name[p.name] = p;
    } else {
      segments[i] = MobilizedBody::Pin(segments[i - 1], Transform(Vec3(-Lp / 2, 0, 0)),
                                       axial_body(i), Transform(Vec3(Lc / 2, 0, 0)));
      Joint j;
      j.name = model.segments[i].name;
      j.mobod = segments[i].getMobilizedBodyIndex();
      j.sign = -1;
      by_name[j.name] = j;
    }
  }
  // Axial muscles: the trunk row of Table 2 for the neck and trunk joints, tail row k for tailk.
  for (size_t k = 0; k < axial_joints.size(); ++k) {
    const std::string& name = axial_joints[k];
    Joint j = by_name.at(name);
    j.muscle_pos = muscle(name + "_left");
    j.muscle_neg = muscle(name + "_right");
    const size_t caudal_segment = k + 1;  // the segment the joint is named after
    j.mp = IsTail(caudal_segment) ? model.tail[caudal_segment - kTail7] : model.trunk;
    joints.push_back(j);
  }
  {
    Joint p = by_name.at("tail_pitch");
    p.rest = model.tail_pitch_rest_rad;
    p.lo = model.tail_pitch_min_rad;
    p.hi = model.tail_pitch_max_rad;
    p.passive_spring = true;
    p.mp.gamma = model.tail_pitch_stiffness;
    p.mp.delta = model.tail_pitch_damping;
    joints.push_back(p);
  }

  // Legs.
  for (size_t l = 0; l < kNumLimbs; ++l) {
    const bool fore = IsFore(l);
    const double side = Side(l);  // left +y
    const LegPairParams& lp = fore ? model.fore : model.hind;
    size_t parent = 0;
    while (model.segments[parent].name != lp.segment) ++parent;
    const double a = axial[parent].a, b = axial[parent].b;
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
    SimTK::Body::Rigid thigh(MassProperties(lp.thigh.mass_kg, Vec3(g.thigh_dir) * (g.thigh_len / 2),
                                     CylinderInertia(lp.thigh.mass_kg, g.thigh_len, rt, g.thigh_dir)
                                         .shiftFromMassCenter(-Vec3(g.thigh_dir) * (g.thigh_len / 2),
                                                              lp.thigh.mass_kg)));
    SimTK::Body::Rigid shank(MassProperties(lp.shank.mass_kg, Vec3(g.shank_dir) * (g.shank_len / 2),
                                     CylinderInertia(lp.shank.mass_kg, g.shank_len, rs, g.shank_dir)
                                         .shiftFromMassCenter(-Vec3(g.shank_dir) * (g.shank_len / 2),
                                                              lp.shank.mass_kg)));
    MobilizedBody::Universal th(segments[parent], Transform(RF, hip), thigh, Transform());
    // Knee axis: the thigh frame's y (forward); the Pin turns about z, so rotate x by -90 deg.
    const Rotation RK(-M_PI / 2, XAxis);
    MobilizedBody::Pin sh(th, Transform(RK, Vec3(g.thigh_dir) * g.thigh_len), shank, Transform(RK));
    segments[Thigh(l)] = th;
    segments[Shank(l)] = sh;
    const std::string ln = kLimbNames[l];
    // Left: +q0 (CCW from above) swings the leg back: protraction = -q0; right the reverse.
    Joint pro;
    pro.name = ln + "_protraction";
    pro.mobod = th.getMobilizedBodyIndex();
    pro.qi = 0;
    pro.sign = -side;
    pro.lo = -model.protraction_range_rad;
    pro.hi = model.protraction_range_rad;
    pro.muscle_pos = muscle(ln + "_protractor");
    pro.muscle_neg = muscle(ln + "_retractor");
    pro.mp = model.protractor_retractor;
    Joint abd;
    abd.name = ln + "_abduction";
    abd.mobod = th.getMobilizedBodyIndex();
    abd.qi = 1;
    abd.sign = side;  // rotation about forward: left -> up lifts the left leg
    abd.lo = model.abduction_min_rad;
    abd.hi = model.abduction_max_rad;
    abd.muscle_pos = muscle(ln + "_abductor");
    abd.muscle_neg = muscle(ln + "_adductor");
    abd.mp = model.abductor_adductor;
    Joint knee;
    knee.name = ln + (fore ? "_elbow" : "_knee");
    knee.mobod = sh.getMobilizedBodyIndex();
    knee.qi = 0;
    knee.sign = side;  // rotation about forward straightens the left leg
    knee.offset = model.knee_rest_rad;
    knee.rest = model.knee_rest_rad;
    knee.lo = model.knee_min_rad;
    knee.hi = model.knee_max_rad;
    knee.muscle_pos = muscle(ln + "_extensor");
    knee.muscle_neg = muscle(ln + "_flexor");
    knee.mp = model.extensor_flexor;
    joints.push_back(pro);
    joints.push_back(abd);
    joints.push_back(knee);
    contacts.push_back({ln + "_foot", sh.getMobilizedBodyIndex(),
                        step::ContactShape::Sphere(Vec3(g.shank_dir) * g.shank_len, g.radius),
                        model.foot_friction, static_cast<int>(l), -1});
  }
  // Order joints as JointNames().
  std::vector<Joint> ordered;
  for (const auto& n : JointNames())
    for (const auto& j : joints)
      if (j.name == n) ordered.push_back(j);
  if (ordered.size() != kNumJoints) throw std::logic_error("joint table incomplete");
  joints = ordered;

  // Body contact (DESIGN 16): every axial segment's lowest line, held at its front and rear end
  // faces; the tail's friction for the tail, the body's for head, neck and trunk.
  for (size_t i = 0; i < kNumAxialSegments; ++i) {
    const double mu = IsTail(i) ? model.tail_friction : model.body_friction;
    for (const auto& [end, x] : {std::pair<const char*, double>{"_front", axial[i].length / 2},
                                 {"_rear", -axial[i].length / 2}})
      contacts.push_back({model.segments[i].name + end, segments[i].getMobilizedBodyIndex(),
                          step::ContactShape::EllipticRim(Vec3(x, 0, 0), axial[i].a, axial[i].b), mu, -1,
                          static_cast<int>(i)});
  }
}

void BodyTree::BindIndices(const State& s) {
  for (Joint& j : joints) {
    const MobilizedBody& b = matter_.getMobilizedBody(j.mobod);
    j.q = b.getFirstQIndex(s) + j.qi;
    j.u = b.getFirstUIndex(s) + j.qi;
  }
}

void BodyTree::Place(const MultibodySystem& system, State& s, uint64_t seed, bool perturb, bool on_ground) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> joint_noise(-M_PI / 180, M_PI / 180);
  std::uniform_real_distribution<double> height_noise(-0.5e-3, 0.5e-3);
  // Rest posture, then the seed's perturbation (joints +/-1 deg, release height +/-0.5 mm).
  for (const Joint& j : joints) {
    double a = j.rest;
    if (j.name == "tail_pitch") continue;
    if (perturb) a += joint_noise(rng);
    Mobod(j).setOneQ(s, j.qi, (a - j.offset) / j.sign);
  }
  const double dz = perturb ? height_noise(rng) : 0.0;
  // Standing height: the lower pair of feet just touches the ground, 0.5 mm above it.
  segments[kRoot].setQToFitTransform(s, Transform(Vec3(0, 0, 0.1)));
  system.realize(s, Stage::Position);
  double min_foot = Infinity;
  Vec3 point;
  for (const auto& c : contacts)
    if (c.limb >= 0) min_foot = std::min(min_foot, -c.shape.Lowest(Mobod(c).getBodyTransform(s), &point));
  root_z0 = 0.1 - min_foot + 0.5e-3 + (on_ground ? dz : 0.0);
  segments[kRoot].setQToFitTransform(s, Transform(Vec3(0, 0, root_z0)));
  // Tail pitch: its rest angle, or less so that the tail tip starts clear of the ground.
  const Joint& pitch = joint("tail_pitch");
  double angle = pitch.rest;
  for (; angle > pitch.lo - 3 * M_PI / 180; angle -= 0.1 * M_PI / 180) {
    Mobod(pitch).setOneQ(s, pitch.qi, (angle - pitch.offset) / pitch.sign);
    system.realize(s, Stage::Position);
    double lowest = Infinity;
    for (const auto& c : contacts)
      if (c.segment >= 0 && IsTail(static_cast<size_t>(c.segment)))
        lowest = std::min(lowest, -c.shape.Lowest(Mobod(c).getBodyTransform(s), &point));
    if (lowest > 0 || !on_ground) break;
  }
  system.realize(s, Stage::Velocity);
}

Vec3 BodyTree::SegmentCentreStation(size_t seg) const {
  if (IsAxial(seg)) return Vec3(0);
  const LegGeom& g = legs[LimbOf(seg)];
  return IsThigh(seg) ? Vec3(g.thigh_dir) * (g.thigh_len / 2) : Vec3(g.shank_dir) * (g.shank_len / 2);
}

double BodyTree::LowestZ(const State& s, size_t seg) const {
  const Transform& X = segments[seg].getBodyTransform(s);
  const Mat33& R = X.R().asMat33();
  const AxialGeom& g = axial[seg];
  return X.p()[2] - (std::abs(R(2, 0)) * g.length / 2 +
                     std::sqrt(std::pow(g.a * R(2, 1), 2) + std::pow(g.b * R(2, 2), 2)));
}

double BodyTree::Heading(const State& s) const {
  const Vec3 d = segments[kHeadingFront].getBodyOriginLocation(s) - segments[kHeadingBack].getBodyOriginLocation(s);
  return std::atan2(d[1], d[0]);
}

double BodyTree::Length() const {
  double length = 0;
  for (const AxialGeom& g : axial) length += g.length;
  return length;
}

const Joint& BodyTree::joint(const std::string& name) const {
  for (const Joint& j : joints)
    if (j.name == name) return j;
  throw std::logic_error("body plan has no joint '" + name + "'");
}

}  // namespace salamander::body
