// libFuzzer target: the --set parser. Each input line is one --set argument applied to a
// fixed trial file, which is then loaded.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "common.hpp"
#include "salamander/trial.hpp"

namespace {
const char* kBase = R"(trial:
  environment: ground
  duration_s: 1.0
  seed: 3
telemetry:
  period_s: 0.005
controller:
  plugin: prescribed
  prescribed:
    frequency_Hz: 2.0
)";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> sets;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(in, line) && sets.size() < 16;) sets.push_back(line);
  try {
    for (size_t i = 0; i < sets.size(); ++i) salamander::ParseSetArgument(sets[i], "--set " + std::to_string(i + 1));
  } catch (const salamander::ConfigError& e) {
    salamander::fuzz::CheckError(e);
  }
  try {
    salamander::TrialConfig c = salamander::LoadTrialConfigString(kBase, "base.yaml", sets);
    (void)c.root.Dump();
  } catch (const salamander::ConfigError& e) {
    salamander::fuzz::CheckError(e);
  }
  return 0;
}
