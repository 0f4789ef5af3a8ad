// A raw C table whose step returns SALAMANDER_ERROR with its own message, from fail_at_s on.
#include "raw_table.hpp"

static int FailingStep(void* p, const salamander_sensors* s, double* act, size_t m, char* err,
                       size_t n) {
  if (s->time_s >= static_cast<broken_raw::Instance*>(p)->fail_at_s - 1e-9) {
    std::snprintf(err, n, "step_error: joint sensor 'lf_elbow' out of calibration");
    return SALAMANDER_ERROR;
  }
  return broken_raw::Step(p, s, act, m, err, n);
}

static salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("step_error");
  t.step = &FailingStep;
  return t;
}
BROKEN_RAW_ENTRY(Make())
