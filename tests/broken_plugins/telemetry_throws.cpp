// A raw C table whose telemetry() lets a C++ exception escape across the C boundary (and whose
// destroy() does too): the host must guard both calls, never std::terminate (issue 13).
#include <stdexcept>

#include "raw_table.hpp"

static size_t ThrowingTelemetry(void*, const char**, double*, size_t) {
  throw std::runtime_error("telemetry_throws: no such channel");
}

static void ThrowingDestroy(void* p) {
  broken_raw::Destroy(p);
  throw std::runtime_error("telemetry_throws: destroy failed");
}

static salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("telemetry_throws");
  t.telemetry = &ThrowingTelemetry;
  t.destroy = &ThrowingDestroy;
  return t;
}
BROKEN_RAW_ENTRY(Make())
