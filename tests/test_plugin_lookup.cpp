// Issue 13, the plugin security and declaration points: how a plugin spec becomes a file (a
// relative path in a config file against that file's folder, on the command line against the
// current directory; a bare name never from the current directory), SALAMANDER_PLUGIN_PATH
// (relative entries refused, shadowing of a built-in plugin noted), the plugins' own parameter
// declarations checked on loading, and plugin-supplied text escaped before it is kept or printed.
#include <gtest/gtest.h>

#include "config_catch.hpp"

#include "sim_runner.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/trial.hpp"

#ifndef SALAMANDER_BROKEN_PLUGIN_DIR
#error "SALAMANDER_BROKEN_PLUGIN_DIR must name the directory of the broken test plugins"
#endif

namespace {

using namespace salamander;
using salamander::testing_util::Quote;
using salamander::testing_util::What;
using salamander::testing_util::RunCommand;
using salamander::testing_util::RunResult;

const bool kEnvCleared = [] {
  unsetenv("SALAMANDER_PLUGIN_PATH");
  unsetenv("SALAMANDER_CONFIG_PATH");
  return true;
}();

const std::string kBuiltTonic = std::string(SALAMANDER_BUILD_PLUGIN_DIR) + "/tonic.so";

std::string Broken(const std::string& name) { return std::string(SALAMANDER_BROKEN_PLUGIN_DIR) + "/" + name + ".so"; }

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle)                                                  \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle)        \
                                              << "\nin\n  " << (haystack)

