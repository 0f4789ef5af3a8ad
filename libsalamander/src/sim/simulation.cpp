// The simulation: the salamander's Simbody system (body/, forces/), the integrator (step/) and
// the tick loop (DESIGN 8). Sample-and-hold control: each Step() holds the activations as
// discrete state over one control step, integrates to the next tick, checks the state's health
// (sim/health) and accumulates the muscle work and the unwrapped heading.
#include "salamander/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sim/health.hpp"
#include "sim/simulation_impl.hpp"
#include "step/simbody_integrators.hpp"

namespace salamander {

using namespace SimTK;

void Simulation::Impl::Build() {
  for (size_t i = 0; i < muscle_names.size(); ++i) muscle_index[muscle_names[i]] = i;
  for (size_t i = 0; i < joint_names.size(); ++i) joint_index[joint_names[i]] = i;
  for (size_t i = 0; i < segment_names.size(); ++i) segment_index[segment_names[i]] = i;

  gravity = Force::Gravity(forces, matter, -ZAxis, body::kGravity);
  body = std::make_unique<body::BodyTree>(model, matter);

  // The force terms of this environment, in summation order. Under the implicit stepper the
  // stiff ones (joint torques, ground contact) are the stepper's, not the force element's.
  const bool implicit_step = IsImplicitMethod(settings.integrator.method);
  slots.subsystem = forces.getMySubsystemIndex();
  const bool elastic = model.friction_model == "elastic";
  if (implicit_step && elastic)
    throw std::invalid_argument("model friction_model 'elastic' needs one of Simbody's integrators; "
                                "integrator '" + settings.integrator.method + "' uses the regularised friction");
  joint_torques = std::make_unique<forces::JointTorques>(*body, model, slots);
  external = std::make_unique<forces::ExternalForces>(*body);
  std::vector<const forces::ForceTerm*> terms;
  if (!implicit_step) terms.push_back(joint_torques.get());
  if (on_ground()) {
    ground = std::make_unique<forces::GroundContact>(*body, model, slots, elastic);
    if (!implicit_step) terms.push_back(ground.get());
  } else {
    water = std::make_unique<forces::Water>(*body, model, gravity);
    terms.push_back(water.get());
  }
  terms.push_back(external.get());
  Force::Custom(forces, new forces::ModelForces(terms, ground.get(), elastic, body::kNumMuscles,
                                                body->contacts.size(), &slots));
  if (implicit_step) {
    std::vector<step::PointContact> points;
    if (on_ground())
      for (const body::ContactPoint& c : body->contacts) points.push_back({c.name, c.body, c.shape, c.mu});
    step::ImplicitSettings is;
    is.multirate = settings.integrator.method == "implicit_multirate";
    implicit = std::make_unique<step::ImplicitStepper>(
        system, points,
        step::ContactLaw{model.contact_stiffness, model.contact_dissipation, model.transition_velocity},
        joint_torques.get(), is, &gravity);
  }
  state = system.realizeTopology();
  total_mass = matter.calcSystemMass(system.getDefaultState());
  activations.assign(body::kNumMuscles, 0.0);
}

void Simulation::Impl::Place() {
  system.realizeModel(state);
  body->BindIndices(state);
  body->Place(system, state, settings.seed, settings.perturb, on_ground());
  heading = body->Heading(state);
}

void Simulation::Impl::CheckHealth() {
  const std::string f =
      sim::CheckHealth(*body, system, matter, S(), segment_names, {total_mass, on_ground(), model.contact_stiffness});
  if (fall.empty()) fall = f;
}

const std::string& Simulation::fall() const { return impl_->fall; }

Simulation::Simulation(const ModelParams& model, const SimulationSettings& settings)
    : impl_(std::make_unique<Impl>(model, settings)) {
  if (!(settings.control_step_s > 0 && settings.control_step_s <= 0.1))
    throw std::invalid_argument("control step must be in (0, 0.1] s");
  if (IsImplicitMethod(settings.integrator.method)) {
    for (const auto& [key, n] : {std::pair<const char*, int>{"substeps_ground", settings.integrator.substeps_ground},
                                 {"substeps_water", settings.integrator.substeps_water}})
      if (n < 1 || n > 1000)
        throw std::invalid_argument(std::string("simulation.") + key + " is " + std::to_string(n) +
                                    "; expected a whole number of sub-steps per control step in [1, 1000]");
  }
  impl_->Build();
  impl_->Place();
  if (!impl_->implicit)
    impl_->integ = step::MakeSimbodyIntegrator(impl_->system, settings.integrator, settings.control_step_s);
}

Simulation::~Simulation() = default;

const std::vector<std::string>& Simulation::joint_names() const { return impl_->joint_names; }
const std::vector<std::string>& Simulation::muscle_names() const { return impl_->muscle_names; }
const std::vector<std::string>& Simulation::segment_names() const { return impl_->segment_names; }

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
    Vector& E = m.slots.UpdActivations(s);
    for (size_t i = 0; i < m.activations.size(); ++i) E[static_cast<int>(i)] = m.activations[i];
  }
  if (m.implicit) {
    StepImplicit();
    return;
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
  const double p0 = m.joint_torques->MusclePower(m.integ->getAdvancedState());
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
  m.muscle_work += 0.5 * (p0 + m.joint_torques->MusclePower(s)) * dt;
  const double h = m.body->Heading(s);
  m.heading += std::remainder(h - m.heading, 2 * M_PI);
}

