// A plugin built against the ABI-1 header (plugin_api_v1.h, a frozen copy of 0.1's): the host
// must load it, hand it the ABI-1 sensors and read its gait period from its "frequency_Hz"
// telemetry value. Its step() checks the sensors it gets (a host passing the ABI-2 layout would
// shift every field by the struct_size word) and holds the standing pattern.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>

#include "plugin_api_v1.h"

namespace {

struct Instance {
  size_t num_muscles = 0;
  size_t num_joints = 0;
  double last_time = -1;
  bool standing[64] = {};
};

const char* kKinds[] = {"_abductor", "_adductor", "_extensor", "_flexor"};

int Create(const salamander_create_args* a, void** out, char* err, size_t n) {
  auto* inst = new (std::nothrow) Instance;
  if (!inst || a->num_muscles > 64) {
    std::snprintf(err, n, "abi1: cannot create");
    delete inst;
    return SALAMANDER_ERROR;
  }
  inst->num_muscles = a->num_muscles;
  inst->num_joints = a->num_joints;
  for (size_t i = 0; i < a->num_muscles; ++i) {
    const size_t len = std::strlen(a->muscle_names[i]);
    for (const char* k : kKinds) {
      const size_t kl = std::strlen(k);
      if (len > kl && std::strcmp(a->muscle_names[i] + len - kl, k) == 0) inst->standing[i] = true;
    }
  }
  *out = inst;
  return SALAMANDER_OK;
}
void Destroy(void* p) { delete static_cast<Instance*>(p); }
int Reset(void*, char*, size_t) { return SALAMANDER_OK; }
int Step(void* p, const salamander_sensors* s, double* act, size_t m, char* err, size_t n) {
  auto* inst = static_cast<Instance*>(p);
  // The ABI-1 layout: time first, then the joint count.
  if (s->num_joints != inst->num_joints || !std::isfinite(s->time_s) || s->time_s < inst->last_time ||
      s->time_s > 1e6 || !std::isfinite(s->heading_rad) || s->com_m[2] <= 0 || s->com_m[2] > 1) {
    std::snprintf(err, n, "abi1: the sensors are not in the ABI-1 layout (time %g, joints %zu of %zu, COM z %g)",
                  s->time_s, s->num_joints, inst->num_joints, s->com_m[2]);
    return SALAMANDER_ERROR;
  }
  inst->last_time = s->time_s;
  for (size_t i = 0; i < m; ++i) act[i] = inst->standing[i] ? 0.2 : 0.0;
  return SALAMANDER_OK;
}
int StateSize(void*, size_t* size, char*, size_t) {
  *size = 0;
  return SALAMANDER_OK;
}
int SaveState(void*, uint8_t*, size_t, char*, size_t) { return SALAMANDER_OK; }
int RestoreState(void*, const uint8_t*, size_t, char*, size_t) { return SALAMANDER_OK; }
size_t Telemetry(void*, const char** names, double* values, size_t cap) {
  if (names && values && cap >= 1) {
    names[0] = "frequency_Hz";
    values[0] = 1.25;
  }
  return 1;
}

const salamander_param_decl kParams[] = {
    {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s", "0", 0.0, 1e6, "unused (the broken plugins' common parameter)"}};

}  // namespace

extern "C" __attribute__((visibility("default"))) const salamander_plugin* salamander_plugin_entry(void) {
  static const salamander_plugin table = {SALAMANDER_PLUGIN_ABI_VERSION, (uint32_t)sizeof(salamander_plugin),
                                          "abi1", "0.1.0", "built against plugin ABI 1 (tests)", 1, kParams,
                                          &Create, &Destroy, &Reset, &Step, &StateSize, &SaveState, &RestoreState,
                                          &Telemetry};
  return &table;
}
