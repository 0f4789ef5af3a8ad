// salamander-sim as a process (issue 13): out-of-range flags and config values, unreadable
// config and plugin paths, outputs that clash with each other or with an input, outputs that
// cannot be written (checked before the trial; write errors after it), --snapshot-at past the
// end, the channel-prefix bound, and config names that never come from the current directory.
// Every case asserts the exit code and the message (option or file, key, value, expected).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"
#include "sim_runner.hpp"

namespace {

using salamander::testing_util::Quote;
using salamander::testing_util::RunResult;
using salamander::testing_util::Sim;
using salamander::testing_util::WorkFile;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle) << "\nin\n  " << (haystack)

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

bool Exists(const std::string& p) { return std::filesystem::exists(std::filesystem::symlink_status(p)); }

// A fresh directory in the work directory.
std::string WorkDir(const std::string& name) {
  const std::string d = std::string(SALAMANDER_TEST_WORK_DIR) + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

const std::string kStanding = SALAMANDER_SOURCE_DIR "/config/trials/standing.yaml";
const std::string kModel = SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml";
const std::string kTonic = SALAMANDER_BINARY_DIR "/plugins-out/tonic.so";

struct Case {
  std::string args, expect;
};

void ExpectExit1(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const RunResult r = Sim(c.args);
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_CONTAINS(r.out, c.expect);
    EXPECT_FALSE(Contains(r.out, "status:")) << "the trial ran:\n" << r.out;
  }
}

// --- Inputs ---------------------------------------------------------------------------------------

TEST(SimInputs, DurationsOutsideOneTickTo1e6SecondsExit1) {
  ExpectExit1({
      {"--config standing --duration 1e17",
       "--duration '1e17': key 'trial.duration_s': value 1e17 is out of range; expected a positive number up to 1e+06 (s)"},
      {"--config standing --duration 1e308", "--duration '1e308': key 'trial.duration_s': value 1e308 is out of range"},
      {"--config standing --duration 1e-9",
       "--duration '1e-9': key 'trial.duration_s': 1e-9 s is shorter than half a control step (0.001 s)"},
      {"--config standing --duration 0", "--duration '0': key 'trial.duration_s': value 0 is out of range"},
  });
  const std::string file = WorkFile("long_trial.yaml");
  WriteText(file, "trial:\n  duration_s: 1e17\n");
  ExpectExit1({{"--config " + Quote(file), file + ":2: key 'trial.duration_s': value 1e17 is out of range"}});
  // One tick is a trial: it runs and reports it.
  const std::string one_tick = WorkFile("one_tick.json");
  const RunResult r = Sim("--config standing --duration 0.001 --quiet --summary-json " + Quote(one_tick));
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(ReadText(one_tick), "\"sim_time_s\": 0.001");
}

TEST(SimInputs, SeedsAreParsedAsFullUint64) {
  ExpectExit1({
      {"--config standing --seed 18446744073709551616",
       "--seed '18446744073709551616': key 'trial.seed': value too large, found '18446744073709551616'; expected an "
       "integer from 0 to 18446744073709551615"},
      {"--config standing --seed -1", "--seed '-1': key 'trial.seed': negative value"},
      {"--config standing --seed 1.5", "--seed '1.5': key 'trial.seed': not a non-negative integer"},
      {"--config standing --seed abc", "--seed 'abc': key 'trial.seed': not a non-negative integer, found 'abc'"},
      {"--config standing --set trial.seed=x", "--set 'trial.seed=x': key 'trial.seed': not a non-negative integer"},
  });
  // 2^64-1 and 2^63-1 are two seeds: two different trials (they were one, clamped).
  const std::string a = WorkFile("seed_max.json"), b = WorkFile("seed_half.json");
  RunResult r = Sim("--config standing --duration 0.05 --quiet --seed 18446744073709551615 --summary-json " + Quote(a));
  ASSERT_EQ(r.rc, 0) << r.out;
  r = Sim("--config standing --duration 0.05 --quiet --seed 9223372036854775807 --summary-json " + Quote(b));
  ASSERT_EQ(r.rc, 0) << r.out;
  const std::string ja = ReadText(a), jb = ReadText(b);
  const auto distance = [](const std::string& j) { return j.substr(j.find("\"distance_m\""), 40); };
  EXPECT_NE(distance(ja), distance(jb));
  r = Sim("--config standing --seed 18446744073709551615 --print-config");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "seed: 18446744073709551615");
}