void Simulation::StepImplicit() {
  Impl& m = *impl_;
  if (!m.initialized) {
    m.system.realize(m.state, Stage::Velocity);
    m.initialized = true;
  }
  const double dt = m.settings.control_step_s;
  const double t_next = static_cast<double>(m.tick + 1) * dt;
  const double p0 = m.joint_torques->MusclePower(m.state);
  m.implicit->Advance(m.state, t_next - m.state.getTime(), m.Substeps());
  ++m.tick;
  m.CheckHealth();
  m.muscle_work += 0.5 * (p0 + m.joint_torques->MusclePower(m.state)) * dt;
  const double h = m.body->Heading(m.state);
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

// Test and tool hooks.
void Simulation::SetJointAngle(const std::string& joint, double angle_rad) {
  const body::Joint& j = impl_->body->joints[JointIndex(joint)];
  State& s = impl_->MutS(Stage::Position);
  impl_->body->Mobod(j).setOneQ(s, j.qi, (angle_rad - j.offset) / j.sign);
}
void Simulation::SetJointRate(const std::string& joint, double rate) {
  const body::Joint& j = impl_->body->joints[JointIndex(joint)];
  State& s = impl_->MutS(Stage::Velocity);
  impl_->body->Mobod(j).setOneU(s, j.qi, rate / j.sign);
}
void Simulation::SetGravityEnabled(bool on) {
  State& s = impl_->MutS(Stage::Instance);
  impl_->gravity.setMagnitude(s, on ? body::kGravity : 0.0);
}
void Simulation::SetExternalForce(const std::string& segment, const std::array<double, 3>& f) {
  const size_t i = Lookup(impl_->segment_index, segment, "segment");
  impl_->external->Set(i, Vec3(f[0], f[1], f[2]));
  State& s = impl_->MutS(Stage::Dynamics);
  if (impl_->initialized) s.invalidateAllCacheAtOrAbove(Stage::Dynamics);
}
void Simulation::SetRootPose(const std::array<double, 3>& p, double yaw) {
  State& s = impl_->MutS(Stage::Position);
  impl_->body->segments[body::kRoot].setQToFitTransform(
      s, Transform(Rotation(yaw, ZAxis), Vec3(p[0], p[1], p[2])));
}
void Simulation::SetRootVelocity(const std::array<double, 3>& v, const std::array<double, 3>& w) {
  State& s = impl_->MutS(Stage::Velocity);
  impl_->body->segments[body::kRoot].setUToFitVelocity(
      s, SpatialVec(Vec3(w[0], w[1], w[2]), Vec3(v[0], v[1], v[2])));
}

std::string Simulation::Describe() const {
  const Impl& m = *impl_;
  const IntegratorSettings& is = m.settings.integrator;
  std::ostringstream o;
  if (m.implicit) {
    o << "integrator: " << is.method << ", " << m.Substeps() << " sub-steps of "
      << m.settings.control_step_s / m.Substeps() << " s per control step " << m.settings.control_step_s
      << " s (contact, friction and joint forces implicit"
      << (m.implicit->settings().multirate ? "; one Simbody realization per control step, water and external forces held over it)\n"
                                           : ")\n");
  } else {
    o << "integrator: " << is.method << ", accuracy " << is.accuracy
      << (is.fixed_step_s > 0 ? ", fixed step " : ", max step ")
      << (is.fixed_step_s > 0 ? is.fixed_step_s : is.max_step_s > 0 ? is.max_step_s : m.settings.control_step_s)
      << " s; control step " << m.settings.control_step_s << " s\n";
  }
  o << "environment: " << EnvironmentName(m.settings.environment) << "\n";
  const bool elastic = m.model.friction_model == "elastic";
  if (m.on_ground())
    o << "contact: 4 foot spheres and the lowest line of each of the 15 axial segments (held at its ends) "
         "on z=0, Hunt-Crossley k " << m.model.contact_stiffness
      << " N/m^1.5, c " << m.model.contact_dissipation << " s/m; "
      << (elastic ? "elastic" : "regularised") << " Coulomb friction mu " << m.model.foot_friction
      << " (feet), " << m.model.tail_friction << " (tail), " << m.model.body_friction << " (head, neck, trunk), "
      << (elastic ? "anchor spring " + std::to_string(m.model.friction_stiffness) + " N/m, damper " +
                        std::to_string(m.model.friction_damping) + " N s/m\n"
                  : "transition velocity " + std::to_string(m.model.transition_velocity) + " m/s\n");
  else
    o << "water: quadratic drag rho " << m.model.water_density << " kg/m^3, C across "
      << m.model.drag_across << ", along " << m.model.drag_along
      << ", relative density " << m.model.relative_density
      << (m.model.relative_density == 1.0 ? " (neutral)" : "") << ", lung offset "
      << m.model.lung_offset * 1e3 << " mm\n";
  return o.str();
}

IntegratorStats Simulation::integrator_stats() const {
  IntegratorStats st;
  if (impl_->implicit) {
    const step::ImplicitStats& is = impl_->implicit->stats();
    st.steps = is.substeps;
    st.attempts = is.substeps + is.retries;
    st.realizations = is.realizations;
    st.error_test_failures = is.retries;
    return st;
  }
  if (!impl_->initialized) return st;
  const Integrator& in = *impl_->integ;
  st.steps = in.getNumStepsTaken();
  st.attempts = in.getNumStepsAttempted();
  st.realizations = in.getNumRealizations();
  st.error_test_failures = in.getNumErrorTestFailures();
  return st;
}

}  // namespace salamander
