// A raw table whose create() never returns, as a plugin waiting on a lock or a device would:
// the host's plugin watchdog must end it (--plugin-timeout), and one SIGTERM must end it too.
#include <chrono>
#include <thread>

#include "raw_table.hpp"

namespace {
int CreateHangs(const salamander_create_args*, void**, char*, size_t) {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}
salamander_plugin Table() {
  salamander_plugin t = broken_raw::ValidTable("create_hangs");
  t.create = &CreateHangs;
  return t;
}
}  // namespace

BROKEN_RAW_ENTRY(Table())
