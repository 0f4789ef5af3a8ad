// The trial files of the prescribed and tonic plugins (config/trials/*.yaml): structure, the
// parameters they set (declared, typed, in range) and the activations they produce.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "prescribed/controller.hpp"
#include "prescribed/param_store.hpp"
#include "tonic/tonic.hpp"

namespace sp = salamander::prescribed;
namespace fs = std::filesystem;

namespace {

const std::string kTrialDir = std::string(SALAMANDER_SOURCE_DIR) + "/config/trials/";

struct Expect {
  const char* file;
  const char* environment;
  double duration_s;
  const char* plugin;
  const char* gait;      // nullptr for tonic
  const char* strategy;  // turn_strategy
};

const Expect kTrials[] = {
    {"standing", "ground", 5.0, "tonic", nullptr, nullptr},
    {"walking", "ground", 10.0, "prescribed", "walking", "none"},
    {"trotting", "ground", 10.0, "prescribed", "trotting", "none"},
    {"swimming", "water", 10.0, "prescribed", "swimming", "none"},
    {"walking-turn-bend", "ground", 5.0, "prescribed", "walking", "bend"},
    {"walking-turn-sidestep", "ground", 5.0, "prescribed", "walking", "sidestep"},
    {"walking-turn-both", "ground", 5.0, "prescribed", "walking", "both"},
    {"trotting-turn-bend", "ground", 5.0, "prescribed", "trotting", "bend"},
    {"trotting-turn-sidestep", "ground", 5.0, "prescribed", "trotting", "sidestep"},
    {"trotting-turn-both", "ground", 5.0, "prescribed", "trotting", "both"},
    {"swimming-turn", "water", 0.0, "prescribed", "swimming", "bend"},
};

std::vector<std::string> MuscleNames() {
  std::vector<std::string> m;
  for (const char* j : sp::kAxialJoints) {
    m.push_back(std::string(j) + "_left");
    m.push_back(std::string(j) + "_right");
  }
  for (const char* l : sp::kLimbs)
    for (const char* k : sp::kLimbMuscles) m.push_back(std::string(l) + "_" + k);
  return m;
}

std::string Text(const YAML::Node& n) {
  if (n.IsSequence()) {
    std::string s = "[";
    for (size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + n[i].as<std::string>();
    return s + "]";
  }
  return n.as<std::string>();
}

// Fills a store from the controller.<plugin> block the way the host validates it.
std::unique_ptr<sp::ParamStore> Params(const YAML::Node& block, const std::string& plugin) {
  auto store = plugin == "prescribed" ? std::make_unique<sp::ParamStore>(sp::kPrescribedParams)
                                      : std::make_unique<sp::ParamStore>(salamander::tonic::kTonicParams);
  if (!block) return store;
  EXPECT_TRUE(block.IsMap());
  for (const auto& kv : block) {
    const std::string key = kv.first.as<std::string>();
    EXPECT_TRUE(store->Has(key)) << "undeclared parameter " << plugin << "." << key;
    if (!store->Has(key)) continue;
    const auto type = store->DeclOf(key).type;
    if (type == SALAMANDER_PARAM_LIST) {
      EXPECT_TRUE(kv.second.IsSequence()) << key;
    } else {
      EXPECT_TRUE(kv.second.IsScalar()) << key;
    }
    EXPECT_NO_THROW(store->SetFromText(key, Text(kv.second))) << key;
  }
  return store;
}

void CheckTopLevel(const YAML::Node& root, const std::string& file) {
  ASSERT_TRUE(root.IsMap()) << file;
  const std::set<std::string> allowed = {"trial", "controller", "telemetry", "simulation"};
  for (const auto& kv : root)
    EXPECT_TRUE(allowed.count(kv.first.as<std::string>()))
        << file << ": top-level key '" << kv.first.as<std::string>()
        << "' (only trial, controller, telemetry, simulation; never model values)";
}

}  // namespace

TEST(PrescribedTrials, EachFileHasTheExpectedStructureAndValidParams) {
  for (const Expect& e : kTrials) {
    SCOPED_TRACE(e.file);
    const std::string path = kTrialDir + e.file + ".yaml";
    ASSERT_TRUE(fs::exists(path)) << path;
    YAML::Node root = YAML::LoadFile(path);
    CheckTopLevel(root, path);
    const YAML::Node trial = root["trial"];
    ASSERT_TRUE(trial && trial.IsMap());
    EXPECT_EQ(trial["environment"].as<std::string>(), e.environment);
    const double duration = trial["duration_s"].as<double>();
    if (e.duration_s > 0) {
      EXPECT_DOUBLE_EQ(duration, e.duration_s);
    }
    EXPECT_GT(duration, 0.0);
    EXPECT_TRUE(trial["seed"]);
    const YAML::Node ctl = root["controller"];
    ASSERT_TRUE(ctl && ctl.IsMap());
    ASSERT_EQ(ctl["plugin"].as<std::string>(), e.plugin);
    for (const auto& kv : ctl) {
      const std::string k = kv.first.as<std::string>();
      EXPECT_TRUE(k == "plugin" || k == e.plugin) << "controller." << k;
    }
    auto store = Params(ctl[e.plugin], e.plugin);
    salamander::ControllerSetup setup;
    setup.muscle_names = MuscleNames();
    std::unique_ptr<salamander::Controller> c;
    if (std::string(e.plugin) == "prescribed") {
      auto* p = new sp::PrescribedController(setup, store->Params());
      c.reset(p);
      const sp::PrescribedConfig& cfg = p->config();
      EXPECT_EQ(sp::GaitName(cfg.gait), std::string(e.gait));
      const sp::TurnStrategy want = sp::ParseTurnStrategy(e.strategy);
      EXPECT_EQ(cfg.turn_strategy, want);
      if (want != sp::TurnStrategy::kNone) {
        EXPECT_EQ(cfg.turn_direction, 1) << "turning trials turn left";
        ASSERT_TRUE(trial["stimulation_end_s"]) << "turning trials need stimulation_end_s";
        EXPECT_NEAR(trial["stimulation_end_s"].as<double>(), cfg.turn_start_s + cfg.turn_duration_s,
                    1e-12);
        EXPECT_LE(cfg.turn_start_s + cfg.turn_duration_s, duration);
        if (std::string(e.environment) == "ground") {
          EXPECT_DOUBLE_EQ(cfg.turn_start_s, 1.0);
          EXPECT_DOUBLE_EQ(cfg.turn_duration_s, 3.0);
        }
      } else {
        EXPECT_FALSE(trial["stimulation_end_s"]) << "only turning trials set stimulation_end_s";
      }
    } else {
      c = std::make_unique<salamander::tonic::TonicController>(setup, store->Params());
    }
    salamander::Sensors s;
    std::vector<double> a;
    for (double t = 0; t < duration; t += 0.002) {
      s.time_s = t;
      c->Step(s, a);
      ASSERT_EQ(a.size(), 52u);
      for (double x : a) {
        ASSERT_TRUE(std::isfinite(x));
        ASSERT_GE(x, 0.0);
        ASSERT_LE(x, 1.0);
      }
    }
  }
}

TEST(PrescribedTrials, EveryTrialUsingThesePluginsIsValid) {
  // Any other file in config/trials/ that names prescribed or tonic is held to the same rules.
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kTrialDir)) {
    if (entry.path().extension() != ".yaml") continue;
    YAML::Node root = YAML::LoadFile(entry.path().string());
    if (!root["controller"] || !root["controller"]["plugin"]) continue;
    const std::string plugin = root["controller"]["plugin"].as<std::string>();
    if (plugin != "prescribed" && plugin != "tonic") continue;
    SCOPED_TRACE(entry.path().string());
    CheckTopLevel(root, entry.path().string());
    auto store = Params(root["controller"][plugin], plugin);
    ++n;
  }
  EXPECT_GE(n, 11);
}
