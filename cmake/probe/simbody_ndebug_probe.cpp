// Configure-time probe (cmake/SalamanderDeps.cmake): builds a small Simbody system the way the
// simulator does (a custom force with a discrete variable and a cache entry, a pendulum under
// gravity) and steps it. Compiled once with -UNDEBUG and once with -DNDEBUG: a class layout in
// SimTKcommon/internal/StateImpl.h depends on NDEBUG, so only the variant that matches how the
// Simbody library was built runs to the end and gets the pendulum right.
#include <Simbody.h>
#include <cmath>
#include <cstdio>

namespace {
class Probe : public SimTK::Force::Custom::Implementation {
 public:
  explicit Probe(const SimTK::MobilizedBody::Pin& pin) : pin_(pin) {}
  void realizeTopology(SimTK::State& state) const override {
    auto* self = const_cast<Probe*>(this);
    self->var_ = pin_.getMatterSubsystem().allocateDiscreteVariable(
        state, SimTK::Stage::Dynamics, new SimTK::Value<double>(0.0));
    self->cache_ = pin_.getMatterSubsystem().allocateCacheEntry(
        state, SimTK::Stage::Dynamics, new SimTK::Value<double>(0.0));
  }
  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility) const override {
    const double gain = SimTK::Value<double>::downcast(
        pin_.getMatterSubsystem().getDiscreteVariable(state, var_));
    SimTK::Value<double>::updDowncast(pin_.getMatterSubsystem().updCacheEntry(state, cache_)) = gain;
    pin_.applyOneMobilityForce(state, 0, -gain * pin_.getOneU(state, 0), mobility);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody::Pin pin_;
  SimTK::DiscreteVariableIndex var_;
  SimTK::CacheEntryIndex cache_;
};
}  // namespace

int main() {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::Force::Gravity gravity(forces, matter, SimTK::Vec3(0, -9.81, 0));
  SimTK::Body::Rigid body(SimTK::MassProperties(1.0, SimTK::Vec3(0), SimTK::UnitInertia(1e-6)));
  SimTK::MobilizedBody::Pin pin(matter.Ground(), SimTK::Transform(), body,
                                SimTK::Transform(SimTK::Vec3(0, 1.0, 0)));
  SimTK::Force::Custom probe(forces, new Probe(pin));
  SimTK::State state = system.realizeTopology();
  pin.setAngle(state, 0.1);
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-8);
  integ.initialize(state);
  while (integ.getTime() < 0.5) integ.stepTo(0.5);  // may return at once after initialize()
  // Small-angle pendulum of length 1 m: theta(t) ~ 0.1 cos(sqrt(g) t).
  const double got = pin.getAngle(integ.getState());
  const double want = 0.1 * std::cos(std::sqrt(9.81) * 0.5);
  std::printf("%.6f %.6f\n", got, want);
  return std::fabs(got - want) < 1e-3 ? 0 : 1;
}
