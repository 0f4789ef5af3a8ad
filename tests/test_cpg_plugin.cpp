// The built cpg.so through the C ABI: dlopen(RTLD_NOW | RTLD_LOCAL), salamander_plugin_entry,
// create with the model's 52 muscles, 1000 steps. This binary also links salamander_cpg_core
// (with its own static SUNDIALS); the plugin must use its private copy and agree bit for bit.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "cpg/controller.hpp"
#include "cpg/params.hpp"
#include "salamander/plugin_api.h"

#ifndef CPG_PLUGIN_PATH
#error "CPG_PLUGIN_PATH must name the built cpg.so"
#endif

using namespace salamander::cpg;

namespace {

std::vector<std::string> Muscles() {
  std::vector<std::string> m;
  for (const char* j : kAxialJoints) {
    m.push_back(std::string(j) + "_left");
    m.push_back(std::string(j) + "_right");
  }
  for (const char* l : kLimbs)
    for (const char* k : {"protractor", "retractor", "abductor", "adductor", "extensor", "flexor"})
      m.push_back(std::string(l) + "_" + k);
  return m;
}

std::vector<std::string> Joints() {
  std::vector<std::string> j(kAxialJoints.begin(), kAxialJoints.end());
  j.push_back("tail_pitch");
  for (int l = 0; l < kNumLimbs; ++l) {
    const std::string name = kLimbs[l];
    j.push_back(name + "_protraction");
    j.push_back(name + "_abduction");
    j.push_back(name + (IsForeLimb(l) ? "_elbow" : "_knee"));
  }
  return j;
}

struct Plugin {
  void* handle = nullptr;
  const salamander_plugin* table = nullptr;
  Plugin() {
    handle = dlopen(CPG_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    if (!handle) return;
    auto entry = reinterpret_cast<salamander_plugin_entry_fn>(dlsym(handle, SALAMANDER_PLUGIN_ENTRY_SYMBOL));
    if (entry) table = entry();
  }
  ~Plugin() {
    if (handle) dlclose(handle);
  }
};

struct Args {
  std::vector<std::string> muscles = Muscles(), joints = Joints();
  std::vector<const char*> m, j;
  ParamValues values;
  salamander_create_args a{};
  explicit Args(const salamander_plugin* t) : values(t->params, t->num_params) {}
  const salamander_create_args* Get() {
    m.clear();
    j.clear();
    for (auto& s : muscles) m.push_back(s.c_str());
    for (auto& s : joints) j.push_back(s.c_str());
    a.num_muscles = m.size();
    a.muscle_names = m.data();
    a.num_joints = j.size();
    a.joint_names = j.data();
    a.control_step_s = 1e-3;
    a.seed = 17;
    a.params = values.data();
    a.num_params = values.size();
    return &a;
  }
};

}  // namespace

TEST(CpgPlugin, ThroughTheCAbi) {
  Plugin p;
  ASSERT_NE(p.handle, nullptr) << dlerror();
  ASSERT_NE(p.table, nullptr);
  const salamander_plugin& t = *p.table;
  EXPECT_EQ(t.abi_version, SALAMANDER_PLUGIN_ABI_VERSION);
  EXPECT_EQ(t.struct_size, sizeof(salamander_plugin));
  EXPECT_STREQ(t.name, "cpg");
  ASSERT_EQ(t.num_params, kNumCpgParams);
  for (std::size_t i = 0; i < t.num_params; ++i) EXPECT_STREQ(t.params[i].name, kCpgParams[i].name);
  ASSERT_NE(t.telemetry, nullptr);
  ASSERT_EQ(Joints().size(), 27u);
  ASSERT_EQ(Muscles().size(), 52u);

  Args args(p.table);
  args.values.Set("drive_left", 2.0).Set("drive_right", 2.0);
  void* inst = nullptr;
  char err[512] = "";
  ASSERT_EQ(t.create(args.Get(), &inst, err, sizeof err), SALAMANDER_OK) << err;

  // The same controller in process (static core, its own SUNDIALS copy).
  salamander::ControllerSetup setup;
  setup.muscle_names = args.muscles;
  setup.joint_names = args.joints;
  setup.control_step_s = 1e-3;
  setup.seed = 17;
  CpgController local(setup, args.values.Build());

  std::vector<double> angles(27, 0.0), rates(27, 0.0), act(52), ref(52);
  salamander_sensors s{};
  s.num_joints = 27;
  s.joint_angle_rad = angles.data();
  s.joint_rate_rad_s = rates.data();
  salamander::Sensors ls;
  ls.joint_angle_rad = angles;
  ls.joint_rate_rad_s = rates;
  double peak = 0;
  std::vector<uint8_t> snapshot;
  std::vector<double> after_snapshot;
  for (int k = 0; k < 1000; ++k) {
    s.time_s = ls.time_s = k * 1e-3;
    if (k == 600) {
      std::size_t n = 0;
      ASSERT_EQ(t.state_size(inst, &n, err, sizeof err), SALAMANDER_OK) << err;
      snapshot.resize(n);
      ASSERT_EQ(t.save_state(inst, snapshot.data(), n, err, sizeof err), SALAMANDER_OK) << err;
    }
    ASSERT_EQ(t.step(inst, &s, act.data(), act.size(), err, sizeof err), SALAMANDER_OK) << err;
    local.Step(ls, ref);
    if (k == 600) after_snapshot = act;
    for (int i = 0; i < 52; ++i) {
      ASSERT_TRUE(std::isfinite(act[i]));
      ASSERT_GE(act[i], 0.0);
      ASSERT_LE(act[i], 1.0);
      ASSERT_EQ(act[i], ref[i]) << "plugin and in-process core differ at tick " << k;
      peak = std::max(peak, act[i]);
    }
  }
  EXPECT_GT(act[Muscles().size() - 1], 0.0);  // rh_flexor tonic while stepping
  EXPECT_GT(peak, 0.1);

  std::vector<const char*> names(200);
  std::vector<double> values(200);
  const std::size_t n = t.telemetry(inst, names.data(), values.data(), names.size());
  ASSERT_EQ(n, 3u + 64u);
  bool found = false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::string(names[i]) == "frequency_Hz") {
      EXPECT_DOUBLE_EQ(values[i], 0.4);
      found = true;
    }
  EXPECT_TRUE(found);

