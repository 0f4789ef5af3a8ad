#include "salamander/trial_spec.hpp"


namespace salamander {

ResolvedTrial ResolveTrial(const TrialSpec& spec) {
  ResolvedTrial t;
  std::string note;
  t.config_path = FindConfigFile(spec.config, &note);
  if (!note.empty()) t.notes.push_back("--config " + note);
  ConfigNode root = ConfigNode::LoadFile(t.config_path);
  if (!spec.controller.empty()) root.Set("controller", "{plugin: '" + spec.controller + "'}", "--controller");
  ApplySetArguments(root, spec.sets);
  if (!spec.duration_s.empty())
    root.Set("trial.duration_s", spec.duration_s, "--duration '" + spec.duration_s + "'");
  if (!spec.seed.empty()) root.Set("trial.seed", spec.seed, "--seed '" + spec.seed + "'");
  t.config = LoadTrialConfigNode(root);
  note.clear();
  t.model_path = FindConfigFile(spec.model, &note);
  if (!note.empty()) t.notes.push_back("--model " + note);
  t.model = LoadModelFile(t.model_path);
  return t;
}

ControllerSetup ControllerSetupFor(const TrialConfig& config) {
  ControllerSetup setup;
  setup.muscle_names = MuscleNames();
  setup.joint_names = JointNames();
  setup.control_step_s = config.sim.control_step_s;
  setup.seed = config.sim.seed;
  return setup;
}

std::unique_ptr<PluginController> LoadTrialPlugin(const TrialConfig& config, PluginNote* note) {
  return std::make_unique<PluginController>(ResolveTrialPlugin(config, note),
                                            config.has_controller_section ? &config.controller_section : nullptr,
                                            ControllerSetupFor(config));
}


}  // namespace salamander
