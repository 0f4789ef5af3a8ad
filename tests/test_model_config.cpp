// Bad model files: variants of config/model/salamander.yaml made by string replacement, each
// rejected by LoadModelFile with a ConfigError "FILE:LINE: message" that names the file, the
// key and the line where the bad text was put. And the real model loads, in SI units.
#include "salamander/config.hpp"
#include "salamander/model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using salamander::ConfigError;
using salamander::LoadModelFile;
using salamander::ModelParams;

const std::string kModelPath = SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Replaces the one occurrence of `from` (the test fails if it is not exactly one).
std::string ReplaceOnce(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the model file";
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' occurs twice";
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// 1-based line of the first occurrence of `marker` in `text`.
int LineOf(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << "marker '" << marker << "' missing";
  if (at == std::string::npos) return -1;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

class BadModel : public ::testing::Test {
 protected:
  void SetUp() override {
    text_ = ReadText(kModelPath);
    dir_ = std::filesystem::temp_directory_path() /
           ("salamander_test_model_config_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  // Writes `variant` to a temporary file and expects LoadModelFile to reject it at `line`,
  // with what() = "FILE:LINE: ..." containing every one of `parts`.
  void ExpectRejected(const std::string& name, const std::string& variant, int line,
                      const std::vector<std::string>& parts) {
    const std::string path = (dir_ / (name + ".yaml")).string();
    {
      std::ofstream out(path);
      out << variant;
    }
    try {
      LoadModelFile(path);
      ADD_FAILURE() << name << ": the bad model loaded without error";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      const std::string prefix = path + ":" + std::to_string(line) + ": ";
      EXPECT_EQ(what.rfind(prefix, 0), 0u) << name << ": expected prefix '" << prefix
                                           << "', got: " << what;
      EXPECT_EQ(e.file(), path) << name;
      EXPECT_EQ(e.line(), line) << name << ": " << what;
      for (const auto& p : parts)
        EXPECT_NE(what.find(p), std::string::npos) << name << ": '" << p << "' not in: " << what;
      std::cout << "[" << name << "] " << what.substr(path.size()) << "\n";
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": expected ConfigError, got " << e.what();
    }
  }
  std::string text_;
  std::filesystem::path dir_;
};

TEST(ModelConfig, RealModelLoads) {
  ModelParams p;
  ASSERT_NO_THROW(p = LoadModelFile(kModelPath));
  EXPECT_EQ(p.source, kModelPath);
  ASSERT_EQ(p.segments.size(), 15u);
  EXPECT_EQ(p.segments[0].name, "head");
  EXPECT_EQ(p.segments[14].name, "tail0");
  EXPECT_NEAR(p.total_mass_kg(), 38.14e-3, 1e-12);
  // Units converted once at load: N mm -> N m, N mm ms -> N m s, mm -> m, deg -> rad.
  EXPECT_DOUBLE_EQ(p.trunk.alpha, 75e-3);
  EXPECT_DOUBLE_EQ(p.trunk.beta, 15e-3);
  EXPECT_DOUBLE_EQ(p.trunk.gamma, 4.4e-3);
  EXPECT_DOUBLE_EQ(p.trunk.delta, 0.3e-6);
  EXPECT_DOUBLE_EQ(p.extensor_flexor.delta, 2.0e-6);
  ASSERT_EQ(p.tail.size(), 8u);
  EXPECT_DOUBLE_EQ(p.tail[0].alpha, 6.5e-3);
  EXPECT_DOUBLE_EQ(p.tail[7].delta, 0.036e-6);
  EXPECT_DOUBLE_EQ(p.segments[4].length_m, 15e-3);
  EXPECT_DOUBLE_EQ(p.fore.thigh.diameter_m, 3.5e-3);
  EXPECT_NEAR(p.knee_max_rad, 125.0 * M_PI / 180, 1e-15);
  EXPECT_NEAR(p.protraction_range_rad, 55.0 * M_PI / 180, 1e-15);
  EXPECT_DOUBLE_EQ(p.stop_stiffness, 3.0);
  EXPECT_DOUBLE_EQ(p.stop_damping, 20e-6);
  EXPECT_DOUBLE_EQ(p.transition_velocity, 0.01);
  EXPECT_DOUBLE_EQ(p.drag_across, 1.0);
  EXPECT_DOUBLE_EQ(p.relative_density, 1.0);
  EXPECT_DOUBLE_EQ(p.lung_offset, 0.0);
  EXPECT_DOUBLE_EQ(p.body_friction, 0.2);
}

TEST_F(BadModel, UnknownKey) {
  const std::string v = ReplaceOnce(text_, "height_mm: 11.0, width_mm: 11.0}",
                                      "height_mm: 11.0, width_mm: 11.0, colour_mm: 3}");
  ExpectRejected("unknown_flow", v, LineOf(v, "colour_mm"),
                 {"unknown key 'body.segments[0].colour_mm'", "known keys: name, mass_g"});
  const std::string w =
      ReplaceOnce(text_, "  tail_friction: 0.2\n", "  tail_friction: 0.2\n  slip_mode: soft\n");
  ExpectRejected("unknown_block", w, LineOf(w, "slip_mode"),
                 {"unknown key 'ground.slip_mode'", "known keys:", "transition_velocity_m_s"});
  const std::string top = text_ + "extras:\n  colour: green\n";
  ExpectRejected("unknown_top", top, LineOf(top, "extras:"),
                 {"unknown key 'extras' at the top level"});
}

TEST_F(BadModel, FrictionModel) {
  const std::string v =
      ReplaceOnce(text_, "  friction_model: regularised\n", "  friction_model: sticky\n");
  ExpectRejected("friction_model_value", v, LineOf(v, "friction_model"),
                 {"ground.friction_model", "'sticky'", "expected 'regularised' or 'elastic'"});
  // The elastic model needs its spring and damper (model files have no defaults).
  const std::string w =
      ReplaceOnce(text_, "  friction_model: regularised\n",
                  "  friction_model: elastic\n  friction_damping_N_s_m: 0.3\n");
  ExpectRejected("friction_elastic_missing", w, LineOf(w, "ground:"),
                 {"missing key 'ground.friction_stiffness_N_m'"});
}

TEST_F(BadModel, ElasticFrictionKeysAreRead) {
  const std::string v = ReplaceOnce(
      text_, "  friction_model: regularised\n",
      "  friction_model: elastic\n  friction_stiffness_N_m: 300\n  friction_damping_N_s_m: 0.3\n");
  const std::string path = (dir_ / "elastic.yaml").string();
  {
    std::ofstream out(path);
    out << v;
  }
  const ModelParams p = LoadModelFile(path);
  EXPECT_EQ(p.friction_model, "elastic");
  EXPECT_DOUBLE_EQ(p.friction_stiffness, 300);
  EXPECT_DOUBLE_EQ(p.friction_damping, 0.3);
  EXPECT_EQ(LoadModelFile(kModelPath).friction_model, "regularised");
  // Like every model key, friction_model has no default.
  const std::string w = ReplaceOnce(text_, "  friction_model: regularised\n", "");
  ExpectRejected("friction_model_missing", w, LineOf(w, "ground:"), {"missing key 'ground.friction_model'"});
}

TEST_F(BadModel, MissingKey) {
  // A flow map: the error is on the segment's line.
  const std::string v = ReplaceOnce(text_, ", width_mm: 21.5}", "}");
  ExpectRejected("missing_flow", v, LineOf(v, "{name: neck,"),
                 {"missing key 'body.segments[1].width_mm'"});
  // A block map: the error is on the map's key line.
  const std::string w = ReplaceOnce(text_, "    max_deg: 10.0\n", "");
  ExpectRejected("missing_block", w, LineOf(w, "tail_pitch:"),
                 {"missing key 'body.tail_pitch.max_deg'"});
}

TEST_F(BadModel, WrongType) {
  const std::string v = ReplaceOnce(text_, "mass_g: 5.53", "mass_g: heavy");
  ExpectRejected("wrong_type", v, LineOf(v, "heavy"),
                 {"key 'body.segments[4].mass_g'", "expected a number", "'heavy'"});
  const std::string w = ReplaceOnce(text_, "neck_uses_trunk_row: true", "neck_uses_trunk_row: maybe");
  ExpectRejected("wrong_bool", w, LineOf(w, "maybe"),
                 {"key 'muscles.neck_uses_trunk_row'", "expected true or false"});
}

// A model file of 0.1 with the replaced buoyancy switch: the error says what replaced it.
TEST_F(BadModel, ReplacedBuoyancyKey) {
  const std::string v = ReplaceOnce(text_, "  relative_density: 1.0\n", "  neutrally_buoyant: true\n");
  ExpectRejected("old_buoyancy", v, LineOf(v, "neutrally_buoyant"),
                 {"key 'water.neutrally_buoyant' was replaced", "'water.relative_density'",
                  "1.0 is the old neutral model"});
  const std::string w = ReplaceOnce(text_, "relative_density: 1.0", "relative_density: 0");
  ExpectRejected("zero_density", w, LineOf(w, "relative_density: 0"), {"key 'water.relative_density'", "0"});
}

TEST_F(BadModel, NegativeMass) {
  const std::string v = ReplaceOnce(text_, "mass_g: 5.07", "mass_g: -5.07");
  ExpectRejected("negative_mass", v, LineOf(v, "-5.07"),
                 {"key 'body.segments[3].mass_g'", "positive", "-5.07"});
  const std::string w = ReplaceOnce(text_, "thigh: {mass_g: 0.55", "thigh: {mass_g: -0.55");
  ExpectRejected("negative_leg_mass", w, LineOf(w, "-0.55"), {"key 'legs.hind.thigh.mass_g'", "positive"});
}

TEST_F(BadModel, NegativeLength) {
  const std::string v = ReplaceOnce(text_, "mass_g: 2.00, length_mm: 11.0", "mass_g: 2.00, length_mm: -11.0");
  ExpectRejected("negative_length", v, LineOf(v, "-11.0"),
                 {"key 'body.segments[0].length_mm'", "positive", "-11.0"});
  const std::string w = ReplaceOnce(text_, "shank: {mass_g: 0.60, length_mm: 12.0",
                                    "shank: {mass_g: 0.60, length_mm: 0");
  ExpectRejected("zero_leg_length", w, LineOf(w, "shank: {mass_g: 0.60"),
                 {"key 'legs.fore.shank.length_mm'", "positive"});
}

TEST_F(BadModel, RangeMinAboveMax) {
  const std::string v = ReplaceOnce(text_, "min_deg: 5.0", "min_deg: 12.0");
  ExpectRejected("tail_pitch_range", v, LineOf(v, "min_deg: 12.0"),
                 {"body.tail_pitch", "min_deg (12.0) is greater than max_deg (10.0)"});
  const std::string w = ReplaceOnce(text_, "knee_min_deg: 80.0", "knee_min_deg: 130.0");
  ExpectRejected("knee_range", w, LineOf(w, "knee_min_deg: 130.0"),
                 {"legs.range", "knee_min_deg (130.0) is greater than knee_max_deg (125.0)"});
}

TEST_F(BadModel, AnchorAndAlias) {
  std::string v = ReplaceOnce(text_, "  trunk:                {alpha_Nmm",
                              "  trunk:                &row {alpha_Nmm");
  ExpectRejected("anchor", v, LineOf(v, "&row"), {"key 'muscles.trunk'", "anchors"});
  // An alias alone (its anchor missing) is a YAML error at the alias.
  const std::string w = ReplaceOnce(text_, "neck_uses_trunk_row: true", "neck_uses_trunk_row: *row");
  ExpectRejected("alias", w, LineOf(w, "*row"), {"YAML", "anchor"});
}

TEST_F(BadModel, NonFinite) {
  const std::string v = ReplaceOnce(text_, "gamma_Nmm: 4.4,", "gamma_Nmm: .nan,");
  ExpectRejected("nan", v, LineOf(v, ".nan"), {"key 'muscles.trunk.gamma_Nmm'", "non-finite", ".nan"});
  const std::string w = ReplaceOnce(text_, "stiffness_Nmm_rad: 3000.0", "stiffness_Nmm_rad: .inf");
  ExpectRejected("inf", w, LineOf(w, ".inf"), {"key 'joint_stops.stiffness_Nmm_rad'", "non-finite"});
}

TEST_F(BadModel, DuplicateKey) {
  const std::string v =
      ReplaceOnce(text_, "{name: trunk1, mass_g: 5.45,", "{name: trunk1, mass_g: 5.45, mass_g: 5.45,");
  ExpectRejected("duplicate_flow", v, LineOf(v, "{name: trunk1,"),
                 {"duplicate key 'body.segments[5].mass_g'"});
  const std::string w =
      ReplaceOnce(text_, "  foot_friction: 1.0\n", "  foot_friction: 1.0\n  foot_friction: 0.5\n");
  ExpectRejected("duplicate_block", w, LineOf(w, "foot_friction: 0.5"),
                 {"duplicate key 'ground.foot_friction'"});
}

}  // namespace