TEST(SimInputs, StepSettingsOutOfRangeExit1) {
  ExpectExit1({
      {"--config standing --set simulation.max_steps_per_tick=4294967297",
       "--set 'simulation.max_steps_per_tick=4294967297': key 'simulation.max_steps_per_tick': value 4294967297 is "
       "out of range; expected an integer from 1 to 1e+09"},
      {"--config standing --set simulation.max_steps_per_tick=0", "key 'simulation.max_steps_per_tick': value 0 is out of range"},
      {"--config standing --set simulation.max_steps_per_tick=-1", "key 'simulation.max_steps_per_tick': value -1 is out of range"},
      {"--config standing --set simulation.max_step_s=-1", "key 'simulation.max_step_s': value -1 is out of range"},
      {"--config standing --set simulation.fixed_step_s=-0.001", "key 'simulation.fixed_step_s': value -0.001 is out of range"},
      {"--config standing --set simulation.min_step_s=-1e-9", "key 'simulation.min_step_s': value -1e-9 is out of range"},
  });
}

TEST(SimInputs, ConfigFilesThatAreNotConfigsAreNamed) {
  const std::string dir = WorkDir("kinds");
  WriteText(dir + "/empty.yaml", "");
  {
    std::ofstream big(dir + "/big.yaml");
    big << "list:\n";
    for (int i = 0; i < 600000; ++i) big << "- 1\n";  // 2.4 MB
  }
  ASSERT_EQ(::mkfifo((dir + "/fifo.yaml").c_str(), 0600), 0);
  std::filesystem::create_directories(dir + "/folder.yaml");
  std::filesystem::create_symlink(dir + "/loop_b.yaml", dir + "/loop_a.yaml");
  std::filesystem::create_symlink(dir + "/loop_a.yaml", dir + "/loop_b.yaml");
  ExpectExit1({
      {"--config " + Quote(dir + "/empty.yaml"), "config error: " + dir + "/empty.yaml: config file is empty (no keys)"},
      {"--config " + Quote(dir + "/big.yaml"),
       "config error: " + dir + "/big.yaml: config file is 2400006 bytes; the limit is 1048576 bytes (1 MiB)"},
      {"--config " + Quote(dir + "/fifo.yaml"), dir + "/fifo.yaml: is a FIFO (named pipe), not a config file"},
      {"--config " + Quote(dir + "/folder.yaml"), dir + "/folder.yaml: is a directory, not a config file"},
      {"--config " + Quote(dir + "/loop_a.yaml"),
       dir + "/loop_a.yaml: cannot open config file: " + std::strerror(ELOOP)},
      {"--config standing --model " + Quote(dir + "/folder.yaml"), dir + "/folder.yaml: is a directory"},
      {"--config standing --model " + Quote(dir + "/empty.yaml"), dir + "/empty.yaml: config file is empty"},
      {"--config standing --controller " + Quote(dir + "/folder.yaml"),
       "controller plugin '" + dir + "/folder.yaml': is a directory; expected a shared library (.so)"},
      {"--config standing --controller " + Quote(dir + "/fifo.yaml"),
       "controller plugin '" + dir + "/fifo.yaml': is a FIFO (named pipe)"},
  });
  for (const std::string& line : {Sim("--config " + Quote(dir + "/big.yaml")).out})
    EXPECT_FALSE(Contains(line, ":0:")) << line;
}

TEST(SimInputs, ChannelPrefixIsBounded) {
  ExpectExit1({
      {"--config standing --set telemetry.channel_prefix=" + std::string(2000, 'A'),
       "key 'telemetry.channel_prefix': '" + std::string(80, 'A') + "...' is 2000 characters; expected at most 46"},
      {"--config standing --set telemetry.channel_prefix=" + std::string(47, 'A'), "is 47 characters; expected at most 46"},
      {"--config standing --set telemetry.channel_prefix=SAL-", "has a character other than A-Z a-z 0-9 _"},
  });
  // The longest prefix gives a log that reads back.
  const std::string prefix(46, 'P'), log = WorkFile("long_prefix.lcmlog");
  const RunResult r = Sim("--config standing --duration 0.02 --quiet --log " + Quote(log) +
                          " --set telemetry.channel_prefix=" + prefix);
  ASSERT_EQ(r.rc, 0) << r.out;
  const salamander::LogContents c = salamander::ReadLog(log, prefix);
  EXPECT_EQ(c.samples.size(), 5u);
  EXPECT_EQ(c.end_status, "ok");
}