  // Restore the tick-600 snapshot and replay that tick.
  ASSERT_EQ(t.restore_state(inst, snapshot.data(), snapshot.size(), err, sizeof err), SALAMANDER_OK) << err;
  s.time_s = 0.6;
  ASSERT_EQ(t.step(inst, &s, act.data(), act.size(), err, sizeof err), SALAMANDER_OK) << err;
  EXPECT_EQ(act, after_snapshot);
  EXPECT_EQ(t.reset(inst, err, sizeof err), SALAMANDER_OK) << err;
  t.destroy(inst);

  // Errors come back as codes with a message naming the missing muscle.
  Args missing(p.table);
  missing.muscles.erase(missing.muscles.begin() + 7);  // trunk2_right
  inst = nullptr;
  EXPECT_EQ(t.create(missing.Get(), &inst, err, sizeof err), SALAMANDER_ERROR);
  EXPECT_NE(std::string(err).find("trunk2_right"), std::string::npos) << err;
  EXPECT_EQ(inst, nullptr);

  // A CVODE failure through the ABI: flag name in the message.
  Args tight(p.table);
  tight.values.Set("max_steps", 1.0).Set("rtol", 1e-14).Set("atol", 1e-14);
  ASSERT_EQ(t.create(tight.Get(), &inst, err, sizeof err), SALAMANDER_OK) << err;
  int rc = SALAMANDER_OK;
  for (int k = 0; k < 100 && rc == SALAMANDER_OK; ++k) {
    s.time_s = k * 1e-3;
    rc = t.step(inst, &s, act.data(), act.size(), err, sizeof err);
  }
  EXPECT_EQ(rc, SALAMANDER_ERROR);
  EXPECT_NE(std::string(err).find("CV_TOO_MUCH_WORK"), std::string::npos) << err;
  t.destroy(inst);
}

TEST(CpgPlugin, SurvivesSimbodysSundialsSymbolsLoadedFirst) {
  // libSimTKmath exports SUNDIALS-2.x N_V* symbols (same names, other layout). Loaded first and
  // RTLD_GLOBAL, they would win the symbol lookup of a plugin that imported SUNDIALS. Nothing is
  // linked against Simbody here; it is only dlopen()ed at run time, when installed.
  if (void* already = dlopen(CPG_PLUGIN_PATH, RTLD_NOW | RTLD_NOLOAD)) {
    dlclose(already);
    GTEST_SKIP() << "cpg.so is already loaded in this process (run this case alone)";
  }
  void* simtk = nullptr;
  for (const char* name : {"libSimTKmath.so.3.7", "libSimTKmath.so"})
    if ((simtk = dlopen(name, RTLD_NOW | RTLD_GLOBAL))) break;
  if (!simtk) GTEST_SKIP() << "libSimTKmath is not installed";
  ASSERT_NE(dlsym(simtk, "N_VMake_Serial"), nullptr) << "expected the clashing symbol";

  Plugin p;
  ASSERT_NE(p.handle, nullptr) << dlerror();
  ASSERT_NE(p.table, nullptr);
  Args args(p.table);
  void* inst = nullptr;
  char err[512] = "";
  ASSERT_EQ(p.table->create(args.Get(), &inst, err, sizeof err), SALAMANDER_OK) << err;
  salamander::ControllerSetup setup;
  setup.muscle_names = args.muscles;
  setup.joint_names = args.joints;
  setup.control_step_s = 1e-3;
  setup.seed = 17;
  CpgController local(setup, args.values.Build());
  std::vector<double> angles(27, 0.0), rates(27, 0.0), act(52), ref(52);
  salamander_sensors s{};
  s.num_joints = 27;
  s.joint_angle_rad = angles.data();
  s.joint_rate_rad_s = rates.data();
  salamander::Sensors ls;
  ls.joint_angle_rad = angles;
  ls.joint_rate_rad_s = rates;
  for (int k = 0; k < 1000; ++k) {
    s.time_s = ls.time_s = k * 1e-3;
    ASSERT_EQ(p.table->step(inst, &s, act.data(), act.size(), err, sizeof err), SALAMANDER_OK) << err;
    local.Step(ls, ref);
    ASSERT_EQ(act, ref) << "tick " << k;
  }
  p.table->destroy(inst);
  dlclose(simtk);
}
