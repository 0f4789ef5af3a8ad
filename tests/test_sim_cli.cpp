// salamander-sim as a user runs it (the built binary, through popen): flags and exit codes,
// config validation (a trial file may set only trial settings and controller parameters,
// DESIGN 10b), --print-config, --summary-json and its stable keys, determinism, and
// snapshot/resume against the uninterrupted run. Simulated time in total: about 2.5 s.
#include <gtest/gtest.h>

#include "sim_runner.hpp"
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/sample.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"

#ifndef SALAMANDER_SIM_EXE
#error "SALAMANDER_SIM_EXE must name the built salamander-sim"
#endif

namespace {

using namespace salamander;

const bool kEnvCleared = [] {
  unsetenv("SALAMANDER_PLUGIN_PATH");
  unsetenv("SALAMANDER_CONFIG_PATH");
  return true;
}();

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle)                                                  \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle)        \
                                              << "\nin\n  " << (haystack)

using salamander::testing_util::Quote;
using salamander::testing_util::RunCommand;
using salamander::testing_util::RunResult;
using salamander::testing_util::Sim;
using salamander::testing_util::WorkFile;

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// --- a small JSON reader (objects, arrays, strings, numbers, booleans, null) --------------------

struct Json {
  enum Type { kNull, kBool, kNumber, kString, kObject, kArray } type = kNull;
  bool b = false;
  double num = 0;
  std::string str;
  std::map<std::string, Json> obj;
  std::vector<Json> arr;
  const Json& operator[](const std::string& k) const {
    static const Json missing;
    auto it = obj.find(k);
    return it == obj.end() ? missing : it->second;
  }
  bool Has(const std::string& k) const { return obj.count(k) != 0; }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}
  Json Parse() {
    Json j = Value();
    Ws();
    if (i_ != s_.size()) throw std::runtime_error("trailing text in JSON");
    return j;
  }

 private:
  void Ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void Expect(char c) {
    Ws();
    if (i_ >= s_.size() || s_[i_] != c) throw std::runtime_error(std::string("JSON: expected '") + c + "'");
    ++i_;
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (s_[i_] == '\\') ++i_;
      out += s_[i_++];
    }
    Expect('"');
    return out;
  }
  Json Value() {
    Ws();
    Json j;
    if (i_ >= s_.size()) throw std::runtime_error("JSON: unexpected end");
    const char c = s_[i_];
    if (c == '{') {
      j.type = Json::kObject;
      ++i_;
      Ws();
      if (s_[i_] == '}') {
        ++i_;
        return j;
      }
      for (;;) {
        const std::string k = String();
        Expect(':');
        if (j.obj.count(k)) throw std::runtime_error("JSON: duplicate key " + k);
        j.obj[k] = Value();
        Ws();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        Expect('}');
        return j;
      }
    }
    if (c == '[') {
      j.type = Json::kArray;
      ++i_;
      Ws();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return j;
      }
      for (;;) {
        j.arr.push_back(Value());
        Ws();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        Expect(']');
        return j;
      }
    }
    if (c == '"') {
      j.type = Json::kString;
      j.str = String();
      return j;
    }
    for (const char* word : {"true", "false", "null"}) {
      if (s_.compare(i_, std::strlen(word), word) == 0) {
        i_ += std::strlen(word);
        j.type = word[0] == 'n' ? Json::kNull : Json::kBool;
        j.b = word[0] == 't';
        return j;
      }
    }
    size_t used = 0;
    j.type = Json::kNumber;
    j.num = std::stod(s_.substr(i_), &used);
    i_ += used;
    return j;
  }
  const std::string& s_;
  size_t i_ = 0;
};

Json ParseJsonFile(const std::string& path) {
  const std::string text = ReadText(path);
  return JsonParser(text).Parse();
}

// The summary JSON without its real_time_factor line (wall-clock dependent).
std::string WithoutRealTimeFactor(const std::string& json) {
  std::istringstream in(json);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (!Contains(line, "\"real_time_factor\"")) out += line + "\n";
  return out;
}

// --- flags and exit codes ---------------------------------------------------------------------

TEST(SimCli, HelpAndVersionExit0) {
  RunResult r = Sim("--help");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "usage: salamander-sim --config FILE|NAME");
  EXPECT_CONTAINS(r.out, "Exit codes: 0 ok, or fell");
  for (const char* flag : {"--config", "--model", "--controller", "--set", "--duration", "--seed",
                           "--summary-json", "--log", "--snapshot-at", "--snapshot", "--resume",
                           "--print-config", "--list-plugins", "--quiet", "--version"})
    EXPECT_CONTAINS(r.out, flag);
  r = Sim("-h");
  EXPECT_EQ(r.rc, 0) << r.out;
  r = Sim("--version");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_EQ(r.out, std::string("salamander-sim ") + LibraryVersion() + "\n");
}