// --- Files ----------------------------------------------------------------------------------------

TEST(SimFiles, AnOutputThatIsAnotherOutputOrAnInputExits1BeforeTheTrial) {
  const std::string dir = WorkDir("clash");
  const std::string config = dir + "/trial.yaml", model = dir + "/model.yaml", plugin = dir + "/tonic.so";
  std::filesystem::copy_file(kStanding, config);
  std::filesystem::copy_file(kModel, model);
  std::filesystem::copy_file(kTonic, plugin);
  const std::string config_text = ReadText(config), model_text = ReadText(model), plugin_bytes = ReadText(plugin);
  const std::string snap = dir + "/s.snap";
  ASSERT_EQ(Sim("--config " + Quote(config) + " --duration 0.02 --quiet --snapshot-at 0.01 --snapshot " + Quote(snap)).rc, 0);
  const std::string snap_bytes = ReadText(snap);
  std::filesystem::create_hard_link(config, dir + "/hardlink.yaml");
  std::filesystem::create_symlink(config, dir + "/symlink.yaml");
  const std::string base = "--config " + Quote(config) + " --duration 0.02 --quiet ";
  const std::string out = dir + "/out.json";
  ExpectExit1({
      {base + "--log " + Quote(config), "output --log '" + config + "' is the input --config '" + config + "'"},
      {base + "--log " + Quote(dir + "/hardlink.yaml"), "output --log '" + dir + "/hardlink.yaml' is the input --config"},
      {base + "--summary-json " + Quote(dir + "/symlink.yaml"), "output --summary-json '" + dir + "/symlink.yaml' is the input --config"},
      {base + "--model " + Quote(model) + " --timing-json " + Quote(model), "output --timing-json '" + model + "' is the input --model"},
      {base + "--controller " + Quote(plugin) + " --log " + Quote(plugin), "output --log '" + plugin + "' is the input controller plugin"},
      {base + "--resume " + Quote(snap) + " --log " + Quote(snap), "output --log '" + snap + "' is the input --resume"},
      {base + "--log " + Quote(out) + " --summary-json " + Quote(dir + "/../clash/./out.json"),
       "--log '" + out + "' and --summary-json '" + dir + "/../clash/./out.json' are the same file"},
      {base + "--summary-json " + Quote(out) + " --timing-json " + Quote(out), "--summary-json '" + out + "' and --timing-json '" + out + "' are the same file"},
      {base + "--log " + Quote(out) + " --snapshot-at 0.01 --snapshot " + Quote(out), "--log '" + out + "' and --snapshot '" + out + "' are the same file"},
  });
  // Nothing was written over, and the output that clashed was not created.
  EXPECT_EQ(ReadText(config), config_text);
  EXPECT_EQ(ReadText(model), model_text);
  EXPECT_EQ(ReadText(plugin), plugin_bytes);
  EXPECT_EQ(ReadText(snap), snap_bytes);
  EXPECT_FALSE(Exists(out));
  // A file:// LCM URL that writes is an output too.
  ExpectExit1({{base + "--lcm-url " + Quote("file://" + config + "?mode=w"),
                "output --lcm-url '" + config + "' is the input --config"},
               {base + "--log " + Quote(out) + " --lcm-url " + Quote("file://" + out + "?mode=w"),
                "--log '" + out + "' and --lcm-url '" + out + "' are the same file"}});
  EXPECT_EQ(ReadText(config), config_text);
  // Character devices are exempt: /dev/null may take every output at once.
  const RunResult r = Sim(base + "--log /dev/null --summary-json /dev/null --timing-json /dev/null");
  EXPECT_EQ(r.rc, 0) << r.out;
}

