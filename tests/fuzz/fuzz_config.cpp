// libFuzzer target: the YAML config loader, the model loader and the trial loader on arbitrary
// text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common.hpp"
#include "salamander/model.hpp"
#include "salamander/trial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    salamander::ConfigNode root = salamander::ConfigNode::LoadString(text, "fuzz.yaml");
    try {
      salamander::LoadModel(root);
    } catch (const salamander::ConfigError& e) {
      salamander::fuzz::CheckError(e);
    }
    try {
      salamander::TrialConfig c = salamander::LoadTrialConfigNode(root);
      (void)c.root.Dump();
    } catch (const salamander::ConfigError& e) {
      salamander::fuzz::CheckError(e);
    }
  } catch (const salamander::ConfigError& e) {
    salamander::fuzz::CheckError(e);
  }
  return 0;
}