// A fresh, empty folder in the test's work directory (absolute, no symlinks).
std::string WorkDir(const std::string& name) {
  const std::filesystem::path p = std::filesystem::path(SALAMANDER_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return std::filesystem::canonical(p).string();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

void Copy(const std::string& from, const std::string& to) {
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
}

// salamander-sim run from `cwd`, with `env` ("NAME=value ...", may be empty) and the search
// path variables otherwise removed; stdout and stderr together.
RunResult SimIn(const std::string& cwd, const std::string& env, const std::string& args) {
  return RunCommand("cd " + Quote(cwd) + " && env -u SALAMANDER_PLUGIN_PATH -u SALAMANDER_CONFIG_PATH " + env + " " +
                    Quote(SALAMANDER_SIM_EXE) + " " + args + " 2>&1");
}

struct ScopedCwd {
  explicit ScopedCwd(const std::string& dir) : old(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~ScopedCwd() { std::filesystem::current_path(old); }
  std::filesystem::path old;
};

struct ScopedEnv {
  ScopedEnv(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  const char* name_;
};


ControllerSetup ModelSetup() {
  ControllerSetup s;
  s.muscle_names = MuscleNames();
  s.joint_names = JointNames();
  s.control_step_s = 1e-3;
  s.seed = 1;
  return s;
}

// --- a relative path in a config file is taken against that file's folder ----------------------

// A project folder: trials/t.yaml names its plugin by `spec`; the fixture params.so is copied to
// where the spec points (relative to trials/), and a create_fails copy lies where the spec would
// point from the folder the tool is run from (away/here; the trial is ../../trials/t.yaml there).
struct Project {
  std::string root, trials, elsewhere;
};
const std::string kTrialFromElsewhere = "../../trials/t.yaml";

Project MakeProject(const std::string& tag, const std::string& spec, const std::string& target_rel) {
  Project p;
  p.root = WorkDir(tag);
  p.trials = p.root + "/trials";
  p.elsewhere = p.root + "/away/here";
  std::filesystem::create_directories(p.trials + "/sub");
  std::filesystem::create_directories(p.elsewhere + "/sub");
  Copy(Broken("params"), p.trials + "/" + target_rel);
  Copy(Broken("create_fails"), p.elsewhere + "/" + std::filesystem::path(spec).filename().string());
  Copy(Broken("create_fails"), p.elsewhere + "/" + spec);
  const std::string stem = std::filesystem::path(spec).stem().string();
  WriteText(p.trials + "/t.yaml", "trial: {duration_s: 0.02}\ncontroller:\n  plugin: " + spec + "\n  " + stem +
                                      ": {gain: 0.25}\n");
  return p;
}

TEST(PluginLookup, ARelativePathInAConfigIsTakenAgainstItsFolder) {
  struct Case {
    std::string spec, target;  // target: where the file is, relative to the trial's folder
  };
  for (const Case& c : {Case{"./mine.so", "mine.so"}, Case{"sub/mine.so", "sub/mine.so"},
                        Case{"../mine.so", "../mine.so"}}) {
    SCOPED_TRACE(c.spec);
    const Project p = MakeProject("config_relative", c.spec, c.target);
    const std::string expected = std::filesystem::weakly_canonical(p.trials + "/" + c.target).string();
    // The library: the base folder is the trial file's, whatever the current directory.
    {
      ScopedCwd cwd(p.elsewhere);
      const TrialConfig cfg = LoadTrialConfig(kTrialFromElsewhere);
      EXPECT_EQ(cfg.controller, c.spec);
      EXPECT_EQ(cfg.controller_base_dir, p.trials);
      EXPECT_EQ(ResolveTrialPlugin(cfg), expected);
      PluginController ctl(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup());
      EXPECT_EQ(ctl.name(), "params");
      EXPECT_CONTAINS(ctl.ResolvedParamsYaml(), "gain: 0.25");
    }
    // The tool, run from elsewhere (where a file of that name would fail to create).
    for (const std::string& config : {kTrialFromElsewhere, p.trials + "/t.yaml"}) {
      const RunResult r = SimIn(p.elsewhere, "", "--config " + Quote(config) + " --print-config");
      EXPECT_EQ(r.rc, 0) << r.out;
      EXPECT_CONTAINS(r.out, "# controller 'params' from " + expected + ",");
      EXPECT_FALSE(Contains(r.out, "create_fails")) << r.out;
    }
    // And a trial that runs.
    const RunResult r = SimIn(p.elsewhere, "", "--config " + kTrialFromElsewhere + " --quiet");
    EXPECT_EQ(r.rc, 0) << r.out;
  }
}

TEST(PluginLookup, AMissingConfigRelativePluginNamesBothForms) {
  const std::string dir = WorkDir("config_relative_missing");
  WriteText(dir + "/t.yaml", "controller: {plugin: ./gone.so}\n");
  const RunResult r = SimIn(SALAMANDER_TEST_WORK_DIR, "", "--config " + Quote(dir + "/t.yaml") + " --print-config");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "controller plugin '" + dir + "/./gone.so' ('./gone.so' in a config file, taken against "
                         "the file's folder): file not found");
}

TEST(PluginLookup, ARelativePathOnTheCommandLineIsTakenAgainstTheCurrentDirectory) {
  const Project p = MakeProject("command_line_relative", "./mine.so", "mine.so");
  Copy(Broken("params"), p.elsewhere + "/other.so");
  Copy(Broken("create_fails"), p.elsewhere + "/sub/mine.so");
  Copy(Broken("params"), p.trials + "/sub/mine.so");
  // --controller and --set controller.plugin: the current directory, not the config's folder.
  RunResult r = SimIn(p.elsewhere, "", "--config " + kTrialFromElsewhere + " --controller ./other.so --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# controller 'params' from " + p.elsewhere + "/other.so,");
  r = SimIn(p.elsewhere, "", "--config standing --controller sub/mine.so --print-config");
  EXPECT_EQ(r.rc, 1) << r.out;  // elsewhere/sub/mine.so is the create_fails copy
  EXPECT_CONTAINS(r.out, "create failed: create_fails:");
  r = SimIn(p.elsewhere, "",
            "--config " + kTrialFromElsewhere + " --set " + Quote("controller={plugin: ./other.so}") + " --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# controller 'params' from " + p.elsewhere + "/other.so,");
  // A file config's own controller section with only the plugin replaced from the command line.
  WriteText(p.trials + "/plain.yaml", "controller: {plugin: ./mine.so}\n");
  r = SimIn(p.elsewhere, "", "--config ../../trials/plain.yaml --set controller.plugin=./other.so --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# controller 'params' from " + p.elsewhere + "/other.so,");
  // The library: a value set on the command line has no base folder.
  ConfigNode root = ConfigNode::LoadFile(p.trials + "/plain.yaml");
  EXPECT_EQ(LoadTrialConfigNode(root).controller_base_dir, p.trials);
  root.Set("controller.plugin", "./other.so", "--set 'controller.plugin=./other.so'");
  EXPECT_EQ(LoadTrialConfigNode(root).controller_base_dir, "");
  // Text given in memory has no folder either.
  EXPECT_EQ(LoadTrialConfigString("controller: {plugin: ./x.so}\n", p.trials + "/plain.yaml").controller_base_dir, "");
}

// --- a bare name never comes from the current directory ---------------------------------------

TEST(PluginLookup, ABareNameIsNeverTakenFromTheCurrentDirectory) {
  const std::string dir = WorkDir("bare_name");
  // A tonic.so (that fails to create) where the user stands and next to the config.
  Copy(Broken("create_fails"), dir + "/tonic.so");
  Copy(Broken("params"), dir + "/x.so");
  WriteText(dir + "/t.yaml", "trial: {duration_s: 0.02}\ncontroller: {plugin: tonic.so}\n");
  for (const std::string& args : {std::string("--config ./t.yaml"), std::string("--config standing --controller tonic.so"),
                                  std::string("--config standing --controller tonic")}) {
    SCOPED_TRACE(args);
    const RunResult r = SimIn(dir, "", args + " --print-config");
    EXPECT_EQ(r.rc, 0) << r.out;
    EXPECT_CONTAINS(r.out, "# controller 'tonic' from " + kBuiltTonic + ",");
    EXPECT_FALSE(Contains(r.out, "create_fails")) << r.out;
  }
  // x.so without a slash is the name x, which is no plugin: never ./x.so.
  RunResult r = SimIn(dir, "", "--config standing --controller x.so --print-config");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "unknown controller 'x.so'; known: cpg, prescribed, tonic");
  EXPECT_CONTAINS(r.out, "never in the current directory: write ./x.so for a file there");
  r = SimIn(dir, "", "--describe-plugin x.so");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "write ./x.so for a file there");
  // Written with a slash it is the file.
  r = SimIn(dir, "", "--config standing --controller ./x.so --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# controller 'params' from " + dir + "/x.so,");
  // The library agrees.
  ScopedCwd cwd(dir);
  EXPECT_EQ(ResolvePlugin("tonic.so"), kBuiltTonic);
  EXPECT_CONTAINS(What<PluginError>([] { ResolvePlugin("x.so"); }), "unknown controller 'x.so'");
  EXPECT_EQ(ResolvePlugin("./x.so"), dir + "/x.so");
}

// --- SALAMANDER_PLUGIN_PATH ---------------------------------------------------------------------

TEST(PluginLookup, ARelativeSearchPathEntryIsAnError) {
  const std::string dir = WorkDir("relative_entry");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plugins", "plugins"}, {dir + "::./here", "./here"}, {".", "."}, {dir + ":sub/dir", "sub/dir"}};
  for (const auto& [value, entry] : cases) {
    SCOPED_TRACE(value);
    const RunResult r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(value), "--config standing --duration 0.01 --quiet");
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_CONTAINS(r.out, "SALAMANDER_PLUGIN_PATH: entry '" + entry + "' is a relative path");
    const RunResult l = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(value), "--list-plugins");
    EXPECT_EQ(l.rc, 1) << l.out;
    EXPECT_CONTAINS(l.out, "entry '" + entry + "'");
    ScopedEnv env("SALAMANDER_PLUGIN_PATH", value);
    EXPECT_CONTAINS(What<PluginError>([] { PluginSearchPath(); }), "entry '" + entry + "' is a relative path");
  }
  // Empty entries are skipped; a path spec does not consult the variable.
  ScopedEnv env("SALAMANDER_PLUGIN_PATH", "::" + dir + ":");
  EXPECT_EQ(PluginSearchPath().front(), dir);
  EXPECT_EQ(ResolvePlugin("tonic"), kBuiltTonic);
}