TEST(SimFiles, UnwritableOutputsExit1BeforeTheTrialNamingOptionAndPath) {
  const std::string dir = WorkDir("unwritable");
  const std::string log = dir + "/trial.lcmlog", file = dir + "/a_file";
  WriteText(file, "x");
  const std::string base = "--config standing --duration 0.02 --quiet --log " + Quote(log) + " ";
  ExpectExit1({
      {base + "--summary-json " + Quote(dir + "/no/such/dir/s.json"),
       "--summary-json '" + dir + "/no/such/dir/s.json': directory '" + dir + "/no/such/dir' does not exist"},
      {base + "--timing-json " + Quote(dir + "/missing/t.json"), "--timing-json '" + dir + "/missing/t.json': directory '" + dir + "/missing' does not exist"},
      {base + "--snapshot-at 0.01 --snapshot " + Quote(file + "/s.snap"), "--snapshot '" + file + "/s.snap': '" + file + "' is not a directory"},
      {base + "--summary-json " + Quote(dir), "--summary-json '" + dir + "': is a directory"},
      {"--config standing --duration 0.02 --quiet --log " + Quote(dir + "/nope/x.lcmlog"), "--log '" + dir + "/nope/x.lcmlog': directory '" + dir + "/nope' does not exist"},
  });
  EXPECT_FALSE(Exists(log)) << "the log was opened before the outputs were checked";
  if (::geteuid() != 0) {  // root writes into a mode-555 directory, so this case is for users
    const std::string ro = WorkDir("read_only");
    ::chmod(ro.c_str(), 0555);
    ExpectExit1({{base + "--summary-json " + Quote(ro + "/s.json"),
                  "--summary-json '" + ro + "/s.json': directory '" + ro + "' is not writable: " + std::strerror(EACCES)}});
    ::chmod(ro.c_str(), 0755);
  }
}

TEST(SimFiles, WriteErrorsOfEveryOutputExit1) {
  const std::string nospace = std::strerror(ENOSPC);
  for (const std::string& opt : {std::string("--timing-json"), std::string("--summary-json")}) {
    SCOPED_TRACE(opt);
    const RunResult r = Sim("--config standing --duration 0.02 --quiet " + opt + " /dev/full");
    EXPECT_EQ(r.rc, 1) << r.out;
    EXPECT_CONTAINS(r.out, "cannot write " + opt + " '/dev/full': " + nospace);
  }
  const RunResult r = Sim("--config standing --duration 0.02 --quiet --snapshot-at 0.01 --snapshot /dev/full");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_CONTAINS(r.out, "cannot write snapshot '/dev/full': " + nospace);
}

