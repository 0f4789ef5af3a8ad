#pragma once
/// @file trial_spec.hpp  A trial as a user names it (config, model, controller, overrides), and
/// what every host derives from it the same way: the resolved config and model.
/// salamander-sim and the Python bindings both use it (the log's record is Trial's own).
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/model.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

namespace salamander {

/// What a host is given, as written by the user.
struct TrialSpec {
  std::string config;                     ///< trial name or path (FindConfigFile)
  std::string model = "model/salamander"; ///< model name or path
  std::string controller;                 ///< replaces the config's controller section ("": keep)
  std::vector<std::string> sets;          ///< "a.b=value" overrides, applied in order
  std::string duration_s;                 ///< as given ("": the config's); checked like the file key
  std::string seed;                       ///< as given ("": the config's); an unsigned 64-bit integer
};

struct ResolvedTrial {
  TrialConfig config;
  std::string config_path;
  ModelParams model;
  std::string model_path;
};

/// Finds and loads the trial and the model. The controller replacement (its parameters at
/// their defaults unless a set gives them), then the sets in order, then duration and seed are
/// applied to the document and checked by the loader like the file's own keys.
/// @throws ConfigError (file:line, or the argument), std::runtime_error for a config not found.
ResolvedTrial ResolveTrial(const TrialSpec& spec);


}  // namespace salamander