TEST(PluginLookup, ShadowingABuiltInPluginIsNoted) {
  const std::string dir = WorkDir("shadow");
  Copy(kBuiltTonic, dir + "/tonic.so");
  const std::string note = "note: controller 'tonic' is taken from SALAMANDER_PLUGIN_PATH: " + dir +
                           "/tonic.so; it shadows the built-in " + kBuiltTonic;
  RunResult r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(dir), "--config standing --duration 0.01 --quiet");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, note);
  r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(dir), "--list-plugins");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "  " + dir + "  (SALAMANDER_PLUGIN_PATH)\n");
  EXPECT_CONTAINS(r.out, "  tonic  (" + dir + "/tonic.so)  [from SALAMANDER_PLUGIN_PATH; shadows the built-in " +
                             kBuiltTonic + "]\n");
  EXPECT_CONTAINS(r.out, "  prescribed  (" + std::string(SALAMANDER_BUILD_PLUGIN_DIR) + "/prescribed.so)\n");
  r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(dir), "--describe-plugin tonic");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, note);
  {
    ScopedEnv env("SALAMANDER_PLUGIN_PATH", dir);
    PluginNote n;
    EXPECT_EQ(ResolvePlugin("tonic", "", &n), dir + "/tonic.so");
    EXPECT_EQ(n.shadowed, kBuiltTonic);
    EXPECT_EQ("note: " + n.text, note);
    EXPECT_EQ(ResolvePlugin("prescribed", "", &n), std::string(SALAMANDER_BUILD_PLUGIN_DIR) + "/prescribed.so");
    EXPECT_EQ(n.text, "");
  }
  // The built-in folder itself on the variable hides nothing.
  ScopedEnv env("SALAMANDER_PLUGIN_PATH", SALAMANDER_BUILD_PLUGIN_DIR);
  PluginNote n;
  EXPECT_EQ(ResolvePlugin("tonic", "", &n), kBuiltTonic);
  EXPECT_EQ(n.text, "");
  r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(SALAMANDER_BUILD_PLUGIN_DIR), "--config standing --duration 0.01 --quiet");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_FALSE(Contains(r.out, "note:")) << r.out;
}

