// A raw table whose state_size() reports 2^60 bytes (and no telemetry): a snapshot of it must end
// the trial as the controller's failure, by name (exit 2), not a raw allocation error.
#include "raw_table.hpp"

namespace {
int HugeState(void*, size_t* size, char*, size_t) {
  *size = size_t{1} << 60;
  return SALAMANDER_OK;
}
salamander_plugin Table() {
  salamander_plugin t = broken_raw::ValidTable("huge_state");
  t.state_size = &HugeState;
  return t;
}
}  // namespace

BROKEN_RAW_ENTRY(Table())