TEST(SimCli, BadFlagsExit1NamingTheFlag) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--bogus", "unknown option '--bogus'"},
      {"--config standing --durration 1", "unknown option '--durration'"},
      {"--config standing --duration abc", "--duration 'abc': key 'trial.duration_s': expected a number, found 'abc'"},
      {"--config standing --duration -1", "--duration '-1': key 'trial.duration_s': value -1 is out of range; expected a positive number"},
      {"--config standing --seed -3", "--seed '-3': key 'trial.seed': negative value, found '-3'"},
      {"--config standing --realtime 0", "--realtime: expected a positive factor"},
      {"--config", "--config needs a value"},
      {"--duration 1", "--config is required"},
      {"--config standing --snapshot-at 0.3", "--snapshot-at needs --snapshot FILE"},
      {"--config standing --snapshot s.snap", "--snapshot needs --snapshot-at T"},
      {"--config no_such_trial", "config 'no_such_trial' not found"},
  };
  for (const Case& c : cases) {
    const RunResult r = Sim(c.args);
    EXPECT_EQ(r.rc, 1) << c.args << "\n" << r.out;
    EXPECT_CONTAINS(r.out, c.expect);
  }
}

TEST(SimCli, BadConfigKeyExit1NamingTheKey) {
  RunResult r = Sim("--config standing --set trial.bogus=1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'trial.bogus=1': unknown key 'trial.bogus'");
  // Each --set is named by its argument.
  r = Sim("--config standing --set trial.seed=2 --set simulation.acuracy=0.1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'simulation.acuracy=0.1': unknown key 'simulation.acuracy'");
  r = Sim("--config standing --set trial.duration_s=fast");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'trial.duration_s=fast': key 'trial.duration_s': expected a number, found 'fast'");
  r = Sim("--config standing --set controller.tonic.flexor=1.5");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'controller.tonic.flexor=1.5': parameter 'flexor' of controller plugin '");
  EXPECT_CONTAINS(r.out, "out of range");
  r = Sim("--config standing --set controller.tonic.flexr=0.5");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown parameter 'flexr'");
  r = Sim("--config standing --set trial.duration_s");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config error: --set 'trial.duration_s': expected key=value, found 'trial.duration_s'");
  r = Sim("--config standing --duration 0.01 --quiet --set simulation.integrator=euler");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown integrator 'euler'");
}

// --- DESIGN 10b: trial files set only trial settings and controller parameters ------------------

const std::vector<std::string> kTrialTopLevelKeys = {"trial", "simulation", "telemetry", "controller"};

std::string Indent(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) out += "  " + line + "\n";
  return out;
}

TEST(TrialFiles, MayNotOverrideModelValues) {
  // Every top-level section of the model file, copied into a trial file with its own values,
  // is rejected naming the key and its line.
  const std::string model_path = FindConfigFile("model/salamander");
  const ConfigNode model = ConfigNode::LoadFile(model_path);
  ASSERT_TRUE(model.IsMap());
  ASSERT_GT(model.Keys().size(), 0u);
  for (const std::string& key : model.Keys()) {
    SCOPED_TRACE(key);
    const ConfigNode v = model[key];
    const std::string text = "trial: {duration_s: 1}\n" +
                             (v.IsScalar() ? key + ": " + v.Text() + "\n" : key + ":\n" + Indent(v.Dump()));
    try {
      LoadTrialConfigString(text, "model_override.yaml");
      ADD_FAILURE() << "a trial file overriding the model's '" << key << "' was accepted:\n" << text;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), "model_override.yaml");
      EXPECT_EQ(e.line(), 2) << e.what();
      // Issue 20: it says that the key is the model's, and how the model is changed.
      EXPECT_CONTAINS(std::string(e.what()), "key '" + key + "' is a model key");
      EXPECT_CONTAINS(std::string(e.what()), "--model FILE");
    }
  }
  // Model values do not sneak in below the trial sections either.
  for (const std::string& text : {std::string("trial: {foot_friction: 2}\n"),
                                  std::string("simulation: {contact_stiffness: 1e4}\n"),
                                  std::string("telemetry: {water_density: 1000}\n")}) {
    SCOPED_TRACE(text);
    EXPECT_THROW(LoadTrialConfigString(text, "model_override.yaml"), ConfigError);
  }

  // The same through salamander-sim, from a file and from --set.
  const std::string file = WorkFile("model_override.yaml");
  WriteText(file, "trial:\n  duration_s: 0.1\nground: {foot_friction: 2}\n");
  RunResult r = Sim("--config " + Quote(file) + " --quiet");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, file + ":3: key 'ground' is a model key");
  WriteText(file, "trial:\n  duration_s: 0.1\nbody:\n  segments: []\n");
  r = Sim("--config " + Quote(file) + " --quiet");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, file + ":3: key 'body' is a model key");
  r = Sim("--config standing --quiet --set ground.foot_friction=2");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "--set 'ground.foot_friction=2': key 'ground' is a model key");
  EXPECT_CONTAINS(r.out, "--model-set KEY=VALUE");
  EXPECT_CONTAINS(r.out, "--model FILE");
}

