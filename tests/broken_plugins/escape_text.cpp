// A plugin whose texts carry terminal escape sequences and bytes that are not UTF-8 (issue 13):
// the host must keep and print them escaped (\xNN), never raw. It loads and steps like the raw
// table; with fail_create: true its create() fails with such a message.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "raw_table.hpp"

namespace {

const salamander_param_decl kParams[] = {
    {"fail_at_s", SALAMANDER_PARAM_DOUBLE, "s\x1b[2J", "0", 0.0, 1e6, "time \x1b]0;pwned\x07 of the first failing step"},
    {"fail_create", SALAMANDER_PARAM_BOOL, "", "false", 0.0, 1.0, "create() fails \xc2\x9b" "31m with an escape"}};

int Create(const salamander_create_args* a, void** out, char* err, size_t n) {
  for (size_t i = 0; i < a->num_params; ++i)
    if (std::strcmp(a->params[i].name, "fail_create") == 0 && a->params[i].number != 0) {
      // Fills the whole buffer, without a terminating NUL after the escape.
      static const char kMsg[] = "escape_text: \x1b[31mred\x1b[0m failure \xff\xfe";
      std::memset(err, 'x', n);
      std::memcpy(err, kMsg, std::min(n, sizeof kMsg - 1));
      return SALAMANDER_ERROR;
    }
  return broken_raw::Create(a, out, err, n);
}

const char* const kTelemetryNames[] = {"phase\x1b[31m", "ok_name"};
size_t Telemetry(void*, const char** names, double* values, size_t capacity) {
  for (size_t i = 0; i < 2 && i < capacity; ++i) {
    names[i] = kTelemetryNames[i];
    values[i] = static_cast<double>(i);
  }
  return 2;
}

salamander_plugin Make() {
  salamander_plugin t = broken_raw::ValidTable("\x1b[31mred\x1b[0m\n\x7f");
  t.version = "1.0\x1b[5m";
  t.description = "line one\nline two \x1b[1mbold\x1b[0m \xe2\x80\xae reversed";
  t.num_params = 2;
  t.params = kParams;
  t.create = &Create;
  t.telemetry = &Telemetry;
  return t;
}

}  // namespace

BROKEN_RAW_ENTRY(Make())
