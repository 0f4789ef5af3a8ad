#pragma once
/// @file trial_spec.hpp  A trial as a user names it (config, model, controller, overrides), and
/// what every host derives from it the same way: the resolved config and model.
/// salamander-sim and the Python bindings both use it (the log's record is Trial's own).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/model.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

namespace salamander {

/// The paper's model, the default of TrialSpec::model (a config name).
inline constexpr const char* kPaperModel = "model/salamander";

/// A model's identity: the hash of its values and how it differs from the paper's model
/// (config/model/salamander.yaml in the project's own config folders, never
/// SALAMANDER_CONFIG_PATH's, so a user's file of that name cannot pose as the paper's).
struct ModelIdentity {
  std::string hash;                  ///< ModelHash
  bool compared = false;             ///< false: the paper's model is not installed here
  std::vector<std::string> changes;  ///< ModelDifferences' value names (ModelText's); empty: the paper's
};

/// What a host is given, as written by the user.
struct TrialSpec {
  std::string config;                     ///< trial name or path (FindConfigFile)
  std::string model = kPaperModel;        ///< model name or path
  std::string controller;                 ///< replaces the config's controller section ("": keep)
  std::vector<std::string> sets;          ///< "a.b=value" overrides, applied in order
  std::vector<std::string> model_sets;    ///< "a.b=value" overrides of the model (--model-set), in order
  std::string duration_s;                 ///< as given ("": the config's); checked like the file key
  std::string seed;                       ///< as given ("": the config's); an unsigned 64-bit integer
};

struct ResolvedTrial {
  TrialConfig config;
  std::string config_path;
  ModelParams model;
  std::string model_path;
  /// The model against the paper's (PaperModelIdentity).
  ModelIdentity model_identity;
  /// Sentences a host should show (a file of a config's name in the current directory that is
  /// not used, FindConfigFile).
  std::vector<std::string> notes;
};

/// Finds and loads the trial and the model. The controller replacement (its parameters at
/// their defaults unless a set gives them), then the sets in order, then duration and seed are
/// applied to the document and checked by the loader like the file's own keys.
/// @throws ConfigError (file:line, or the argument), std::runtime_error for a config not found.
ResolvedTrial ResolveTrial(const TrialSpec& spec);

/// `model` against the paper's model. Never throws for a missing paper model (compared false).
ModelIdentity PaperModelIdentity(const ModelParams& model);
/// "the paper's model (hash H)", "a variant of the paper's model: N values changed (k1, k2,
/// ...), hash H", or "model hash H (the paper's model is not installed here: not compared)":
/// results of a variant are never labelled as the paper's.
std::string ModelLabel(const ModelIdentity& id);
/// A summary JSON object with the model's identity appended: "model" (the hash) and
/// "model_variant" (the number of values that differ from the paper's model; 0 for it; null
/// when it could not be compared).
std::string WithModelKeys(std::string json, const ModelIdentity& id);

/// What a controller is told for this trial: the model's muscle and joint names, the control
/// step and the seed of `config`.
ControllerSetup ControllerSetupFor(const TrialConfig& config);

/// The trial's plugin (controller.plugin, resolved as ResolveTrialPlugin does), created with
/// its section of the config. `note` receives the shadowing note, if any.
/// @throws PluginError, ConfigError.
std::unique_ptr<PluginController> LoadTrialPlugin(const TrialConfig& config, PluginNote* note = nullptr);

/// A controller given as a function (a callback): for hosts and tests that need no class.
class FunctionController : public Controller {
 public:
  using StepFunction = std::function<void(const Sensors&, std::vector<double>&)>;
  /// `gait_period_s` is what Gait() declares (0: none).
  FunctionController(std::string name, StepFunction step, double gait_period_s = 0)
      : name_(std::move(name)), step_(std::move(step)), period_s_(gait_period_s) {}
  void Step(const Sensors& sensors, std::vector<double>& activations) override { step_(sensors, activations); }
  ControllerGait Gait() const override {
    ControllerGait g;
    g.period_s = period_s_;
    return g;
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  StepFunction step_;
  double period_s_;
};


}  // namespace salamander
