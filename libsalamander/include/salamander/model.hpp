#pragma once
/// @file model.hpp  The model's parameters (Table 1, Table 2, contact, water), in SI units.
#include <array>
#include <string>
#include <vector>

#include "salamander/config.hpp"

namespace salamander {

/// One axial segment: an elliptic cylinder along the body axis, uniform density.
struct SegmentParams {
  std::string name;
  double mass_kg = 0;
  double length_m = 0;
  double height_m = 0;  ///< dorsal-ventral extent
  double width_m = 0;   ///< left-right extent
};

/// A cylinder of a leg.
struct LimbPartParams {
  double mass_kg = 0;
  double length_m = 0;
  double diameter_m = 0;
};

struct LegPairParams {
  std::string segment;  ///< axial segment the pair attaches to
  LimbPartParams thigh, shank;
};

/// Eq. 1 parameters of an antagonist pair, SI: alpha, beta, gamma in N m (per rad for
/// beta, gamma), delta in N m s/rad.
struct MuscleParams {
  double alpha = 0, beta = 0, gamma = 0, delta = 0;
};

/// Every field but `source` and `yaml` is part of a snapshot's identity and of ModelHash
/// (ModelText in src/core/model.cpp; a new field goes there too, SnapshotIntegrity tests check).
struct ModelParams {
  std::string source;  ///< file the model was loaded from
  /// The loaded document, resolved (ConfigNode::Dump), as LoadModel read it: a log's manifest
  /// carries it so that the log can be analysed without the config folder. Values changed in
  /// code afterwards are not in it (MakeTrialManifest then leaves the manifest's copy empty).
  std::string yaml;
  std::vector<SegmentParams> segments;  ///< head .. tail0 (15)
  double tail_pitch_rest_rad = 0, tail_pitch_min_rad = 0, tail_pitch_max_rad = 0;
  double tail_pitch_stiffness = 0;  ///< N m/rad
  double tail_pitch_damping = 0;    ///< N m s/rad
  LegPairParams fore, hind;
  double attach_angle_rad = 0;      ///< below the lateral axis on the cross-section ellipse
  double thigh_elevation_rad = 0;
  double knee_rest_rad = 0;
  double protraction_range_rad = 0;
  double abduction_min_rad = 0, abduction_max_rad = 0;
  double knee_min_rad = 0, knee_max_rad = 0;
  double stop_stiffness = 0;  ///< N m/rad
  double stop_damping = 0;    ///< N m s/rad
  MuscleParams protractor_retractor, abductor_adductor, extensor_flexor, trunk;
  bool neck_uses_trunk_row = true;
  std::vector<MuscleParams> tail;  ///< tail7 .. tail0
  double extra_damping = 0;        ///< N m s/rad added to every muscle pair (default 0)
  // Ground contact.
  double contact_stiffness = 0;    ///< N/m^1.5
  double contact_dissipation = 0;  ///< s/m
  double foot_friction = 0, tail_friction = 0;
  double body_friction = 0;        ///< head, neck and trunk on the ground (DESIGN 16)
  double transition_velocity = 0;  ///< m/s (regularised friction)
  /// Tangential contact model: "regularised" (viscous below transition_velocity) or "elastic"
  /// (a spring-damper to a ground anchor that slides when the force reaches mu F_n).
  std::string friction_model = "regularised";
  double friction_stiffness = 0;  ///< N/m (elastic)
  double friction_damping = 0;    ///< N s/m (elastic)
  double foot_down_threshold_bw = 0;  ///< share of body weight
  // Water.
  double water_density = 0;  ///< kg/m^3
  double drag_across = 0, drag_along = 0;
  /// Body density / water density: buoyancy = weight / relative_density, at each segment's
  /// centre of volume (1.0: neutral, buoyancy cancels gravity segment by segment).
  double relative_density = 1.0;
  /// The trunk segments' centre of buoyancy sits this far above their centre of mass along
  /// their dorsal axis (the lungs), m; 0: none.
  double lung_offset = 0;

  double total_mass_kg() const;     ///< sum over segments and legs (from the parameters)
};

/// Loads and validates a model file (every key required, units in key names).
/// @throws ConfigError naming file, line and key.
ModelParams LoadModel(const ConfigNode& root);
/// Every numeric key of the model file with its unit and range (list elements as
/// "body.segments[].mass_g"): the one declaration LoadModel checks every read against.
const std::vector<NumericKey>& ModelNumericKeys();
ModelParams LoadModelFile(const std::string& path);

/// The model's values as canonical text, one "key value" line each (numbers as %.17g, which
/// reads back to the same double): everything of ModelParams but `source` and `yaml`.
std::string ModelText(const ModelParams& model);
/// HashText(ModelText(model)): the identity of a model variant, whatever file it came from.
std::string ModelHash(const ModelParams& model);
/// The ModelText keys whose values differ between `model` and `base` (in ModelText's order;
/// a different segment count is the one key "segments"): what makes `model` a variant of `base`.
std::vector<std::string> ModelDifferences(const ModelParams& model, const ModelParams& base);

/// Joint and muscle naming (DESIGN 4-5). Joint angles: axial positive = bends left;
/// protraction positive = limb forward; abduction positive = foot up; knee/elbow = the angle
/// between thigh and shank (rad, pi = straight); tail_pitch positive = tail slants down.
std::vector<std::string> AxialJointNames();   ///< neck, trunk4..trunk0, tail7..tail0
std::vector<std::string> JointNames();        ///< 27: axial, tail_pitch, then limbs
std::vector<std::string> MuscleNames();       ///< 52
std::vector<std::string> SegmentNames();      ///< 15 axial + lf_thigh, lf_shank, ... (23)

}  // namespace salamander
