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
  ConfigNode model_root = ConfigNode::LoadFile(t.model_path);
  ApplySetArguments(model_root, spec.model_sets, "--model-set");
  t.model = LoadModel(model_root);
  t.model_changes = PaperModelDifferences(t.model);
  return t;
}

std::vector<std::string> PaperModelDifferences(const ModelParams& model) {
  return ModelDifferences(model, LoadModelFile(FindConfigFile(kPaperModel)));
}

std::string ModelLabel(const ModelParams& model, const std::vector<std::string>& changes) {
  const std::string hash = ModelHash(model);
  if (changes.empty()) return "the paper's model (hash " + hash + ")";
  std::string keys;
  for (size_t i = 0; i < changes.size() && i < 5; ++i) keys += (i ? ", " : "") + changes[i];
  if (changes.size() > 5) keys += ", ...";
  return "a variant of the paper's model: " + std::to_string(changes.size()) + " value" +
         (changes.size() == 1 ? "" : "s") + " changed (" + keys + "), hash " + hash;
}

std::string WithModelKeys(std::string json, const ModelParams& model, const std::vector<std::string>& changes) {
  const size_t close = json.rfind('}');
  if (close == std::string::npos) return json;
  size_t end = close;
  while (end > 0 && (json[end - 1] == '\n' || json[end - 1] == ' ')) --end;
  return json.substr(0, end) + ",\n  \"model\": \"" + ModelHash(model) + "\",\n  \"model_variant\": " +
         std::to_string(changes.size()) + "\n" + json.substr(close);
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
