// A table built for a future host: abi_version 99.
#include "raw_table.hpp"

static salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("wrong_abi");
  t.abi_version = 99;
  return t;
}
BROKEN_RAW_ENTRY(Make())
