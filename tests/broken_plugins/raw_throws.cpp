// A raw C table (no helper) whose step lets a C++ exception escape across the C boundary,
// from fail_at_s on. The host must catch it and report it.
#include <stdexcept>

#include "raw_table.hpp"

static int ThrowingStep(void* p, const salamander_sensors* s, double* act, size_t m, char* err,
                        size_t n) {
  if (s->time_s >= static_cast<broken_raw::Instance*>(p)->fail_at_s - 1e-9)
    throw std::runtime_error("raw_throws: lookup table index out of bounds");
  return broken_raw::Step(p, s, act, m, err, n);
}

static salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("raw_throws");
  t.step = &ThrowingStep;
  return t;
}
BROKEN_RAW_ENTRY(Make())