TEST(PluginLookup, HelpStatesTheRulesAndListsTheFolders) {
  const std::string dir = WorkDir("help");
  const RunResult r = SimIn(dir, "SALAMANDER_PLUGIN_PATH=" + Quote(dir), "--help");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "against\nthe folder of that config file");
  EXPECT_CONTAINS(r.out, "A name is never looked up in the current directory");
  EXPECT_CONTAINS(r.out, "Plugin folders searched for a name, in order (this installation):\n  " + dir + "\n  " +
                             SALAMANDER_BUILD_PLUGIN_DIR + "\n");
}

// --- the plugins' parameter declarations ----------------------------------------------------------

TEST(PluginDecl, MalformedDeclarationsAreRefusedOnLoading) {
  struct Case {
    std::string plugin, message;
  };
  const std::vector<Case> cases = {
      {"param_min_gt_max", "parameter 1 ('gain'): range min 1 > max 0; expected min <= max"},
      {"param_duplicate", "parameter 2 ('gain'): duplicate name; an earlier parameter has the same name"},
      {"param_bad_type", "parameter 1 ('gain'): type 7; expected one of 0 (double), 1 (int), 2 (bool), 3 (string), 4 (list)"},
      {"param_bad_name", "parameter 1 ('gain.max'): name has the character '.' at byte 4; expected a name of A-Z a-z 0-9 _"},
      {"param_empty_name", "parameter 1: name is empty; expected a name of A-Z a-z 0-9 _"},
      {"param_null_name", "parameter 1: name is NULL"},
      {"param_nan_range", "parameter 1 ('phases'): range min nan, max 1; expected numbers (not NaN) with min <= max"},
      {"param_null_default", "parameter 1 ('mode'): default_value is NULL"},
      {"param_too_many", "declares 1152921504606846976 parameters; expected at most 1024"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.plugin);
    const std::string who = "controller plugin '" + Broken(c.plugin) + "': ";
    EXPECT_CONTAINS(What<PluginError>([&] { PluginController p(Broken(c.plugin), nullptr, ModelSetup()); }),
                    who + c.message);
    EXPECT_CONTAINS(What<PluginError>([&] { DescribePlugin(Broken(c.plugin)); }), who + c.message);
    for (const std::string& args : {"--describe-plugin " + Quote(Broken(c.plugin)),
                                    "--config standing --duration 0.01 --controller " + Quote(Broken(c.plugin))}) {
      const RunResult r = SimIn(SALAMANDER_TEST_WORK_DIR, "", args);
      EXPECT_EQ(r.rc, 1) << args << "\n" << r.out;
      EXPECT_CONTAINS(r.out, "salamander-sim: " + who + c.message);
    }
  }
}

