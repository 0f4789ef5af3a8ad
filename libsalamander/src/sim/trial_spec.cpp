#include "salamander/trial_spec.hpp"

#include "core/paths.hpp"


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
  t.model_identity = PaperModelIdentity(t.model);
  return t;
}

ModelIdentity PaperModelIdentity(const ModelParams& model) {
  ModelIdentity id;
  id.hash = ModelHash(model);
  for (const std::string& d : ProjectConfigDirs()) {
    const std::string path = d + "/" + kPaperModel + ".yaml";
    if (!internal::IsFile(path)) continue;
    try {
      id.changes = ModelDifferences(model, LoadModelFile(path));
      id.compared = true;
    } catch (const std::exception&) {
      continue;  // an unreadable copy: the next folder's, else not compared
    }
    break;
  }
  return id;
}

std::string ModelLabel(const ModelIdentity& id) {
  const std::string& hash = id.hash;
  const std::vector<std::string>& changes = id.changes;
  if (!id.compared) return "model hash " + hash + " (the paper's model is not installed here: not compared)";
  if (changes.empty()) return "the paper's model (hash " + hash + ")";
  std::string keys;
  for (size_t i = 0; i < changes.size() && i < 5; ++i) keys += (i ? ", " : "") + changes[i];
  if (changes.size() > 5) keys += ", ...";
  return "a variant of the paper's model: " + std::to_string(changes.size()) + " value" +
         (changes.size() == 1 ? "" : "s") + " changed (" + keys + "), hash " + hash;
}

std::string WithModelKeys(std::string json, const ModelIdentity& id) {
  const size_t close = json.rfind('}');
  if (close == std::string::npos) return json;
  size_t end = close;
  while (end > 0 && (json[end - 1] == '\n' || json[end - 1] == ' ')) --end;
  return json.substr(0, end) + ",\n  \"model\": \"" + id.hash + "\",\n  \"model_variant\": " +
         (id.compared ? std::to_string(id.changes.size()) : std::string("null")) + "\n" + json.substr(close);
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
