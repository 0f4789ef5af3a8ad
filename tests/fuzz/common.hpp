#pragma once
// What a fuzz target accepts: only the loader's own error type, and only with a message that
// starts "FILE:LINE: ". Anything else (another exception, a malformed message) aborts, which
// libFuzzer reports as a crash.
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include "salamander/config.hpp"

namespace salamander::fuzz {

inline void CheckError(const ConfigError& e) {
  // ECMAScript, where [^\n] means "not a newline" (in POSIX extended syntax the backslash is
  // literal inside brackets, so "--set 'trial.duration_s=x':0: ..." failed on its 'n').
  static const std::regex kLocation("^[^\\n]+:[0-9]+: .+");
  const std::string what = e.what();
  if (!std::regex_search(what, kLocation)) {
    std::fprintf(stderr, "config error without FILE:LINE: prefix: %s\n", what.c_str());
    std::abort();
  }
}

}  // namespace salamander::fuzz