// --- plugin-supplied text ---------------------------------------------------------------------

TEST(PluginText, SanitizeEscapesControlsAndInvalidUtf8) {
  EXPECT_EQ(SanitizePluginText(nullptr), "");
  EXPECT_EQ(SanitizePluginText("plain text_1.0"), "plain text_1.0");
  EXPECT_EQ(SanitizePluginText("a\x1b[31mb"), "a\\x1b[31mb");
  EXPECT_EQ(SanitizePluginText("l1\nl2\tx\r\x7f\x01"), "l1\\x0al2\\x09x\\x0d\\x7f\\x01");
  EXPECT_EQ(SanitizePluginText("Größe 5 \xe2\x82\xac \xf0\x9f\xa6\x8e"), "Größe 5 \xe2\x82\xac \xf0\x9f\xa6\x8e");  // valid UTF-8 kept
  EXPECT_EQ(SanitizePluginText("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(SanitizePluginText("\xc0\xaf"), "\\xc0\\xaf");            // overlong '/'
  EXPECT_EQ(SanitizePluginText("\xed\xa0\x80"), "\\xed\\xa0\\x80");    // a surrogate
  EXPECT_EQ(SanitizePluginText("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // past U+10FFFF
  EXPECT_EQ(SanitizePluginText("cut \xe2\x82"), "cut \\xe2\\x82");
  EXPECT_EQ(SanitizePluginText("\xe2" "a"), "\\xe2" "a");               // a lead byte, then ASCII read afresh
  EXPECT_EQ(SanitizePluginText("\xc2\x9b" "31m"), "\\xc2\\x9b" "31m");  // C1 CSI
  EXPECT_EQ(SanitizePluginText("ab\xe2\x80\xae" "cd"), "ab\\xe2\\x80\\xae" "cd");  // RIGHT-TO-LEFT OVERRIDE
  // Bounded, cut on a character boundary, with an ellipsis.
  const std::string many(5000, 'a');
  EXPECT_EQ(SanitizePluginText(many.c_str()), std::string(kMaxPluginNameBytes, 'a') + "\u2026");
  EXPECT_EQ(SanitizePluginText(many.c_str(), 10), "aaaaaaaaaa\u2026");
  EXPECT_EQ(SanitizePluginText("aaaaaaaa\x1b", 10), "aaaaaaaa\u2026");  // "\x1b" would not fit whole
  EXPECT_EQ(SanitizePluginText("aaaaaaaa\xc3\xbc\xc3\xbc", 10), "aaaaaaaa\xc3\xbc\u2026");
  EXPECT_EQ(SanitizePluginText("aaaaaaaa\xc3\xbc", 10), "aaaaaaaa\xc3\xbc");  // exactly the bound: not cut
  // A buffer the plugin filled without a NUL is read only within its size.
  const char buf[8] = {'m', 'e', 's', 's', 'a', 'g', 'e', '!'};
  EXPECT_EQ(SanitizePluginBuffer(buf, sizeof buf), "message!");
  EXPECT_EQ(SanitizePluginBuffer(buf, 3), "mes");
  const std::string long_message(4000, 'm');
  EXPECT_EQ(SanitizePluginBuffer(long_message.c_str(), long_message.size()),
            std::string(kMaxPluginMessageBytes, 'm') + "\u2026");
}

TEST(PluginText, ThePluginsStringsAreKeptEscaped) {
  PluginController c(Broken("escape_text"), nullptr, ModelSetup());
  EXPECT_EQ(c.name(), "\\x1b[31mred\\x1b[0m\\x0a\\x7f");
  EXPECT_EQ(c.version(), "1.0\\x1b[5m");
  const std::vector<PluginParamInfo> params = c.params();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].unit, "s\\x1b[2J");
  EXPECT_EQ(params[0].doc, "time \\x1b]0;pwned\\x07 of the first failing step");
  EXPECT_EQ(params[1].doc, "create() fails \\xc2\\x9b31m with an escape");
  std::vector<double> act;
  Sensors s;
  s.joint_angle_rad.assign(JointNames().size(), 0.0);
  s.joint_rate_rad_s.assign(JointNames().size(), 0.0);
  c.Step(s, act);
  const auto tel = c.Telemetry();
  ASSERT_EQ(tel.size(), 2u);
  EXPECT_EQ(tel[0].first, "phase\\x1b[31m");
  EXPECT_EQ(tel[1].first, "ok_name");
  std::string name, version, description;
  DescribePlugin(Broken("escape_text"), &name, &version, &description);
  EXPECT_EQ(name, c.name());
  EXPECT_EQ(version, c.version());
  EXPECT_EQ(description, "line one\\x0aline two \\x1b[1mbold\\x1b[0m \\xe2\\x80\\xae reversed");
  // create()'s message: escaped, and read within the buffer it filled without a NUL.
  const TrialConfig cfg = LoadTrialConfigString(
      "controller:\n  plugin: " + Broken("escape_text") + "\n  escape_text: {fail_create: true}\n", "t.yaml");
  const std::string msg =
      What<PluginError>([&] { PluginController p(ResolveTrialPlugin(cfg), &cfg.controller_section, ModelSetup()); });
  EXPECT_CONTAINS(msg, "create failed: escape_text: \\x1b[31mred\\x1b[0m failure \\xff\\xfexxxx");
  EXPECT_EQ(msg.find('\x1b'), std::string::npos) << msg;
  EXPECT_EQ(msg.compare(msg.size() - 3, 3, "\u2026"), 0) << msg;
}

void ExpectNoRawControls(const std::string& out) {
  for (size_t i = 0; i < out.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(out[i]);
    EXPECT_FALSE(c == 0x1b || c == 0x07 || c == 0x7f || c == 0xff) << "raw byte " << int(c) << " at " << i << " in\n" << out;
  }
  EXPECT_EQ(out.find("\xc2\x9b"), std::string::npos) << out;
  EXPECT_EQ(out.find("\xe2\x80\xae"), std::string::npos) << out;
}

TEST(PluginText, TheToolPrintsNoRawEscape) {
  const std::string plugin = Quote(Broken("escape_text"));
  RunResult r = SimIn(SALAMANDER_TEST_WORK_DIR, "", "--describe-plugin " + plugin);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "Parameters of plugin '\\x1b[31mred\\x1b[0m\\x0a\\x7f' 1.0\\x1b[5m (");
  EXPECT_CONTAINS(r.out, "section controller.escape_text:");
  EXPECT_CONTAINS(r.out, "| `fail_at_s` | double | s\\x1b[2J |");
  ExpectNoRawControls(r.out);
  r = SimIn(SALAMANDER_TEST_WORK_DIR, "", "--config standing --duration 0.01 --controller " + plugin);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "controller: \\x1b[31mred\\x1b[0m\\x0a\\x7f (");
  ExpectNoRawControls(r.out);
  r = SimIn(SALAMANDER_TEST_WORK_DIR, "",
            "--config standing --duration 0.01 --controller " + plugin + " --set controller.escape_text.fail_create=true");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "create failed: escape_text: \\x1b[31mred");
  ExpectNoRawControls(r.out);
}

}  // namespace