// Did-you-mean for a misspelt option, trial name, config key, plugin parameter, controller and
// integrator (issue 20 item 1), the known list kept.
TEST(SimCli, MisspeltNamesGetASuggestion) {
  RunResult r = Sim("--config standing --sumary-json x.json");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown option '--sumary-json' (did you mean '--summary-json'?)");
  r = Sim("--config walkng");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "config 'walkng' not found (did you mean 'walking'?); trial configs: ");
  r = Sim("--config standing --set simulation.acuracy=0.1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown key 'simulation.acuracy' in 'simulation' (did you mean 'accuracy'?); known keys: ");
  r = Sim("--config walking --set controller.prescribed.frequncy_Hz=1");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown parameter 'frequncy_Hz'");
  EXPECT_CONTAINS(r.out, "(did you mean 'frequency_Hz'?); declared: ");
  r = Sim("--config standing --controller cgp");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown controller 'cgp' (did you mean 'cpg'?); known: ");
  r = Sim("--config standing --set simulation.integrator=implicit_eulr");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown integrator 'implicit_eulr' (did you mean 'implicit_euler'?); known: ");
}

// --model-set (issue 20 item 7): a variant of the paper's model from the command line, labelled
// by its hash and its number of changed values in the summary, the text and the log, and
// analysed from the log with its own values.
TEST(ModelSet, AVariantIsLabelledAndAnalysedWithItsOwnValues) {
  const std::string paper = WorkFile("modelset_paper.json"), variant = WorkFile("modelset_variant.json"),
                    log = WorkFile("modelset_variant.lcmlog"), analysed = WorkFile("modelset_analysed.json");
  std::filesystem::remove(log);
  RunResult r = Sim("--config walking --duration 0.3 --quiet --summary-json " + Quote(paper));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim("--config walking --duration 0.3 --model-set ground.foot_friction=0.5 --model-set "
          "water.density_kg_m3=1000 --summary-json " + Quote(variant) + " --log " + Quote(log));
  ASSERT_EQ(r.rc, 0) << r.out;
  // Only the value that differs counts (the density is the paper's own 1000).
  EXPECT_CONTAINS(r.out, "model: a variant of the paper's model: 1 value changed (foot_friction), hash ");
  const Json jp = ParseJsonFile(paper), jv = ParseJsonFile(variant);
  ASSERT_EQ(jp["model_variant"].type, Json::kNumber);
  EXPECT_EQ(jp["model_variant"].num, 0);
  EXPECT_EQ(jv["model_variant"].num, 1);
  ASSERT_EQ(jv["model"].type, Json::kString);
  EXPECT_EQ(jv["model"].str.size(), 16u);
  EXPECT_NE(jv["model"].str, jp["model"].str);
  EXPECT_NE(jv["distance_m"].num, jp["distance_m"].num);  // the friction acted

  // salamander-analyze takes the variant from the log: the same numbers and the same label.
  const std::string analyze = std::string("env -u SALAMANDER_CONFIG_PATH ") + Quote(SALAMANDER_ANALYZE_EXE) + " " +
                              Quote(log) + " --json " + Quote(analysed) + " 2>&1";
  const RunResult ar = RunCommand(analyze);
  ASSERT_EQ(ar.rc, 0) << ar.out;
  const std::string& out = ar.out;
  EXPECT_CONTAINS(out, "model: a variant of the paper's model: 1 value changed (foot_friction), hash " + jv["model"].str);
  const Json ja = ParseJsonFile(analysed);
  EXPECT_EQ(ja["model"].str, jv["model"].str);
  EXPECT_EQ(ja["model_variant"].num, 1);
  for (const char* k : {"distance_m", "speed_bl_s", "cost_of_transport"}) EXPECT_EQ(ja[k].num, jv[k].num) << k;

  // A model/salamander.yaml of the user's (SALAMANDER_CONFIG_PATH is searched first for the
  // name) is used, but it is not the reference: the paper's model is the project's own.
  const std::string dir = std::string(SALAMANDER_TEST_WORK_DIR) + "/modelset_userdir",
                    poser = WorkFile("modelset_poser.json");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/model");
  std::string paper_text = ReadText(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  const size_t at = paper_text.find("foot_friction: 1.0");
  ASSERT_NE(at, std::string::npos);
  paper_text.replace(at, 18, "foot_friction: 0.5");
  WriteText(dir + "/model/salamander.yaml", paper_text);
  const std::string cmd = "env -u SALAMANDER_PLUGIN_PATH SALAMANDER_CONFIG_PATH=" + Quote(dir) + " " +
                          Quote(SALAMANDER_SIM_EXE) + " --config walking --duration 0.05 --quiet --summary-json " +
                          Quote(poser) + " 2>&1";
  const RunResult pr = RunCommand(cmd);
  ASSERT_EQ(pr.rc, 0) << cmd << "\n" << pr.out;
  const Json jposer = ParseJsonFile(poser);
  EXPECT_EQ(jposer["model_variant"].num, 1);
  EXPECT_EQ(jposer["model"].str, jv["model"].str);  // the same values as --model-set's variant

  // A misspelt key names the option and its argument; --print-config shows the variant.
  r = Sim("--config walking --model-set ground.foot_frction=0.5 --quiet");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "--model-set 'ground.foot_frction=0.5': unknown key 'ground.foot_frction'");
  r = Sim("--config walking --model-set ground.foot_friction=0.5 --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "a variant of the paper's model: 1 value changed (foot_friction)");
  EXPECT_CONTAINS(r.out, "foot_friction: 0.5");
}

TEST(TrialFiles, ShippedTrialsLoadAndSetOnlyTrialKeys) {
  const std::string dir = std::string(SALAMANDER_SOURCE_DIR) + "/config/trials";
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  EXPECT_NE(std::find(files.begin(), files.end(), dir + "/standing.yaml"), files.end());
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const ConfigNode raw = ConfigNode::LoadFile(f);
    ASSERT_TRUE(raw.IsMap());
    for (const std::string& key : raw.Keys())
      EXPECT_NE(std::find(kTrialTopLevelKeys.begin(), kTrialTopLevelKeys.end(), key), kTrialTopLevelKeys.end())
          << f << ": top-level key '" << key << "' is not a trial setting";
    TrialConfig cfg;
    ASSERT_NO_THROW(cfg = LoadTrialConfig(f));
    // Its controller exists and accepts its parameters (no simulation needed).
    ControllerSetup setup;
    setup.muscle_names = MuscleNames();
    setup.joint_names = JointNames();
    setup.control_step_s = cfg.sim.control_step_s;
    setup.seed = cfg.sim.seed;
    EXPECT_NO_THROW(PluginController(ResolveTrialPlugin(cfg),
                                     cfg.has_controller_section ? &cfg.controller_section : nullptr, setup));
  }
}

