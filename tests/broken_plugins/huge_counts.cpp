// A raw table that reports absurd sizes: 2^60 telemetry values and a 2^60-byte state. The host
// must refuse both by name (exit 2), not die of a raw allocation error.
#include "raw_table.hpp"

namespace {
size_t HugeTelemetry(void*, const char**, double*, size_t) { return size_t{1} << 60; }
int HugeState(void*, size_t* size, char*, size_t) {
  *size = size_t{1} << 60;
  return SALAMANDER_OK;
}
salamander_plugin Table() {
  salamander_plugin t = broken_raw::ValidTable("huge_counts");
  t.telemetry = &HugeTelemetry;
  t.state_size = &HugeState;
  return t;
}
}  // namespace

BROKEN_RAW_ENTRY(Table())
