// The prescribed.so and tonic.so shims through the C ABI (plugin_api.h), loaded with dlopen.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "prescribed/params.hpp"
#include "salamander/plugin_api.h"

namespace {

std::vector<std::string> Names() {
  std::vector<std::string> m;
  for (const char* j : salamander::prescribed::kAxialJoints) {
    m.push_back(std::string(j) + "_left");
    m.push_back(std::string(j) + "_right");
  }
  for (const char* l : salamander::prescribed::kLimbs)
    for (const char* k : salamander::prescribed::kLimbMuscles) m.push_back(std::string(l) + "_" + k);
  return m;
}

struct Loaded {
  void* handle = nullptr;
  const salamander_plugin* table = nullptr;
  explicit Loaded(const char* path) {
    handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!handle) return;
    auto entry = reinterpret_cast<salamander_plugin_entry_fn>(dlsym(handle, SALAMANDER_PLUGIN_ENTRY_SYMBOL));
    if (entry) table = entry();
  }
  ~Loaded() {
    if (handle) dlclose(handle);
  }
};

// Host-side defaults: numbers parsed from the YAML text, lists as [] only (all defaults are []).
struct Args {
  std::vector<std::string> names;
  std::vector<const char*> name_ptrs;
  std::vector<salamander_param_value> values;
  salamander_create_args args{};
  Args(const salamander_plugin* p, std::vector<std::string> muscles) : names(std::move(muscles)) {
    for (const auto& n : names) name_ptrs.push_back(n.c_str());
    for (size_t i = 0; i < p->num_params; ++i) {
      const auto& d = p->params[i];
      salamander_param_value v{};
      v.name = d.name;
      v.type = d.type;
      if (d.type == SALAMANDER_PARAM_STRING) v.text = d.default_value;
      else if (d.type != SALAMANDER_PARAM_LIST) v.number = std::strtod(d.default_value, nullptr);
      values.push_back(v);
    }
    args.num_muscles = names.size();
    args.muscle_names = name_ptrs.data();
    args.control_step_s = 1e-3;
    args.seed = 1;
    args.num_params = values.size();
    args.params = values.data();
  }
  void SetText(const char* name, const char* text) {
    for (auto& v : values)
      if (std::string(v.name) == name) v.text = text;
  }
};

salamander_sensors Sensors(double t, std::vector<double>& buf) {
  salamander_sensors s{};
  s.time_s = t;
  s.num_joints = 27;
  buf.assign(27, 0.0);
  s.joint_angle_rad = buf.data();
  s.joint_rate_rad_s = buf.data();
  return s;
}

void CheckTable(const salamander_plugin* p, const char* name) {
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->abi_version, SALAMANDER_PLUGIN_ABI_VERSION);
  EXPECT_GE(p->struct_size, sizeof(salamander_plugin));
  EXPECT_STREQ(p->name, name);
  EXPECT_NE(p->version, nullptr);
  EXPECT_NE(p->description, nullptr);
  EXPECT_GT(p->num_params, 0u);
  for (size_t i = 0; i < p->num_params; ++i) {
    EXPECT_NE(p->params[i].name, nullptr);
    EXPECT_NE(p->params[i].doc, nullptr);
    EXPECT_NE(p->params[i].default_value, nullptr);
    EXPECT_NE(p->params[i].unit, nullptr);
  }
  for (auto fn : {(void*)p->create, (void*)p->destroy, (void*)p->reset, (void*)p->step,
                  (void*)p->state_size, (void*)p->save_state, (void*)p->restore_state})
    EXPECT_NE(fn, nullptr);
}

}  // namespace