// --- --print-config ---------------------------------------------------------------------------

TEST(SimCli, PrintConfigShowsTheResolvedKeys) {
  const RunResult r = Sim("--config standing --duration 2 --seed 7 --set simulation.accuracy=0.005 --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# trial: " + std::string(SALAMANDER_SOURCE_DIR) + "/config/trials/standing.yaml");
  // Values from the file, from the flags and --set, and defaults filled in.
  for (const char* part : {"environment: ground", "duration_s: 2", "seed: 7", "perturb: true",
                           "control_step_s: 0.001", "integrator: semi_explicit_euler2", "accuracy: 0.005",
                           "max_steps_per_tick: 10000", "period_s: 0.005", "channel_prefix: SAL_",
                           "plugin: tonic", "abductor: 0.2"})
    EXPECT_CONTAINS(r.out, part);
  EXPECT_CONTAINS(r.out, "# controller 'tonic' from " + std::string(SALAMANDER_BINARY_DIR) + "/plugins-out/tonic.so");
  EXPECT_CONTAINS(r.out, "#   flexor: 0.2");
  EXPECT_CONTAINS(r.out, "# model: " + std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  // Printing the config runs nothing.
  EXPECT_FALSE(Contains(r.out, "status:")) << r.out;
}

// --- --summary-json and determinism -----------------------------------------------------------

void ExpectStableKeys(const Json& j) {
  ASSERT_EQ(j.type, Json::kObject);
  EXPECT_EQ(j["status"].type, Json::kString);
  EXPECT_EQ(j["status"].str, "ok");
  for (const char* k : {"sim_time_s", "distance_m", "speed_m_s", "cost_of_transport", "real_time_factor"})
    EXPECT_EQ(j[k].type, Json::kNumber) << k;
  // Standing hardly moves: no direction of locomotion, and the summary says why.
  EXPECT_EQ(j["heading_change_deg"].type, Json::kNull);
  ASSERT_EQ(j["undefined"].type, Json::kObject);
  EXPECT_EQ(j["undefined"]["heading_change_deg"].type, Json::kString);
  EXPECT_CONTAINS(j["undefined"]["heading_change_deg"].str, "contact creep at the friction transition velocity");
  EXPECT_FALSE(j["undefined"].Has("speed_m_s"));
  ASSERT_EQ(j["not_applicable"].type, Json::kArray);
  EXPECT_TRUE(j["not_applicable"].arr.empty());
  EXPECT_NEAR(j["sim_time_s"].num, 0.3, 1e-12);
  EXPECT_GT(j["real_time_factor"].num, 0);
  EXPECT_EQ(j["upright"].type, Json::kBool);
  EXPECT_TRUE(j["upright"].b);
  ASSERT_EQ(j["duty_factor"].type, Json::kObject);
  EXPECT_EQ(j["duty_factor"].obj.size(), 4u);
  for (const char* limb : {"lf", "rf", "lh", "rh"}) {
    EXPECT_EQ(j["duty_factor"][limb].type, Json::kNumber) << limb;
    EXPECT_GE(j["duty_factor"][limb].num, 0);
    EXPECT_LE(j["duty_factor"][limb].num, 1);
  }
  ASSERT_EQ(j["support_fraction"].type, Json::kObject);
  EXPECT_EQ(j["support_fraction"].obj.size(), 5u);
  double sum = 0;
  for (const char* n : {"0", "1", "2", "3", "4"}) {
    EXPECT_EQ(j["support_fraction"][n].type, Json::kNumber) << n;
    sum += j["support_fraction"][n].num;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  for (const char* k : {"stance_durations_s", "swing_durations_s", "stance_starts_s",
                        "swing_starts_s"}) {
    ASSERT_EQ(j[k].type, Json::kObject) << k;
    EXPECT_EQ(j[k].obj.size(), 4u) << k;
    for (const char* limb : {"lf", "rf", "lh", "rh"}) EXPECT_EQ(j[k][limb].type, Json::kArray) << k;
  }
}

TEST(SimCli, SummaryJsonStableKeysDeterministicSeedsDiffer) {
  const std::string a = WorkFile("summary_seed1_a.json"), b = WorkFile("summary_seed1_b.json"),
                    c = WorkFile("summary_seed2.json");
  RunResult r = Sim("--config standing --duration 0.3 --quiet --summary-json " + Quote(a));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim("--config standing --duration 0.3 --quiet --summary-json " + Quote(b));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim("--config standing --duration 0.3 --quiet --seed 2 --summary-json " + Quote(c));
  ASSERT_EQ(r.rc, 0) << r.out;
  const Json ja = ParseJsonFile(a), jb = ParseJsonFile(b), jc = ParseJsonFile(c);
  ExpectStableKeys(ja);
  ExpectStableKeys(jc);
  // Same config and seed: bit-identical (17 significant digits) except the wall-clock factor.
  EXPECT_EQ(WithoutRealTimeFactor(ReadText(a)), WithoutRealTimeFactor(ReadText(b)));
  EXPECT_NE(WithoutRealTimeFactor(ReadText(a)), WithoutRealTimeFactor(ReadText(c)));
  EXPECT_NE(ja["distance_m"].num, jc["distance_m"].num);
}

// A 1 s walk ends where its cycle window starts (max(1 s, 2 cycles of 0.5 s)): speed and the gait
// metrics cannot be measured. The summary keeps them null, says why in "undefined" with the
// numbers, stays strict JSON (checked by Python's json, which refuses NaN here), and the text
// summary prints the reasons instead of nan.
TEST(SimCli, SummarySaysWhyMetricsAreUndefined) {
  const std::string f = WorkFile("walking_1s.json");
  const RunResult r = Sim("--config walking --duration 1 --summary-json " + Quote(f));
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string why = "window 1.00–1.00 s is empty: the trial ends at 1.00 s, where the window starts "
                          "(max(1 s, 2 cycles of 0.5 s) = 1.00 s)";
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_CONTAINS(r.out, "speed undefined (" + why + ")");
  EXPECT_CONTAINS(r.out, "duty factor   undefined (" + why + ")");
  const std::string check =
      "/usr/bin/env python3 -c '\n"
      "import json, sys\n"
      "def refuse(c): sys.exit(\"not strict JSON: \" + c)\n"
      "d = json.load(open(sys.argv[1], encoding=\"utf-8\"), parse_constant=refuse)\n"
      "u = d[\"undefined\"]\n"
      "assert d[\"speed_m_s\"] is None and isinstance(u[\"speed_m_s\"], str), u\n"
      "assert d[\"duty_factor\"] == {\"lf\": None, \"rf\": None, \"lh\": None, \"rh\": None}, d[\"duty_factor\"]\n"
      "assert d[\"not_applicable\"] == [], d[\"not_applicable\"]\n"
      "for k, v in d.items():\n"
      "    if v is None: assert k in u, k\n"
      "print(u[\"speed_m_s\"])\n"
      "' " + Quote(f) + " 2>&1";
  std::string out;
  FILE* p = popen(check.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out << "\n" << ReadText(f);
  EXPECT_EQ(out, why + "\n") << ReadText(f);
}

// --- snapshot and resume ----------------------------------------------------------------------

// How far the resumed continuation may stray from the uninterrupted run (only used while
// salamander-sim --help says resuming agrees "to the integrator's accuracy, not to the bit").
// The integrator's relative accuracy is 1e-2; measured on standing 0.3 -> 0.6 s: positions
// ~3e-6 m, joint angles ~1e-4 rad, joint rates ~0.04 rad/s, foot forces ~2e-4 N.
struct Tolerance {
  double position_m = 1e-4, angle_rad = 5e-3, rate_rad_s = 0.5, velocity_m_s = 5e-3,
         force_N = 5e-3, energy_J = 1e-5, relative = 1e-2;
};

// Largest difference between two samples, per kind of value; 0 everywhere iff bit-identical
// (NaN-free samples).
struct SampleDiff {
  double position = 0, angle = 0, rate = 0, velocity = 0, force = 0, energy = 0, work_rel = 0;
  bool identical = true;
};

void Track(double a, double b, double* worst, bool* identical) {
  if (a != b) *identical = false;
  *worst = std::max(*worst, std::abs(a - b));
}

SampleDiff Diff(const Sample& a, const Sample& b) {
  SampleDiff d;
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.segments.size(), b.segments.size());
  for (size_t i = 0; i < std::min(a.segments.size(), b.segments.size()); ++i) {
    for (int k = 0; k < 3; ++k) Track(a.segments[i].position_m[k], b.segments[i].position_m[k], &d.position, &d.identical);
    for (int k = 0; k < 4; ++k) Track(a.segments[i].quaternion[k], b.segments[i].quaternion[k], &d.angle, &d.identical);
  }
  for (size_t i = 0; i < a.joint_angle_rad.size(); ++i) {
    Track(a.joint_angle_rad[i], b.joint_angle_rad[i], &d.angle, &d.identical);
    Track(a.joint_rate_rad_s[i], b.joint_rate_rad_s[i], &d.rate, &d.identical);
  }
  for (int k = 0; k < 3; ++k) {
    Track(a.com_m[k], b.com_m[k], &d.position, &d.identical);
    Track(a.com_velocity_m_s[k], b.com_velocity_m_s[k], &d.velocity, &d.identical);
  }
  Track(a.heading_rad, b.heading_rad, &d.angle, &d.identical);
  Track(a.lowest_body_z_m, b.lowest_body_z_m, &d.position, &d.identical);
  for (int l = 0; l < 4; ++l) {
    Track(a.foot_force_N[l], b.foot_force_N[l], &d.force, &d.identical);
    for (int k = 0; k < 3; ++k) Track(a.foot_position_m[l][k], b.foot_position_m[l][k], &d.position, &d.identical);
  }
  EXPECT_EQ(a.activation, b.activation);  // the controller's outputs are exact either way
  Track(a.kinetic_energy_J, b.kinetic_energy_J, &d.energy, &d.identical);
  if (a.muscle_work_J != b.muscle_work_J) d.identical = false;
  d.work_rel = std::abs(a.muscle_work_J - b.muscle_work_J) / std::max(1e-12, std::abs(a.muscle_work_J));
  return d;
}

TEST(SnapshotResume, MatchesUninterruptedRun) {
  const std::string full_log = WorkFile("snap_full.lcmlog"), full_json = WorkFile("snap_full.json");
  const std::string snap_log = WorkFile("snap_taking.lcmlog"), snap_json = WorkFile("snap_taking.json");
  const std::string res_log = WorkFile("snap_resumed.lcmlog"), res_json = WorkFile("snap_resumed.json");
  const std::string snapshot = WorkFile("standing_0.3.snap");
  const std::string common = "--config standing --duration 0.6 --quiet ";

  RunResult r = Sim(common + "--log " + Quote(full_log) + " --summary-json " + Quote(full_json));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim(common + "--snapshot-at 0.3 --snapshot " + Quote(snapshot) + " --log " + Quote(snap_log) +
          " --summary-json " + Quote(snap_json));
  ASSERT_EQ(r.rc, 0) << r.out;
  ASSERT_TRUE(std::filesystem::exists(snapshot));
  r = Sim(common + "--resume " + Quote(snapshot) + " --log " + Quote(res_log) + " --summary-json " + Quote(res_json));
  ASSERT_EQ(r.rc, 0) << r.out;

  // Taking a snapshot does not disturb the run that takes it: bit-identical.
  EXPECT_EQ(WithoutRealTimeFactor(ReadText(snap_json)), WithoutRealTimeFactor(ReadText(full_json)));
  const LogContents full = ReadLog(full_log), taking = ReadLog(snap_log), resumed = ReadLog(res_log);
  ASSERT_EQ(full.samples.size(), 121u);
  ASSERT_EQ(taking.samples.size(), full.samples.size());
  EXPECT_TRUE(Diff(taking.samples.back(), full.samples.back()).identical);
  EXPECT_EQ(full.end_status, "ok");
  EXPECT_EQ(resumed.end_status, "ok");

  // The resumed process logs from the snapshot on (0.305 .. 0.6 s).
  ASSERT_EQ(resumed.samples.size(), 60u);
  EXPECT_EQ(resumed.samples.front().utime, 305000);
  EXPECT_EQ(resumed.samples.back().utime, 600000);
  std::map<int64_t, const Sample*> by_time;
  for (const Sample& s : full.samples) by_time[s.utime] = &s;
  SampleDiff worst;
  for (const Sample& s : resumed.samples) {
    ASSERT_TRUE(by_time.count(s.utime)) << s.utime;
    const SampleDiff d = Diff(*by_time[s.utime], s);
    worst.identical = worst.identical && d.identical;
    worst.position = std::max(worst.position, d.position);
    worst.angle = std::max(worst.angle, d.angle);
    worst.rate = std::max(worst.rate, d.rate);
    worst.velocity = std::max(worst.velocity, d.velocity);
    worst.force = std::max(worst.force, d.force);
    worst.energy = std::max(worst.energy, d.energy);
    worst.work_rel = std::max(worst.work_rel, d.work_rel);
  }
  const SampleDiff last = Diff(full.samples.back(), resumed.samples.back());
  const bool summary_identical =
      WithoutRealTimeFactor(ReadText(res_json)) == WithoutRealTimeFactor(ReadText(full_json));
  std::printf("resume vs uninterrupted: %s; worst over 0.305-0.6 s: position %.3g m, angle %.3g rad, "
              "joint rate %.3g rad/s, velocity %.3g m/s, foot force %.3g N, KE %.3g J, work %.3g (rel)\n",
              worst.identical && summary_identical ? "bit-identical" : "not bit-identical", worst.position,
              worst.angle, worst.rate, worst.velocity, worst.force, worst.energy, worst.work_rel);
  RecordProperty("resume_bit_identical", worst.identical && summary_identical ? "yes" : "no");

  // --help states which guarantee holds; this test keeps it true.
  const std::string help = Sim("--help").out;
  const bool help_says_approximate = Contains(help, "not to the bit");
  if (!help_says_approximate) {
    EXPECT_CONTAINS(help, "bit-identical");
    EXPECT_TRUE(worst.identical) << "--help promises a bit-identical resume";
    EXPECT_TRUE(last.identical);
    EXPECT_TRUE(summary_identical) << ReadText(res_json) << "\nvs\n" << ReadText(full_json);
    return;
  }
  EXPECT_FALSE(worst.identical && summary_identical)
      << "resuming is bit-identical now: say so in salamander-sim --help (and docs/decisions.md)";
  const Tolerance tol;
  EXPECT_LE(worst.position, tol.position_m);
  EXPECT_LE(worst.angle, tol.angle_rad);
  EXPECT_LE(worst.rate, tol.rate_rad_s);
  EXPECT_LE(worst.velocity, tol.velocity_m_s);
  EXPECT_LE(worst.force, tol.force_N);
  EXPECT_LE(worst.energy, tol.energy_J);
  EXPECT_LE(worst.work_rel, tol.relative);

  // The summaries agree key by key to the same tolerance (heading_change_deg is the direction
  // of a sub-millimetre COM displacement when standing: its tolerance follows from position_m).
  const Json a = ParseJsonFile(full_json), b = ParseJsonFile(res_json);
  EXPECT_EQ(a["status"].str, b["status"].str);
  EXPECT_EQ(a["sim_time_s"].num, b["sim_time_s"].num);
  EXPECT_EQ(a["upright"].b, b["upright"].b);
  EXPECT_NEAR(a["distance_m"].num, b["distance_m"].num, 2 * tol.position_m);
  EXPECT_NEAR(a["speed_m_s"].num, b["speed_m_s"].num, 2 * tol.position_m / 0.6);
  const double heading_tol_deg =
      180 / M_PI * std::atan2(2 * tol.position_m, std::max(1e-9, a["distance_m"].num - 2 * tol.position_m));
  EXPECT_EQ(a["heading_change_deg"].type, b["heading_change_deg"].type);  // null when standing
  EXPECT_NEAR(a["heading_change_deg"].num, b["heading_change_deg"].num, heading_tol_deg);
  EXPECT_NEAR(a["cost_of_transport"].num, b["cost_of_transport"].num,
              tol.relative * std::abs(a["cost_of_transport"].num) +
                  std::abs(a["cost_of_transport"].num) * 2 * tol.position_m / a["distance_m"].num);
  // A foot may change state one or two samples earlier or later (121 samples).
  for (const char* limb : {"lf", "rf", "lh", "rh"})
    EXPECT_NEAR(a["duty_factor"][limb].num, b["duty_factor"][limb].num, 2.0 / 120) << limb;
  for (const char* n : {"0", "1", "2", "3", "4"})
    EXPECT_NEAR(a["support_fraction"][n].num, b["support_fraction"][n].num, 2.0 / 120) << n;
}

TEST(SnapshotResume, RejectsAnotherConfig) {
  const std::string snapshot = WorkFile("standing_0.02.snap");
  RunResult r = Sim("--config standing --duration 0.04 --quiet --snapshot-at 0.02 --snapshot " + Quote(snapshot));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim("--config standing --duration 0.04 --quiet --seed 5 --resume " + Quote(snapshot));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "salamander-sim: snapshot '" + snapshot + "' was taken with another trial config: trial config ");
  EXPECT_CONTAINS(r.out, "(first difference: 'seed: 1' in the snapshot, 'seed: 5' in this run)");
  const std::string bogus = WorkFile("not_a_snapshot.snap");
  WriteText(bogus, "hello");
  r = Sim("--config standing --duration 0.04 --quiet --resume " + Quote(bogus));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "is not a salamander snapshot");
}

