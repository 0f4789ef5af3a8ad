#pragma once
// Shared by the raw-C-table broken plugins (no salamander/plugin.hpp helper): a minimal table
// whose functions succeed, for the tests to break one field or one function at a time.
#include <cstdio>
#include <cstring>
#include <new>

#include "salamander/plugin_api.h"

namespace broken_raw {

struct Instance {
  size_t num_muscles = 0;
  double fail_at_s = 0;
};

inline int Create(const salamander_create_args* a, void** out, char* err, size_t n) {
  auto* inst = new (std::nothrow) Instance;
  if (!inst) {
    std::snprintf(err, n, "out of memory");
    return SALAMANDER_ERROR;
  }
  inst->num_muscles = a->num_muscles;
  for (size_t i = 0; i < a->num_params; ++i)
    if (std::strcmp(a->params[i].name, "fail_at_s") == 0) inst->fail_at_s = a->params[i].number;
  *out = inst;
  return SALAMANDER_OK;
}
inline void Destroy(void* p) { delete static_cast<Instance*>(p); }
inline int Reset(void*, char*, size_t) { return SALAMANDER_OK; }
inline int Step(void* p, const salamander_sensors*, double* act, size_t m, char*, size_t) {
  (void)p;
  for (size_t i = 0; i < m; ++i) act[i] = 0.0;
  return SALAMANDER_OK;
}
inline int StateSize(void*, size_t* size, char*, size_t) {
  *size = 0;
  return SALAMANDER_OK;
}
inline int SaveState(void*, uint8_t*, size_t, char*, size_t) { return SALAMANDER_OK; }
inline int RestoreState(void*, const uint8_t*, size_t, char*, size_t) { return SALAMANDER_OK; }

inline const salamander_param_decl kParams[] = {
    {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s", "0", 0.0, 1e6, "time of the first failing step"}};

// A complete, valid table; each plugin copies it and breaks one thing.
inline salamander_plugin ValidTable(const char* name) {
  salamander_plugin t{};
  t.abi_version = SALAMANDER_PLUGIN_ABI_VERSION;
  t.struct_size = static_cast<uint32_t>(sizeof(salamander_plugin));
  t.name = name;
  t.version = "0.0.1";
  t.description = "broken on purpose (tests/broken_plugins)";
  t.num_params = 1;
  t.params = kParams;
  t.create = &Create;
  t.destroy = &Destroy;
  t.reset = &Reset;
  t.step = &Step;
  t.state_size = &StateSize;
  t.save_state = &SaveState;
  t.restore_state = &RestoreState;
  t.telemetry = nullptr;
  return t;
}

}  // namespace broken_raw

#define BROKEN_RAW_ENTRY(EXPR)                                                                  \
  extern "C" __attribute__((visibility("default"))) const salamander_plugin*                   \
  salamander_plugin_entry(void) {                                                               \
    static const salamander_plugin table = (EXPR);                                              \
    return &table;                                                                              \
  }
