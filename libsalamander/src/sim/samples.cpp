// What a simulation reads out: samples (DESIGN 9, 10a), the controller's sensors and the
// queries of tests and tools. Every value is computed from the current state only.
#include <algorithm>
#include <cmath>

#include "salamander/simulation.hpp"
#include "sim/simulation_impl.hpp"

namespace salamander {

using namespace SimTK;


namespace {

// What the controller senses, shared by samples and sensors (the field names are the same):
// joints, centre of mass, heading, foot forces and flags. `s` is realized to Velocity.
template <class Out>
void FillSensed(const Simulation::Impl& m, const State& s, double threshold, Out* out) {
  Out& x = *out;
  const body::BodyTree& b = *m.body;
  x.joint_angle_rad.resize(b.joints.size());
  x.joint_rate_rad_s.resize(b.joints.size());
  for (size_t i = 0; i < b.joints.size(); ++i) {
    x.joint_angle_rad[i] = b.Angle(s, b.joints[i]);
    x.joint_rate_rad_s[i] = b.Rate(s, b.joints[i]);
  }
  const Vec3 com = m.matter.calcSystemMassCenterLocationInGround(s);
  const Vec3 vcom = m.matter.calcSystemMassCenterVelocityInGround(s);
  for (int k = 0; k < 3; ++k) {
    x.com_m[k] = com[k];
    x.com_velocity_m_s[k] = vcom[k];
  }
  x.heading_rad = m.heading + std::remainder(b.Heading(s) - m.heading, 2 * M_PI);
  for (size_t ci = 0; ci < b.contacts.size(); ++ci) {
    const body::ContactPoint& c = b.contacts[ci];
    if (c.limb < 0) continue;
    const double fn = m.FootNormalForce(s, ci);
    x.foot_force_N[c.limb] = fn;
    x.foot_down[c.limb] = fn > threshold ? 1 : 0;
  }
}

}  // namespace

void Simulation::FillSample(Sample* out) const {
  const Impl& m = *impl_;
  const State& s = m.S();
  m.system.realize(s, Stage::Velocity);
  Sample& x = *out;
  const double threshold = foot_down_threshold_N();
  FillSensed(m, s, threshold, &x);
  x.time_s = time_s();
  x.utime = static_cast<int64_t>(std::llround(x.time_s * 1e6));
  const body::BodyTree& b = *m.body;
  x.segments.resize(b.segments.size());
  for (size_t i = 0; i < b.segments.size(); ++i) {
    const Transform& X = b.segments[i].getBodyTransform(s);
    const Quaternion q = X.R().convertRotationToQuaternion();
    for (int k = 0; k < 3; ++k) x.segments[i].position_m[k] = X.p()[k];
    for (int k = 0; k < 4; ++k) x.segments[i].quaternion[k] = q[k];
  }
  x.trunk_dorsal_z.resize(body::kNumTrunkSegments);
  for (size_t i = 0; i < body::kNumTrunkSegments; ++i)
    x.trunk_dorsal_z[i] = b.segments[body::kFirstTrunk + i].getBodyRotation(s).asMat33()(2, 2);
  // Head, neck and trunk must stay clear of the ground; the tail slides on it (DESIGN 4).
  double lowest = Infinity;
  for (size_t i = 0; i < body::kNumHeadNeckTrunk; ++i) lowest = std::min(lowest, b.LowestZ(s, i));
  x.lowest_body_z_m = lowest;
  for (const body::ContactPoint& c : b.contacts) {
    if (c.limb < 0) continue;
    const Vec3 p = b.Mobod(c).findStationLocationInGround(s, c.shape.centre);
    for (int k = 0; k < 3; ++k) x.foot_position_m[c.limb][k] = p[k];
  }
  // Body contact per axial segment (DESIGN 16): its contact points' normal forces, judged by
  // the feet's threshold; immersion: the open water covers every segment, the ground none.
  x.body_contact_force_N.assign(body::kNumAxialSegments, 0.0);
  x.body_touching.assign(body::kNumAxialSegments, 0);
  for (size_t ci = 0; ci < b.contacts.size(); ++ci) {
    const int seg = b.contacts[ci].segment;
    if (seg >= 0) x.body_contact_force_N[static_cast<size_t>(seg)] += m.FootNormalForce(s, ci);
  }
  for (size_t i = 0; i < body::kNumAxialSegments; ++i)
    x.body_touching[i] = x.body_contact_force_N[i] > threshold ? 1 : 0;
  x.immersion.assign(body::kNumAxialSegments, m.on_ground() ? 0.0 : 1.0);
  x.activation = m.activations;
  if (m.initialized) {
    const Vector& E = m.slots.Activations(s);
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
  // Only what the controller senses (not a whole Sample: this runs every tick).
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  Sensors x;
  FillSensed(*impl_, s, foot_down_threshold_N(), &x);
  x.time_s = time_s();
  return x;
}

double Simulation::total_mass_kg() const {
  return impl_->matter.calcSystemMass(impl_->S());
}
double Simulation::body_length_m() const {
  return impl_->body->Length();
}
double Simulation::snout_vent_length_m() const {
  double L = 0;
  for (size_t i = 0; i < body::kNumHeadNeckTrunk; ++i) L += impl_->body->axial[i].length;
  return L;
}
int Simulation::num_dofs() const { return impl_->S().getNU(); }
size_t Simulation::num_muscles() const { return impl_->activations.size(); }
double Simulation::foot_down_threshold_N() const {
  return impl_->model.foot_down_threshold_bw * impl_->total_mass * body::kGravity;
}

double Simulation::JointAngle(const std::string& joint) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Position);
  return impl_->body->Angle(s, impl_->body->joints[JointIndex(joint)]);
}
double Simulation::JointRate(const std::string& joint) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  return impl_->body->Rate(s, impl_->body->joints[JointIndex(joint)]);
}
double Simulation::JointRestAngle(const std::string& joint) const {
  return impl_->body->joints[JointIndex(joint)].rest;
}
std::array<double, 2> Simulation::JointRange(const std::string& joint) const {
  const body::Joint& j = impl_->body->joints[JointIndex(joint)];
  return {j.lo, j.hi};
}
std::vector<double> Simulation::MuscleTorques() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  Vector E(static_cast<int>(body::kNumMuscles));
  for (int i = 0; i < E.size(); ++i) E[i] = impl_->activations[i];
  std::vector<double> out;
  for (const auto& j : impl_->body->joints) out.push_back(impl_->joint_torques->MuscleTorque(s, E, j));
  return out;
}
double Simulation::SegmentYawInertia(const std::string& segment) const {
  const size_t i = Lookup(impl_->segment_index, segment, "segment");
  const MassProperties& mp = impl_->body->segments[i].getBodyMassProperties(impl_->S());
  return mp.calcCentralInertia().getMoments()[2];
}
std::vector<double> Simulation::SegmentLowestZ() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Position);
  std::vector<double> z;
  for (size_t i = 0; i < body::kNumAxialSegments; ++i) z.push_back(impl_->body->LowestZ(s, i));
  return z;
}
std::vector<std::string> Simulation::ContactsTouching() const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  std::vector<std::string> out;
  for (const auto& c : impl_->body->contacts) {
    Vec3 p;
    if (c.shape.Lowest(impl_->body->Mobod(c).getBodyTransform(s), &p) > 0) out.push_back(c.name);
  }
  return out;
}
std::array<double, 3> Simulation::WaterForce(const std::string& segment) const {
  const State& s = impl_->S();
  impl_->system.realize(s, Stage::Velocity);
  const size_t seg = Lookup(impl_->segment_index, segment, "segment");
  // Drag only, as the water term computes it (whether or not this world has water).
  const Vec3 f = forces::Water(*impl_->body, impl_->model, impl_->gravity).Drag(s, seg);
  return {f[0], f[1], f[2]};
}

}  // namespace salamander