TEST(SimFiles, JsonOutputsReplaceTheFileThroughATemporaryFile) {
  const std::string dir = WorkDir("atomic");
  const std::string summary = dir + "/summary.json", keep = dir + "/old_summary.json";
  WriteText(summary, "old\n");
  ::chmod(summary.c_str(), 0640);
  std::filesystem::create_hard_link(summary, keep);
  const RunResult r = Sim("--config standing --duration 0.02 --quiet --summary-json " + Quote(summary) +
                          " --timing-json " + Quote(dir + "/timing.json"));
  ASSERT_EQ(r.rc, 0) << r.out;
  // rename() put a new file in place: the old inode (the hard link) still holds the old text.
  EXPECT_EQ(ReadText(keep), "old\n");
  EXPECT_CONTAINS(ReadText(summary), "\"status\": \"ok\"");
  EXPECT_CONTAINS(ReadText(dir + "/timing.json"), "\"trial_wall_s\"");
  struct stat st;
  ASSERT_EQ(::stat(summary.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u) << "the replaced file keeps its mode";
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_FALSE(Contains(e.path().filename().string(), ".tmp")) << "temporary file left: " << e.path();
}

TEST(SimFiles, SnapshotAtPastTheEndExits1NamingBothValues) {
  const std::string snap = WorkFile("past_end.snap");
  ExpectExit1({
      {"--config standing --duration 0.5 --quiet --snapshot-at 2 --snapshot " + Quote(snap),
       "--snapshot-at 2 s is past the trial's end (trial.duration_s 0.5 s)"},
      {"--config standing --quiet --snapshot-at 11 --snapshot " + Quote(snap), "--snapshot-at 11 s is past the trial's end (trial.duration_s 5 s)"},
      {"--config standing --duration 0.5 --quiet --snapshot-at 0 --snapshot " + Quote(snap),
       "--snapshot-at 0 s is before the end of the first control step (0.001 s)"},
      {"--config standing --duration 0.5 --quiet --snapshot-at -1 --snapshot " + Quote(snap), "--snapshot-at: expected a time >= 0 s"},
      {"--config standing --duration 0.5 --quiet --snapshot-at 1e300 --snapshot " + Quote(snap),
       "--snapshot-at 1e+300 s is past the trial's end (trial.duration_s 0.5 s)"},
  });
  EXPECT_FALSE(Exists(snap));
  // At the trial's last tick (0.0204 s rounds to tick 20 of 20) the snapshot is written.
  const RunResult r = Sim("--config standing --duration 0.02 --quiet --snapshot-at 0.0204 --snapshot " + Quote(snap));
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_TRUE(Exists(snap));
}

// --- config lookup ------------------------------------------------------------------------------

TEST(SimConfigLookup, ABareNameIgnoresTheCurrentDirectory) {
  const std::string dir = WorkDir("cwd");
  std::filesystem::create_directories(dir + "/trials");
  std::filesystem::create_directories(dir + "/model");
  const std::string evil = "trial: {duration_s: 0.01, bogus_from_cwd: 1}\n";
  for (const char* f : {"/standing", "/standing.yaml", "/trials/standing.yaml", "/model/salamander.yaml"})
    WriteText(dir + f, evil);
  const auto old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  RunResult r = Sim("--config standing --print-config");
  const RunResult as_path = Sim("--config ./standing.yaml --print-config");
  const RunResult as_yaml = Sim("--config standing.yaml --print-config");
  std::filesystem::current_path(old);
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "# trial: " + kStanding);
  EXPECT_CONTAINS(r.out, "# model: " + kModel);
  // Written as a path, it is the file in the current directory.
  EXPECT_EQ(as_path.rc, 1) << as_path.out;
  EXPECT_CONTAINS(as_path.out, "./standing.yaml:1: unknown key 'trial.bogus_from_cwd'");
  // A name written with its extension is still the name (issue 20), never the file here; the
  // file of that name here is pointed out, since it may be the one the user meant.
  EXPECT_EQ(as_yaml.rc, 0) << as_yaml.out;
  EXPECT_CONTAINS(as_yaml.out, "# trial: " + kStanding);
  EXPECT_CONTAINS(as_yaml.out, "note: --config 'standing.yaml' is the config name 'standing' (" + kStanding +
                                   "); the file standing.yaml in the current directory is not used: write "
                                   "./standing.yaml for it");
}

TEST(SimConfigLookup, ListConfigsAndTheNotFoundErrorNameTheTrials) {
  const RunResult r = Sim("--list-configs");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "walking ");
  EXPECT_CONTAINS(r.out, "Walking on ground (Harischandra et al. 2010, Fig. 6): the prescribed pattern generators");
  EXPECT_CONTAINS(r.out, "cpg-swimming ");
  EXPECT_CONTAINS(r.out, "(folders searched, in order: " SALAMANDER_SOURCE_DIR "/config");
  const RunResult bad = Sim("--config walkng --duration 0.1");
  EXPECT_EQ(bad.rc, 1) << bad.out;
  EXPECT_CONTAINS(bad.out, "config 'walkng' not found (did you mean 'walking'?); trial configs: cpg-swimming, cpg-transition, cpg-walking, "
                           "standing, swimming, swimming-turn,");
  EXPECT_CONTAINS(bad.out, "(salamander-sim --list-configs)");
}

TEST(SimConfigLookup, HelpNamesTheFoldersInOrder) {
  const RunResult r = Sim("--help");
  EXPECT_EQ(r.rc, 0) << r.out;
  EXPECT_CONTAINS(r.out, "Never in the current directory");
  EXPECT_CONTAINS(r.out, "each folder\nof SALAMANDER_CONFIG_PATH (colon-separated), the source tree's config/");
  EXPECT_CONTAINS(r.out, "Config folders searched for a name, in order (this installation):\n  " SALAMANDER_SOURCE_DIR "/config\n");
}

}  // namespace
