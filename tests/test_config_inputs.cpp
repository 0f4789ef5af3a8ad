// Out-of-range and unreadable inputs of the config layer are errors, not silent nonsense
// (issue 13, "Inputs"): the declared key tables and their ranges, full uint64 seeds, bounded
// durations, the channel-prefix bound, config files that are too large, empty, a directory, a
// FIFO or unreadable, and the config lookup that never reads the current directory for a name.
// No Simbody.
#include <gtest/gtest.h>
#include <lcm/lcm.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "config_catch.hpp"
#include "salamander/config.hpp"
#include "salamander/model.hpp"
#include "salamander/trial.hpp"

namespace {

using namespace salamander;

// Runs f, which must throw ConfigError; returns it.
ConfigError Catch(const std::function<void()>& f) { return salamander::testing_util::CatchConfigError(f); }

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle) << "\nin\n  " << (haystack)

std::string Number(double v, bool integer) {
  char buf[64];
  std::snprintf(buf, sizeof buf, integer ? "%.0f" : "%.17g", v);
  return buf;
}

// A fresh directory for this test process.
std::string TempDir(const std::string& tag) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("salamander_inputs_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// --- every numeric trial key is declared with a range, and the range is enforced ---------------

TEST(TrialKeys, EveryDeclaredKeyRejectsValuesOutsideItsRange) {
  ASSERT_GE(TrialNumericKeys().size(), 10u);
  for (const NumericKey& k : TrialNumericKeys()) {
    SCOPED_TRACE(k.path);
    if (k.path == "trial.seed") continue;  // a uint64, tested below
    const auto dot = k.path.find('.');
    const std::string section = k.path.substr(0, dot), key = k.path.substr(dot + 1);
    const NumberRange& r = k.range;
    const double below = r.min_exclusive ? r.min : (r.min > 0 ? r.min / 10 : r.min - 1);
    const double above = r.max * 10;
    for (double bad : {below, above}) {
      const std::string value = Number(bad, r.integer);
      // The implicit stepper's keys apply only under it (another integrator's keys are errors).
      const bool implicit_key = key.rfind("substeps_", 0) == 0;
      const std::string text = "# a trial\n" + section + ":\n" +
                               (implicit_key ? "  integrator: implicit_euler\n" : "") + "  " + key + ": " + value +
                               "\n";
      const ConfigError e = Catch([&] { LoadTrialConfigString(text, "range.yaml"); });
      EXPECT_EQ(e.file(), "range.yaml");
      EXPECT_EQ(e.line(), implicit_key ? 4 : 3) << e.what();
      EXPECT_CONTAINS(e.message(), "key '" + k.path + "': value " + value + " is out of range; expected " +
                                       r.Describe());
    }
  }
}

TEST(TrialKeys, NegativeAndZeroStepSettingsAreRejected) {
  struct Case {
    std::string set, expect;
  };
  const std::vector<Case> cases = {
      {"simulation.max_steps_per_tick=4294967297", "value 4294967297 is out of range; expected an integer from 1 to 1e+09"},
      {"simulation.max_steps_per_tick=0", "value 0 is out of range"},
      {"simulation.max_steps_per_tick=-5", "value -5 is out of range"},
      {"simulation.max_steps_per_tick=2.5", "expected an integer, found '2.5'"},
      {"simulation.max_step_s=-0.001", "key 'simulation.max_step_s': value -0.001 is out of range"},
      {"simulation.fixed_step_s=-0.0005", "key 'simulation.fixed_step_s': value -0.0005 is out of range"},
      {"simulation.min_step_s=-1e-9", "key 'simulation.min_step_s': value -1e-9 is out of range"},
      {"trial.duration_s=1e17", "key 'trial.duration_s': value 1e17 is out of range; expected a positive number up to 1e+06"},
      {"trial.duration_s=1e308", "value 1e308 is out of range"},
      {"trial.duration_s=1e-9", "1e-9 s is shorter than half a control step (0.001 s)"},
      {"trial.duration_s=0", "value 0 is out of range"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    const ConfigError e = Catch([&] { LoadTrialConfigString("trial: {}\n", "t.yaml", {c.set}); });
    EXPECT_EQ(e.file(), "--set '" + c.set + "'");
    EXPECT_EQ(e.line(), 0);
    EXPECT_CONTAINS(e.Report(), "--set '" + c.set + "': ");
    EXPECT_CONTAINS(e.message(), c.expect);
  }
  // The bounds themselves are accepted: 1e6 s is 1e9 ticks of 1 ms, not 0.
  TrialConfig c = LoadTrialConfigString("trial: {duration_s: 1e6}\nsimulation: {max_steps_per_tick: 1000000000}\n", "t.yaml");
  EXPECT_EQ(c.duration_s, 1e6);
  EXPECT_EQ(c.sim.integrator.max_steps_per_tick, 1000000000);
  c = LoadTrialConfigString("trial: {duration_s: 0.0005}\n", "t.yaml");  // rounds to one tick
  EXPECT_EQ(c.duration_s, 0.0005);
}

TEST(TrialKeys, DurationInTheFileNamesFileAndLine) {
  for (const char* v : {"1e17", "1e308", "1e-9"}) {
    const ConfigError e = Catch([&] { LoadTrialConfigString(std::string("trial:\n  seed: 3\n  duration_s: ") + v + "\n", "d.yaml"); });
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_CONTAINS(std::string(e.what()), std::string("d.yaml:3: key 'trial.duration_s': ") +
                                               (std::string(v) == "1e-9" ? "1e-9 s is shorter" : "value "));
  }
}

TEST(TrialKeys, SeedsAreFullUnsigned64BitIntegers) {
  EXPECT_EQ(LoadTrialConfigString("trial: {seed: 18446744073709551615}\n", "s.yaml").sim.seed,
            18446744073709551615ull);
  EXPECT_EQ(LoadTrialConfigString("trial: {seed: 9223372036854775807}\n", "s.yaml").sim.seed,
            9223372036854775807ull);
  EXPECT_EQ(LoadTrialConfigString("trial: {seed: 9223372036854775808}\n", "s.yaml").sim.seed,
            9223372036854775808ull);
  EXPECT_EQ(LoadTrialConfigString("trial: {}\n", "s.yaml").sim.seed, 1u);  // the default
  struct Case {
    const char* value;
    const char* why;
  };
  for (const Case& c : {Case{"18446744073709551616", "value too large"}, Case{"99999999999999999999999", "value too large"},
                        Case{"-1", "negative value"}, Case{"-18446744073709551615", "negative value"},
                        Case{"1.5", "not a non-negative integer"}, Case{"0x10", "not a non-negative integer"},
                        Case{"seven", "not a non-negative integer"}, Case{"1e3", "not a non-negative integer"}}) {
    SCOPED_TRACE(c.value);
    const ConfigError e = Catch([&] { LoadTrialConfigString(std::string("trial:\n  seed: ") + c.value + "\n", "s.yaml"); });
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_CONTAINS(e.message(), std::string("key 'trial.seed': ") + c.why + ", found '" + c.value +
                                     "'; expected an integer from 0 to 18446744073709551615");
    const ConfigError s = Catch([&] { LoadTrialConfigString("trial: {}\n", "s.yaml", {std::string("trial.seed=") + c.value}); });
    EXPECT_EQ(s.Report().rfind(std::string("--set 'trial.seed=") + c.value + "': key 'trial.seed': ", 0), 0u)
        << s.Report();
  }
}

// --- every numeric model key is declared, and the shipped model uses only declared keys -------

void NumericLeaves(const ConfigNode& n, std::set<std::string>* out) {
  if (n.IsMap()) {
    for (const auto& k : n.Keys()) NumericLeaves(n[k], out);
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i) NumericLeaves(n.at(i), out);
  } else if (n.IsScalar()) {
    char* end = nullptr;
    const std::string t = n.Text();
    std::strtod(t.c_str(), &end);
    if (!t.empty() && *end == '\0') {
      std::string p;  // list indices -> []
      for (size_t i = 0; i < n.path().size(); ++i) {
        p += n.path()[i];
        if (n.path()[i] == '[')
          while (i + 1 < n.path().size() && n.path()[i + 1] != ']') ++i;
      }
      out->insert(p);
    }
  }
}

TEST(ModelKeys, EveryNumericKeyOfTheModelIsDeclaredWithAFiniteRange) {
  const ConfigNode model = ConfigNode::LoadFile(SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml");
  std::set<std::string> leaves;
  NumericLeaves(model, &leaves);
  ASSERT_GT(leaves.size(), 40u);
  std::set<std::string> declared;
  for (const NumericKey& k : ModelNumericKeys()) {
    declared.insert(k.path);
    EXPECT_TRUE(std::isfinite(k.range.min) && std::isfinite(k.range.max) && k.range.min < k.range.max) << k.path;
  }
  for (const auto& leaf : leaves) EXPECT_TRUE(declared.count(leaf)) << "model key '" << leaf << "' has no declared range";
  // Declared keys the shipped model does not set are the elastic friction's (optional).
  for (const auto& d : declared) {
    if (!leaves.count(d)) {
      EXPECT_TRUE(d == "ground.friction_stiffness_N_m" || d == "ground.friction_damping_N_s_m") << d;
    }
  }
}

TEST(ModelKeys, OutOfRangeModelValuesNameKeyValueAndRange) {
  const std::string text = [] {
    std::ifstream in(SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  const std::string from = "density_kg_m3: ";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  const size_t eol = text.find('\n', at);
  const std::string bad = text.substr(0, at) + from + "-1000" + text.substr(eol);
  const ConfigError e = Catch([&] { LoadModel(ConfigNode::LoadString(bad, "m.yaml")); });
  EXPECT_CONTAINS(e.message(), "key 'water.density_kg_m3': value -1000 is out of range; expected a positive number up to 1e+09 (kg/m³)");
}

// --- telemetry.channel_prefix -------------------------------------------------------------------

TEST(ChannelPrefix, LengthFollowsLcmsLimitAndTheLongestChannelName) {
  EXPECT_EQ(kMaxLcmChannelLength, static_cast<size_t>(LCM_MAX_CHANNEL_NAME_LENGTH));
  EXPECT_EQ(MaxChannelPrefixLength(), kMaxLcmChannelLength - std::string(kChannelMuscleActivation).size());
  EXPECT_EQ(MaxChannelPrefixLength(), 46u);
  const std::string ok(MaxChannelPrefixLength(), 'P');
  EXPECT_EQ(LoadTrialConfigString("telemetry: {channel_prefix: " + ok + "}\n", "p.yaml").channel_prefix, ok);
  for (const std::string& bad : {ok + "Q", std::string(2000, 'A')}) {
    const ConfigError e = Catch([&] { LoadTrialConfigString("telemetry:\n  channel_prefix: " + bad + "\n", "p.yaml"); });
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_CONTAINS(e.message(), "key 'telemetry.channel_prefix': '");
    EXPECT_CONTAINS(e.message(), "' is " + std::to_string(bad.size()) + " characters; expected at most 46");
  }
  for (const char* bad : {"SAL-", "SAL.", "S L_", "SAL/", "ä_"}) {
    const ConfigError e = Catch([&] { LoadTrialConfigString(std::string("telemetry:\n  channel_prefix: '") + bad + "'\n", "p.yaml"); });
    EXPECT_CONTAINS(e.message(), "has a character other than A-Z a-z 0-9 _");
  }
  EXPECT_EQ(LoadTrialConfigString("telemetry: {channel_prefix: OTHER_2}\n", "p.yaml").channel_prefix, "OTHER_2");
}

// --- config files: size, emptiness, kind, errno --------------------------------------------------

TEST(ConfigFiles, TooLargeIsRefusedBeforeParsing) {
  const std::string dir = TempDir("large");
  const std::string path = dir + "/big.yaml";
  {
    std::ofstream out(path);
    out << "list:\n";
    for (size_t n = 0; n < kMaxConfigBytes / 4 + 1; ++n) out << "- 1\n";
  }
  const ConfigError e = Catch([&] { ConfigNode::LoadFile(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_CONTAINS(e.Report(), path + ": config file is ");
  EXPECT_CONTAINS(e.message(), "bytes; the limit is 1048576 bytes (1 MiB)");
  const ConfigError s = Catch([&] { ConfigNode::LoadString(std::string(kMaxConfigBytes + 1, '#'), "text"); });
  EXPECT_CONTAINS(s.message(), "the limit is 1048576 bytes");
  std::filesystem::remove_all(dir);
}

TEST(ConfigFiles, EmptyDirectoryFifoAndUnreadableAreNamed) {
  const std::string dir = TempDir("kinds");
  struct Case {
    std::string path, expect;
  };
  WriteText(dir + "/empty.yaml", "");
  WriteText(dir + "/comments.yaml", "# only a comment\n\n   \n---\n");
  ASSERT_EQ(::mkfifo((dir + "/fifo.yaml").c_str(), 0600), 0);
  std::filesystem::create_directories(dir + "/folder.yaml");
  std::filesystem::create_symlink(dir + "/loop_b.yaml", dir + "/loop_a.yaml");
  std::filesystem::create_symlink(dir + "/loop_a.yaml", dir + "/loop_b.yaml");
  WriteText(dir + "/plain", "x: 1\n");
  const std::vector<Case> cases = {
      {dir + "/empty.yaml", "config file is empty (no keys); expected a YAML map of keys"},
      {dir + "/comments.yaml", "config file is empty (no keys); expected a YAML map of keys"},
      {dir + "/fifo.yaml", "is a FIFO (named pipe), not a config file (expected a YAML file)"},
      {dir + "/folder.yaml", "is a directory, not a config file (expected a YAML file)"},
      {dir + "/loop_a.yaml", std::string("cannot open config file: ") + std::strerror(ELOOP)},
      {dir + "/plain/x.yaml", std::string("cannot open config file: ") + std::strerror(ENOTDIR)},
      {dir + "/missing.yaml", std::string("cannot open config file: ") + std::strerror(ENOENT)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.path);
    const ConfigError e = Catch([&] { ConfigNode::LoadFile(c.path); });
    EXPECT_EQ(e.file(), c.path);
    EXPECT_EQ(e.Report(), c.path + ": " + c.expect);
  }
  if (::geteuid() != 0) {  // root reads a mode-000 file, so this case exists only for users
    WriteText(dir + "/secret.yaml", "trial: {}\n");
    ::chmod((dir + "/secret.yaml").c_str(), 0);
    const ConfigError e = Catch([&] { ConfigNode::LoadFile(dir + "/secret.yaml"); });
    EXPECT_CONTAINS(e.Report(), std::string("cannot open config file: ") + std::strerror(EACCES));
  }
  // An empty document is still an empty map when it is text given in memory.
  EXPECT_TRUE(ConfigNode::LoadString("", "mem").IsMap());
  std::filesystem::remove_all(dir);
}

TEST(ConfigError, ReportOmitsTheLineOfACommandLineSource) {
  EXPECT_EQ(ConfigError("--set 'a=b'", 0, "oops").Report(), "--set 'a=b': oops");
  EXPECT_STREQ(ConfigError("--set 'a=b'", 0, "oops").what(), "--set 'a=b':0: oops");  // FILE:LINE: kept
  EXPECT_EQ(ConfigError("f.yaml", 3, "bad").Report(), "f.yaml:3: bad");
}

// --- config lookup: a name never comes from the current directory --------------------------------

struct ScopedCwd {
  explicit ScopedCwd(const std::string& dir) : old(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~ScopedCwd() { std::filesystem::current_path(old); }
  std::filesystem::path old;
};

TEST(ConfigLookup, ANameIsNeverTakenFromTheCurrentDirectory) {
  ::setenv("SALAMANDER_CONFIG_PATH", SALAMANDER_SOURCE_DIR "/config", 1);
  const std::string dir = TempDir("cwd");
  std::filesystem::create_directories(dir + "/trials");
  std::filesystem::create_directories(dir + "/model");
  for (const char* f : {"/standing", "/standing.yaml", "/trials/standing.yaml", "/model/salamander.yaml"})
    WriteText(dir + f, "controller: {plugin: ./evil.so}\n");
  {
    ScopedCwd cwd(dir);
    EXPECT_EQ(FindConfigFile("standing"), SALAMANDER_SOURCE_DIR "/config/trials/standing.yaml");
    EXPECT_EQ(FindConfigFile("trials/standing"), SALAMANDER_SOURCE_DIR "/config/trials/standing.yaml");
    EXPECT_EQ(FindConfigFile("model/salamander"), SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml");
    // Written as a path, it is the file in the current directory.
    EXPECT_EQ(FindConfigFile("./standing.yaml"), "./standing.yaml");
    // A name with its extension is the name, and the unused file here is pointed out.
    std::string note;
    EXPECT_EQ(FindConfigFile("standing.yaml", &note), SALAMANDER_SOURCE_DIR "/config/trials/standing.yaml");
    EXPECT_CONTAINS(note, "the file standing.yaml in the current directory is not used: write ./standing.yaml");
    note.clear();
    EXPECT_EQ(FindConfigFile("walking.yaml", &note), SALAMANDER_SOURCE_DIR "/config/trials/walking.yaml");
    EXPECT_EQ(note, "");
    EXPECT_EQ(FindConfigFile("./trials/standing.yaml"), "./trials/standing.yaml");
    // A name not in the config folders is not found, even though the current directory has it.
    ::setenv("SALAMANDER_CONFIG_PATH", (dir + "/nowhere").c_str(), 1);
    try {
      FindConfigFile("standing");
      ADD_FAILURE() << "a bare name was found outside the config folders";
    } catch (const std::runtime_error& e) {
      EXPECT_CONTAINS(std::string(e.what()), "config 'standing' not found; trial configs: none "
                                             "(salamander-sim --list-configs); tried:");
      EXPECT_CONTAINS(std::string(e.what()), dir + "/nowhere/standing.yaml");
      EXPECT_CONTAINS(std::string(e.what()), "write a file in the current directory as ./standing.yaml");
      EXPECT_FALSE(Contains(e.what(), "\n  standing")) << e.what();
    }
  }
  ::unsetenv("SALAMANDER_CONFIG_PATH");
  std::filesystem::remove_all(dir);
}

TEST(ConfigLookup, PathOrName) {
  for (const char* p : {"/abs/x", "./x", "../x", "dir/x.yaml", "dir/x.yml", "./x.yaml"}) EXPECT_TRUE(IsConfigPath(p)) << p;
  // A name may carry its extension (issue 20): "x.yaml" is the name x.
  for (const char* n : {"walking", "trials/walking", "model/salamander", "yaml", ".yaml", "x.yaml", "x.yml"})
    EXPECT_FALSE(IsConfigPath(n)) << n;
  ::setenv("SALAMANDER_CONFIG_PATH", "/first:/second", 1);
  const auto dirs = ConfigSearchPath();
  ASSERT_GE(dirs.size(), 2u);
  EXPECT_EQ(dirs[0], "/first");
  EXPECT_EQ(dirs[1], "/second");
  for (const auto& d : dirs) EXPECT_NE(d, ".");
  ::unsetenv("SALAMANDER_CONFIG_PATH");
}

// Issue 20: a model key given to a trial says that it is one, and how the model is changed.
TEST(ConfigLookup, AModelKeyInATrialSaysWhatItIs) {
  try {
    salamander::LoadTrialConfigString("trial: {duration_s: 1}\n", "t.yaml", {"ground.foot_friction=0.5"});
    ADD_FAILURE() << "a model key was accepted in a trial";
  } catch (const salamander::ConfigError& e) {
    EXPECT_CONTAINS(e.Report(), "--set 'ground.foot_friction=0.5'");
    EXPECT_CONTAINS(e.Report(), "key 'ground' is a model key");
    EXPECT_CONTAINS(e.Report(), "--model FILE");
  }
  try {
    salamander::LoadTrialConfigString("water: {drag_along: 1}\n", "t.yaml");
    ADD_FAILURE() << "a model key was accepted in a trial file";
  } catch (const salamander::ConfigError& e) {
    EXPECT_CONTAINS(e.Report(), "t.yaml:1: key 'water' is a model key");
  }
}

}  // namespace
