// tonic.cpp -- constant activations by muscle kind.
#include "tonic/tonic.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

namespace salamander::tonic {

namespace {

const char* const kAxial[] = {"neck",  "trunk4", "trunk3", "trunk2", "trunk1", "trunk0", "tail7",
                              "tail6", "tail5",  "tail4",  "tail3",  "tail2",  "tail1",  "tail0"};
const char* const kLimbs[] = {"lf", "rf", "lh", "rh"};
const char* const kKinds[] = {"protractor", "retractor", "abductor", "adductor", "extensor", "flexor"};

double Get(const PluginParams& p, const char* name) {
  const double v = p.Number(name);
  if (!std::isfinite(v) || v < 0.0 || v > 1.0)
    throw std::invalid_argument(std::string("tonic: parameter '") + name + "' = " +
                                std::to_string(v) + " is outside [0, 1]");
  return v;
}

}  // namespace

TonicController::TonicController(const ControllerSetup& setup, const PluginParams& params) {
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < setup.muscle_names.size(); ++i) index[setup.muscle_names[i]] = i;
  act_.assign(setup.muscle_names.size(), 0.0);  // muscles this plugin does not know stay at 0
  auto set = [&](const std::string& muscle, double v) {
    auto it = index.find(muscle);
    if (it == index.end())
      throw std::invalid_argument("tonic: muscle '" + muscle +
                                  "' is missing from the model's muscle names");
    act_[it->second] = v;
  };
  const double axial = Get(params, "axial");
  for (const char* j : kAxial) {
    set(std::string(j) + "_left", axial);
    set(std::string(j) + "_right", axial);
  }
  for (const char* kind : kKinds) {
    const double v = Get(params, kind);
    for (const char* l : kLimbs) set(std::string(l) + "_" + kind, v);
  }
}

void TonicController::Step(const Sensors& sensors, std::vector<double>& activations) {
  (void)sensors;
  activations = act_;
}

}  // namespace salamander::tonic
