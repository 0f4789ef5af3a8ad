// salamander-log-check LOG...: prints "VERDICT MESSAGE" for each log, the C++ framing check's
// verdict and message (CheckLogFraming), exactly as `python -m salamander.log --check LOG...`
// prints Python's. Exit 1 if a log is corrupt or cannot be opened. Used by
// tests/log_fuzz/test_log_processes.py to compare the two checkers on the same files.
#include <cstdio>
#include <exception>

#include "salamander/log_framing.hpp"

int main(int argc, char** argv) {
  int status = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      const salamander::LogFraming f = salamander::CheckLogFraming(argv[i]);
      std::printf("%s %s\n", salamander::LogVerdictName(f.verdict), f.message.c_str());
      if (f.verdict == salamander::LogVerdict::kCorrupt) status = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "salamander-log-check: %s\n", e.what());
      status = 1;
    }
  }
  return status;
}
