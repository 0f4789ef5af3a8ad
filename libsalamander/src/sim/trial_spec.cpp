#include "salamander/trial_spec.hpp"

#include <sstream>

#include "body/body_plan.hpp"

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

TrialRecord MakeTrialRecord(const ResolvedTrial& t, const std::string& controller_name,
                            const std::string& controller_path, const std::string& controller_version) {
  TrialRecord rec;
  rec.config_text = t.config.root.Dump();
  rec.config_hash = HashText(rec.config_text);
  rec.controller_name = controller_name;
  rec.controller_path = controller_path;
  rec.controller_version = controller_version;
  rec.library_version = LibraryVersion();
  std::ostringstream ms;
  ms << "model " << t.model_path << ": 15 segments, 27 joints, 52 muscles, total mass " << t.model.total_mass_kg()
     << " kg";
  rec.model_summary = ms.str();
  rec.seed = static_cast<int64_t>(t.config.sim.seed);
  rec.foot_down_threshold_N = t.model.foot_down_threshold_bw * t.model.total_mass_kg() * body::kGravity;
  rec.control_step_s = t.config.sim.control_step_s;
  rec.telemetry_period_s = t.config.telemetry_period_s;
  rec.segment_names = SegmentNames();
  rec.joint_names = JointNames();
  rec.muscle_names = MuscleNames();
  return rec;
}

}  // namespace salamander
