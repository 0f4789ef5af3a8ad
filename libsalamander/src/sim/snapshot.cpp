// Snapshots of a simulation: everything the integration carries across ticks, as text with
// hex floats, so that a resumed trial continues bit-identically.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "salamander/simulation.hpp"
#include "sim/simulation_impl.hpp"

namespace salamander {

using namespace SimTK;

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
    const Vector& E = m.slots.Activations(s);
    for (int i = 0; i < E.size(); ++i) hex(E[i]);
  } else {
    for (double a : m.activations) hex(a);
  }
  out << "\nheading";
  hex(m.heading);
  out << "\nwork";
  hex(m.muscle_work);
  out << "\nstep";
  hex(m.initialized && m.integ ? m.integ->getPredictedNextStepSize() : 0.0);
  const Vector& A = m.slots.Anchors(s);
  out << "\nanchors " << A.size();
  for (int i = 0; i < A.size(); ++i) hex(A[i]);
  if (m.implicit) {
    // The implicit stepper's applied contact forces (the next sample reports them).
    const auto& F = m.implicit->applied_contact_forces();
    out << "\ncontact_forces " << F.size();
    for (const Vec3& f : F)
      for (int k = 0; k < 3; ++k) hex(f[k]);
  }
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
  // finite: time, q and u (unused friction anchors are NaN).
  auto num = [&](bool finite = false) {
    std::string t;
    in >> t;
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end || (finite && !std::isfinite(v))) throw std::invalid_argument("state: bad number '" + t + "'");
    return v;
  };
  State s = m.state;  // topology-compatible copy
  read("tick");
  int64_t tick = -1;
  in >> tick;
  if (!in || tick < 0) throw std::invalid_argument("state: bad tick");
  read("time");
  s.setTime(num(true));
  read("q");
  int nq = 0;
  in >> nq;
  if (nq != s.getNQ()) throw std::invalid_argument("state: q size mismatch");
  for (int i = 0; i < nq; ++i) s.updQ()[i] = num(true);
  read("u");
  int nu = 0;
  in >> nu;
  if (nu != s.getNU()) throw std::invalid_argument("state: u size mismatch");
  for (int i = 0; i < nu; ++i) s.updU()[i] = num(true);
  read("activations");
  size_t na = 0;
  in >> na;
  if (na != m.activations.size()) throw std::invalid_argument("state: activation count mismatch");
  for (size_t i = 0; i < na; ++i) m.activations[i] = num();
  read("held");
  na = 0;
  in >> na;
  Vector& E = m.slots.UpdActivations(s);
  if (na != static_cast<size_t>(E.size())) throw std::invalid_argument("state: held activation count mismatch");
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
  Vector& A = m.slots.UpdAnchors(s);
  if (nanch != A.size()) throw std::invalid_argument("state: friction anchor count mismatch");
  for (int i = 0; i < nanch; ++i) A[i] = num();
  std::vector<Vec3> forces;
  if (m.implicit) {
    read("contact_forces");
    size_t nf = 0;
    in >> nf;
    if (nf != m.implicit->applied_contact_forces().size())
      throw std::invalid_argument("state: contact force count mismatch (a snapshot of another integrator?)");
    forces.resize(nf);
    for (Vec3& f : forces)
      for (int k = 0; k < 3; ++k) f[k] = num();
  }
  if (!in) throw std::invalid_argument("state: truncated");
  m.tick = tick;
  m.state = s;
  if (m.implicit) {
    m.implicit->upd_applied_contact_forces() = forces;
    m.system.realize(m.state, Stage::Velocity);
    m.initialized = true;
    m.dirty = false;
    return;
  }
  if (step > 0) m.integ->setInitialStepSize(step);
  m.integ->initialize(m.state);
  // initialize() projects (renormalises the root quaternion) where an uninterrupted run would
  // not have: put the saved coordinates back so the continuation is bit-identical.
  State& adv = m.integ->updAdvancedState();
  adv.updQ() = s.getQ();
  adv.updU() = s.getU();
  // ... and the friction anchors, which initialize() has already advanced once.
  m.slots.UpdAnchors(adv) = m.slots.Anchors(s);
  m.initialized = true;
  m.dirty = false;
}

}  // namespace salamander
