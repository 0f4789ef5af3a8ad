#include "salamander/trial_spec.hpp"


namespace salamander {

ResolvedTrial ResolveTrial(const TrialSpec& spec) {
  ResolvedTrial t;
  t.config_path = FindConfigFile(spec.config);
  ConfigNode root = ConfigNode::LoadFile(t.config_path);
  if (!spec.controller.empty()) root.Set("controller", "{plugin: '" + spec.controller + "'}", "--controller");
  ApplySetArguments(root, spec.sets);
  if (!spec.duration_s.empty())
    root.Set("trial.duration_s", spec.duration_s, "--duration '" + spec.duration_s + "'");
  if (!spec.seed.empty()) root.Set("trial.seed", spec.seed, "--seed '" + spec.seed + "'");
  t.config = LoadTrialConfigNode(root);
  t.model_path = FindConfigFile(spec.model);
  t.model = LoadModelFile(t.model_path);
  return t;
}


}  // namespace salamander
