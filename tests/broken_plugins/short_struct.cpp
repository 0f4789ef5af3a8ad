// A table as compiled against an older, shorter salamander_plugin (no telemetry field):
// struct_size is smaller than the host's sizeof(salamander_plugin).
#include <cstddef>

#include "raw_table.hpp"

static salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("short_struct");
  t.struct_size = static_cast<uint32_t>(offsetof(salamander_plugin, telemetry));
  return t;
}
BROKEN_RAW_ENTRY(Make())