TEST(PrescribedPlugin, CAbiRoundTrip) {
  Loaded so(PRESCRIBED_PLUGIN_PATH);
  ASSERT_NE(so.handle, nullptr) << dlerror();
  const salamander_plugin* p = so.table;
  CheckTable(p, "prescribed");
  EXPECT_EQ(p->num_params, salamander::prescribed::kNumPrescribedParams);
  Args a(p, Names());
  a.SetText("gait", "trotting");
  char err[512] = "";
  void* inst = nullptr;
  ASSERT_EQ(p->create(&a.args, &inst, err, sizeof err), SALAMANDER_OK) << err;
  std::vector<double> act(52, -1), buf;
  for (int i = 0; i < 1000; ++i) {
    auto s = Sensors(i * 1e-3, buf);
    ASSERT_EQ(p->step(inst, &s, act.data(), act.size(), err, sizeof err), SALAMANDER_OK) << err;
    for (double x : act) {
      ASSERT_GE(x, 0.0);
      ASSERT_LE(x, 1.0);
    }
  }
  // Telemetry: phase, frequency_Hz, turning.
  ASSERT_NE(p->telemetry, nullptr);
  const char* names[8];
  double values[8];
  ASSERT_EQ(p->telemetry(inst, names, values, 8), 3u);
  EXPECT_STREQ(names[0], "phase");
  EXPECT_NEAR(values[0], std::fmod(2.0 * 0.999, 1.0), 1e-9);
  EXPECT_STREQ(names[1], "frequency_Hz");
  EXPECT_EQ(values[1], 2.0);
  EXPECT_STREQ(names[2], "turning");
  // State.
  size_t n = 0;
  ASSERT_EQ(p->state_size(inst, &n, err, sizeof err), SALAMANDER_OK);
  EXPECT_EQ(n, 16u);
  std::vector<uint8_t> state(n);
  ASSERT_EQ(p->save_state(inst, state.data(), n, err, sizeof err), SALAMANDER_OK) << err;
  EXPECT_EQ(p->save_state(inst, state.data(), n - 1, err, sizeof err), SALAMANDER_ERROR);
  ASSERT_EQ(p->reset(inst, err, sizeof err), SALAMANDER_OK);
  ASSERT_EQ(p->restore_state(inst, state.data(), n, err, sizeof err), SALAMANDER_OK) << err;
  p->telemetry(inst, names, values, 8);
  EXPECT_NEAR(values[0], std::fmod(2.0 * 0.999, 1.0), 1e-9);
  EXPECT_EQ(p->restore_state(inst, state.data(), 3, err, sizeof err), SALAMANDER_ERROR);
  EXPECT_NE(std::string(err).find("malformed"), std::string::npos) << err;
  // Wrong activation count is an error, not a crash.
  auto s = Sensors(0.5, buf);
  EXPECT_EQ(p->step(inst, &s, act.data(), 51, err, sizeof err), SALAMANDER_ERROR);
  p->destroy(inst);
}

TEST(PrescribedPlugin, ErrorsBecomeCodesWithMessages) {
  Loaded so(PRESCRIBED_PLUGIN_PATH);
  ASSERT_NE(so.table, nullptr) << dlerror();
  const salamander_plugin* p = so.table;
  auto names = Names();
  names.erase(names.begin() + 44);  // lh_extensor (limb muscles start at 28)
  const std::string missing = Names()[44];
  Args a(p, names);
  char err[512] = "";
  void* inst = nullptr;
  EXPECT_EQ(p->create(&a.args, &inst, err, sizeof err), SALAMANDER_ERROR);
  EXPECT_NE(std::string(err).find(missing), std::string::npos) << err;
  Args b(p, Names());
  b.SetText("gait", "hopping");
  EXPECT_EQ(p->create(&b.args, &inst, err, sizeof err), SALAMANDER_ERROR);
  EXPECT_NE(std::string(err).find("gait"), std::string::npos) << err;
}

TEST(TonicPlugin, CAbiRoundTrip) {
  Loaded so(TONIC_PLUGIN_PATH);
  ASSERT_NE(so.handle, nullptr) << dlerror();
  const salamander_plugin* p = so.table;
  CheckTable(p, "tonic");
  EXPECT_EQ(p->num_params, 7u);
  Args a(p, Names());
  char err[512] = "";
  void* inst = nullptr;
  ASSERT_EQ(p->create(&a.args, &inst, err, sizeof err), SALAMANDER_OK) << err;
  std::vector<double> act(52, -1), buf;
  auto s = Sensors(0.25, buf);
  ASSERT_EQ(p->step(inst, &s, act.data(), act.size(), err, sizeof err), SALAMANDER_OK) << err;
  const auto n = Names();
  for (size_t k = 0; k < 52; ++k) {
    const bool zero = k < 28 || n[k].find("tractor") != std::string::npos;
    EXPECT_DOUBLE_EQ(act[k], zero ? 0.0 : 0.2) << n[k];
  }
  size_t size = 99;
  ASSERT_EQ(p->state_size(inst, &size, err, sizeof err), SALAMANDER_OK);
  EXPECT_EQ(size, 0u);
  p->destroy(inst);
}