// A snapshot taken with another model, with another controller parameter, with a flipped byte
// or cut short: exit 1 naming the file and what is wrong (issue 13; the library cases are in
// test_snapshot_integrity).
TEST(SnapshotResume, RefusedSnapshotsExit1) {
  const std::string snapshot = WorkFile("refused_0.02.snap");
  const std::string common = "--config standing --duration 0.04 --quiet ";
  RunResult r = Sim(common + "--snapshot-at 0.02 --snapshot " + Quote(snapshot));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim(common + "--resume " + Quote(snapshot));
  ASSERT_EQ(r.rc, 0) << r.out;

  // The model file with one value changed, at another path.
  std::string model = ReadText(std::string(SALAMANDER_SOURCE_DIR) + "/config/model/salamander.yaml");
  const std::string from = "foot_friction: 1.0", to = "foot_friction: 0.9";
  ASSERT_NE(model.find(from), std::string::npos);
  model.replace(model.find(from), from.size(), to);
  const std::string model_file = WorkFile("refused_model.yaml");
  WriteText(model_file, model);
  r = Sim(common + "--model " + Quote(model_file) + " --resume " + Quote(snapshot));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "salamander-sim: snapshot '" + snapshot + "' was taken with another model: model ");
  EXPECT_CONTAINS(r.out, "(first difference: 'foot_friction 1' in the snapshot, 'foot_friction 0.90000000000000002' in this run)");

  // Another controller parameter: the trial config and the controller both differ.
  r = Sim(common + "--set controller.tonic.flexor=0.3 --resume " + Quote(snapshot));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "was taken with another trial config and another controller: ");
  EXPECT_CONTAINS(r.out, "plugin 'tonic' version ");

  const std::string good = ReadText(snapshot);
  const std::string bad = WorkFile("refused_damaged.snap");
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x04);
  WriteText(bad, flipped);
  r = Sim(common + "--resume " + Quote(bad));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "salamander-sim: snapshot '" + bad + "' is corrupt: checksum ");
  WriteText(bad, good.substr(0, good.size() - 100));
  r = Sim(common + "--resume " + Quote(bad));
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "salamander-sim: snapshot '" + bad + "' is corrupt: the file has ");
}

// Same config and seed: the --log files are identical byte for byte (DESIGN 10b).
TEST(SimCli, SameSeedGivesBitIdenticalLogFiles) {
  const std::string a = WorkFile("same_a.lcmlog"), b = WorkFile("same_b.lcmlog");
  ASSERT_EQ(Sim("--config standing --duration 0.3 --quiet --log " + Quote(a)).rc, 0);
  ASSERT_EQ(Sim("--config standing --duration 0.3 --quiet --log " + Quote(b)).rc, 0);
  const std::string ta = ReadText(a), tb = ReadText(b);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << "logs of the same trial differ (" << ta.size() << " vs " << tb.size() << " bytes)";
}

}  // namespace
