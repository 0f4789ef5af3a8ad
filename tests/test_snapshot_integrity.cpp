// Snapshot integrity (issue 13): a snapshot records what it was taken with (the resolved trial
// config, every model value, the controller: a plugin's name, version and resolved parameters,
// another controller's name) and a resume with anything else is refused naming the part; a
// size field and a checksum refuse flipped bytes and truncations; every count read from the file
// is bounded by the bytes left. Through the library API (Trial, TrialOptions::resume_path) on
// 0.03-0.06 s trials with the tonic plugin; a refused snapshot costs a file read (it is checked
// before the simulation is built), so the flip and truncation sweeps take well under a second.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "salamander/salamander.hpp"

#ifndef TONIC_PLUGIN_PATH
#error "TONIC_PLUGIN_PATH must name the built tonic plugin"
#endif

namespace {

using namespace salamander;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_TRUE(Contains((haystack), (needle))) << "expected to find\n  " << (needle) << "\nin\n  " << (haystack)

std::string WorkFile(const std::string& name) {
  std::filesystem::create_directories(SALAMANDER_TEST_WORK_DIR);
  const std::string p = std::string(SALAMANDER_TEST_WORK_DIR) + "/" + name;
  std::filesystem::remove(p);
  return p;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

const std::string kModelFile = SALAMANDER_SOURCE_DIR "/config/model/salamander.yaml";

TrialConfig Config(double duration_s, int seed = 1) {
  return LoadTrialConfigString("trial:\n  environment: ground\n  duration_s: " + std::to_string(duration_s) +
                                   "\n  seed: " + std::to_string(seed) + "\n",
                               "snapshot_integrity.yaml");
}

ControllerSetup Setup() {
  ControllerSetup s;
  s.muscle_names = MuscleNames();
  s.joint_names = JointNames();
  s.control_step_s = 0.001;
  s.seed = 1;
  return s;
}

// The tonic plugin as standing holds it (limb pairs at 0.2), `extra` appended to its parameters.
std::unique_ptr<PluginController> Tonic(const std::string& extra = "", const std::string& path = TONIC_PLUGIN_PATH) {
  const ConfigNode params = ConfigNode::LoadString(
      extra.empty() ? "abductor: 0.2\nadductor: 0.2\nextensor: 0.2\nflexor: 0.2\n"
                    : "adductor: 0.2\nextensor: 0.2\nflexor: 0.2\n" + extra,
      "tonic parameters");
  return std::make_unique<PluginController>(path, &params, Setup());
}

// A caller's own controller: constant activations, a tick counter as its state.
class Constant : public Controller {
 public:
  explicit Constant(std::string name = "constant") : name_(std::move(name)) {}
  void Step(const Sensors&, std::vector<double>& e) override {
    for (double& a : e) a = 0.1;
    ++ticks_;
  }
  std::vector<uint8_t> SaveState() const override {
    std::vector<uint8_t> b(sizeof ticks_);
    std::memcpy(b.data(), &ticks_, sizeof ticks_);
    return b;
  }
  void RestoreState(const std::vector<uint8_t>& b) override {
    if (b.size() != sizeof ticks_) throw std::runtime_error("bad state size");
    std::memcpy(&ticks_, b.data(), sizeof ticks_);
  }
  std::string name() const override { return name_; }
  int64_t ticks_ = 0;

 private:
  std::string name_;
};

// Takes a snapshot at 0.03 s of a 0.06 s trial; returns the trial's result.
TrialResult TakeSnapshot(const std::string& path, const ModelParams& model, Controller& c) {
  TrialOptions o;
  o.snapshot_at_s = 0.03;
  o.snapshot_path = path;
  TrialResult r = RunTrial(Config(0.06), model, c, o);
  EXPECT_EQ(r.status, "ok");
  EXPECT_TRUE(std::filesystem::exists(path)) << path;
  return r;
}

// The message of resuming `snapshot` (empty if the trial could be built).
std::string ResumeError(const std::string& snapshot, const ModelParams& model, Controller& c,
                        const TrialConfig& config = Config(0.06)) {
  TrialOptions o;
  o.resume_path = snapshot;
  try {
    Trial t(config, model, c, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a runtime_error: " << e.what();
    return e.what();
  }
  return "";
}

bool SameBits(const Sample& a, const Sample& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof x[0]) == 0);
  };
  bool ok = a.utime == b.utime && a.segments.size() == b.segments.size();
  for (size_t i = 0; ok && i < a.segments.size(); ++i)
    ok = std::memcmp(&a.segments[i], &b.segments[i], sizeof(SegmentPose)) == 0;
  return ok && same(a.joint_angle_rad, b.joint_angle_rad) && same(a.joint_rate_rad_s, b.joint_rate_rad_s) &&
         same(a.activation, b.activation) && same(a.body_contact_force_N, b.body_contact_force_N) &&
         std::memcmp(&a.com_m, &b.com_m, sizeof a.com_m) == 0 &&
         std::memcmp(&a.foot_force_N, &b.foot_force_N, sizeof a.foot_force_N) == 0 &&
         std::memcmp(&a.muscle_work_J, &b.muscle_work_J, sizeof(double)) == 0;
}

// --- the file layout, as docs/decisions.md gives it (for crafting files) ---------------------

constexpr size_t kMagicSize = 21;  // "salamander-snapshot-3"

uint64_t Fnv1a64(const std::string& s, size_t begin, size_t end) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = begin; i < end; ++i) {
    h ^= static_cast<unsigned char>(s[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t U64At(const std::string& s, size_t at) {
  uint64_t v = 0;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}
void SetU64(std::string& s, size_t at, uint64_t v) { std::memcpy(&s[at], &v, sizeof v); }

// The four blocks (identity, state, controller, samples) of a snapshot file.
std::vector<std::string> Blocks(const std::string& file) {
  std::vector<std::string> blocks;
  size_t at = kMagicSize + 8;
  for (int b = 0; b < 4; ++b) {
    const uint64_t n = U64At(file, at);
    blocks.push_back(file.substr(at + 8, n));
    at += 8 + n;
  }
  EXPECT_EQ(at + 8, file.size());
  return blocks;
}

// A well-formed file (right size field and checksum) around `blocks`.
std::string Seal(const std::vector<std::string>& blocks) {
  std::string out = "salamander-snapshot-3";
  out.append(8, '\0');
  for (const std::string& b : blocks) {
    out.append(8, '\0');
    SetU64(out, out.size() - 8, b.size());
    out += b;
  }
  SetU64(out, kMagicSize, out.size() + 8);
  const uint64_t h = Fnv1a64(out, kMagicSize, out.size());
  out.append(8, '\0');
  SetU64(out, out.size() - 8, h);
  return out;
}

long MaxRssKb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// --- resuming the same run -------------------------------------------------------------------

// The snapshot resumes bit for bit, also with the plugin loaded from another file of other
// bytes (a copy with data appended): the plugin's identity is its name, version and parameters.
TEST(SnapshotIntegrity, ResumesBitIdenticallyWithAnotherCopyOfThePlugin) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("bit_identical.snap");
  auto a = Tonic();
  const TrialResult whole = RunTrial(Config(0.06), model, *a);
  auto b = Tonic();
  const TrialResult taking = TakeSnapshot(snap, model, *b);

  const std::string copy = WorkFile("tonic_copy.so");
  std::string so = ReadBytes(TONIC_PLUGIN_PATH);
  so.append(4096, '\x5a');
  WriteBytes(copy, so);
  auto c = Tonic("", copy);
  TrialOptions o;
  o.resume_path = snap;
  const TrialResult resumed = RunTrial(Config(0.06), model, *c, o);
  ASSERT_EQ(resumed.status, "ok") << resumed.diagnosis;
  ASSERT_EQ(whole.samples.size(), 13u);
  ASSERT_EQ(taking.samples.size(), whole.samples.size());
  ASSERT_EQ(resumed.samples.size(), whole.samples.size());  // the snapshot's samples, then the rest
  for (size_t i = 0; i < whole.samples.size(); ++i) {
    EXPECT_TRUE(SameBits(whole.samples[i], taking.samples[i])) << "taking, sample " << i;
    EXPECT_TRUE(SameBits(whole.samples[i], resumed.samples[i])) << "resumed, sample " << i;
  }
  EXPECT_EQ(std::memcmp(&whole.metrics.distance_m, &resumed.metrics.distance_m, sizeof(double)), 0);
}

// A caller's own controller is identified by its name(); its state travels in the snapshot.
TEST(SnapshotIntegrity, CallersControllerIsIdentifiedByItsName) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("callers.snap");
  Constant a;
  TakeSnapshot(snap, model, a);
  Constant same;
  EXPECT_EQ(ResumeError(snap, model, same), "");
  Constant other("other");
  const std::string e = ResumeError(snap, model, other);
  EXPECT_CONTAINS(e, "snapshot '" + snap + "' was taken with another controller: ");
  EXPECT_CONTAINS(e, "controller 'constant' (the caller's own: identified by its name only) in the snapshot, "
                     "controller 'other' (the caller's own: identified by its name only) in this run");
  auto tonic = Tonic();
  const std::string p = ResumeError(snap, model, *tonic);
  EXPECT_CONTAINS(p, "was taken with another controller: ");
  EXPECT_CONTAINS(p, "in the snapshot, plugin 'tonic' version 1.0.0 with parameters ");
  // The state is restored: the resumed controller counts on from the snapshot's 30 ticks.
  Constant resumed;
  TrialOptions o;
  o.resume_path = snap;
  Trial t(Config(0.06), model, resumed, o);
  EXPECT_EQ(resumed.ticks_, 30);
}

// --- another model, controller, trial config --------------------------------------------------

TEST(SnapshotIntegrity, AnotherModelIsRefusedNamingTheModel) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("model.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);

  // The model file with one value changed (trunk3's mass 5.07 g -> 5.08 g), at another path.
  std::string text = ReadBytes(kModelFile);
  const std::string from = "{name: trunk3, mass_g: 5.07,", to = "{name: trunk3, mass_g: 5.08,";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), to);
  const std::string changed = WorkFile("model_changed.yaml");
  WriteBytes(changed, text);
  auto b = Tonic();
  const std::string e = ResumeError(snap, LoadModelFile(changed), *b);
  EXPECT_CONTAINS(e, "snapshot '" + snap + "' was taken with another model: model ");
  EXPECT_CONTAINS(e, "in the snapshot, ");
  EXPECT_CONTAINS(e, "(first difference: 'segments[3].mass_kg 0.0050700000000000007' in the snapshot, "
                     "'segments[3].mass_kg 0.0050800000000000003' in this run)");
  EXPECT_FALSE(Contains(e, "controller")) << e;
  EXPECT_FALSE(Contains(e, "trial config")) << e;

  // The same values in another file (comments and layout aside) resume: values, not bytes.
  std::string same = ReadBytes(kModelFile);
  same = "# a copy with another comment\n" + same;
  const std::string copy = WorkFile("model_copy.yaml");
  WriteBytes(copy, same);
  auto c = Tonic();
  EXPECT_EQ(ResumeError(snap, LoadModelFile(copy), *c), "");
}

// Every numeric key of the model file (ModelNumericKeys), and its names and flags, is part of
// the model's identity: changing any one refuses the snapshot. The model here uses the elastic
// friction model, so that its two keys count too.
TEST(SnapshotIntegrity, EveryModelValueIsPartOfTheIdentity) {
  std::string elastic = ReadBytes(kModelFile);
  const std::string reg = "friction_model: regularised";
  ASSERT_NE(elastic.find(reg), std::string::npos);
  elastic.replace(elastic.find(reg), reg.size(),
                  "friction_model: elastic\n  friction_stiffness_N_m: 300\n  friction_damping_N_s_m: 0.3");
  const ModelParams base = LoadModel(ConfigNode::LoadString(elastic, "elastic.yaml"));
  const std::string snap = WorkFile("every_key.snap");
  Constant a;
  {
    TrialOptions o;
    o.snapshot_at_s = 0.01;
    o.snapshot_path = snap;
    ASSERT_EQ(RunTrial(Config(0.02), base, a, o).status, "ok");
  }
  Constant c;
  ASSERT_EQ(ResumeError(snap, base, c, Config(0.02)), "");

  // Sets `key` (a dotted path, "[]" = every element of a list) to `value(old)`.
  auto edited = [&](const std::string& pattern, size_t element, const std::string& value) {
    ConfigNode root = ConfigNode::LoadString(elastic, "elastic.yaml");
    const size_t list = pattern.find("[]");
    const std::string outer = list == std::string::npos ? pattern : pattern.substr(0, list);
    std::vector<std::string> parts;
    for (size_t at = 0; at <= outer.size();) {
      const size_t dot = outer.find('.', at);
      parts.push_back(outer.substr(at, dot == std::string::npos ? std::string::npos : dot - at));
      if (dot == std::string::npos) break;
      at = dot + 1;
    }
    ConfigNode node = root;
    for (size_t i = 0; i + 1 < parts.size(); ++i) node = node[parts[i]];
    if (list == std::string::npos) {
      node.Set(parts.back(), value, "test");
    } else {
      node = node[parts.back()].at(element);
      node.Set(pattern.substr(list + 3), value, "test");
    }
    return LoadModel(root);
  };
  auto value_at = [&](const std::string& pattern, size_t element) {
    ConfigNode node = ConfigNode::LoadString(elastic, "elastic.yaml");
    const size_t list = pattern.find("[]");
    std::string rest = list == std::string::npos ? pattern : pattern.substr(0, list);
    for (size_t at = 0;;) {
      const size_t dot = rest.find('.', at);
      node = node[rest.substr(at, dot == std::string::npos ? std::string::npos : dot - at)];
      if (dot == std::string::npos) break;
      at = dot + 1;
    }
    if (list != std::string::npos) node = node.at(element)[pattern.substr(list + 3)];
    return node.AsDouble();
  };
  int cases = 0;
  auto expect_refused = [&](const std::string& what, const ModelParams& m) {
    Constant r;
    const std::string e = ResumeError(snap, m, r, Config(0.02));
    EXPECT_CONTAINS(e, "was taken with another model: ") << "changing " << what;
    ++cases;
  };
  for (const NumericKey& k : ModelNumericKeys()) {
    const size_t n = k.path.find("[]") == std::string::npos ? 1 : (k.path.rfind("body.segments", 0) == 0 ? 15 : 8);
    for (size_t element : {size_t{0}, n - 1}) {
      const double old = value_at(k.path, element);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", old != 0 ? old * 1.01 : 0.5);
      SCOPED_TRACE(k.path + " element " + std::to_string(element) + " = " + buf);
      expect_refused(k.path, edited(k.path, element, buf));
      if (n == 1) break;
    }
  }
  expect_refused("friction_model", LoadModel(ConfigNode::LoadString(
                                       ReadBytes(kModelFile), "regularised.yaml")));
  expect_refused("neck_uses_trunk_row", edited("muscles.neck_uses_trunk_row", 0, "false"));
  expect_refused("legs.fore.segment", edited("legs.fore.segment", 0, "trunk3"));
  std::printf("%d model changes, each refused\n", cases);
  EXPECT_GT(cases, 70);
}

TEST(SnapshotIntegrity, OtherControllerParametersAreRefusedNamingTheController) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("controller.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);
  auto b = Tonic("abductor: 0.3\n");
  const std::string e = ResumeError(snap, model, *b);
  const std::string h0 = HashText(a->ResolvedParamsYaml()), h1 = HashText(b->ResolvedParamsYaml());
  ASSERT_NE(h0, h1);
  EXPECT_CONTAINS(e, "snapshot '" + snap + "' was taken with another controller: plugin 'tonic' version 1.0.0 with "
                     "parameters " + h0 + " in the snapshot, plugin 'tonic' version 1.0.0 with parameters " + h1 +
                     " in this run (first difference: ");
  EXPECT_CONTAINS(e, "abductor");
  EXPECT_FALSE(Contains(e, "model")) << e;
  EXPECT_FALSE(Contains(e, "trial config")) << e;
}

TEST(SnapshotIntegrity, AnotherTrialConfigIsRefusedNamingItsFirstDifference) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("config.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);
  auto b = Tonic("abductor: 0.3\n");
  const std::string e = ResumeError(snap, model, *b, Config(0.06, 2));
  // Both parts that differ are named, each with both hashes.
  EXPECT_CONTAINS(e, "snapshot '" + snap + "' was taken with another trial config and another controller: trial config ");
  EXPECT_CONTAINS(e, "(first difference: 'seed: 1' in the snapshot, 'seed: 2' in this run)");
  EXPECT_CONTAINS(e, "; plugin 'tonic' version 1.0.0 with parameters ");
}

// --- damaged files --------------------------------------------------------------------------

// Every position of the header and the checksum, and a stride over the rest, each XORed with
// one of four masks: always refused with a runtime_error naming the file, never a crash.
TEST(SnapshotIntegrity, EveryFlippedByteIsRefused) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("flip_source.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);
  const std::string good = ReadBytes(snap);
  const std::string bad = WorkFile("flipped.snap");
  std::vector<size_t> positions;
  const size_t stride = std::max<size_t>(1, good.size() / 2000);
  for (size_t i = 0; i < good.size(); ++i)
    if (i < 128 || i + 64 >= good.size() || i % stride == 0) positions.push_back(i);
  const unsigned char masks[] = {0x01, 0x80, 0xff, 0x10};
  std::map<std::string, int> kinds;
  auto tonic = Tonic();
  const TrialConfig config = Config(0.06);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  // One byte rewritten in place and put back after each case (no truncation: ext4 flushes a
  // file truncated to 0 and rewritten on close, which made each case an I/O wait).
  WriteBytes(bad, good);
  std::fstream io(bad, std::ios::binary | std::ios::in | std::ios::out);
  auto put = [&](size_t at, char byte) {
    io.seekp(static_cast<std::streamoff>(at));
    io.put(byte);
    io.flush();
    ASSERT_TRUE(io.good());
  };
  for (size_t k = 0; k < positions.size(); ++k) {
    put(positions[k], static_cast<char>(good[positions[k]] ^ masks[k % 4]));
    const std::string e = ResumeError(bad, model, *tonic, config);
    put(positions[k], good[positions[k]]);
    ASSERT_NE(e, "") << "byte " << positions[k] << " flipped: resumed";
    ASSERT_TRUE(Contains(e, "'" + bad + "'")) << e;
    const bool corrupt = Contains(e, "is corrupt: ");
    EXPECT_TRUE(corrupt || Contains(e, "is not a salamander snapshot") || Contains(e, "has format 2"))
        << "byte " << positions[k] << ": " << e;
    const size_t p = e.find("is corrupt: ") + 12;
    ++kinds[corrupt ? e.substr(p, e.find(' ', p) - p) : positions[k] < kMagicSize ? "magic" : "?"];
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("%zu flipped bytes of a %zu-byte snapshot, each refused, in %.0f ms (%.0f ms CPU):", positions.size(),
              good.size(), ms, cpu_ms);
  for (const auto& [kind, n] : kinds) std::printf(" [%s] %d", kind.c_str(), n);
  std::printf("\n");
  EXPECT_GE(positions.size(), 2000u);
  // Inside the blocks, the checksum is what catches them.
  EXPECT_GT(kinds["checksum"], 1900);
  // The untouched file still resumes.
  EXPECT_EQ(ResumeError(snap, model, *tonic), "");
}

TEST(SnapshotIntegrity, EveryTruncationIsRefused) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("truncate_source.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);
  const std::string good = ReadBytes(snap);
  const std::string bad = WorkFile("truncated.snap");
  auto tonic = Tonic();
  std::vector<size_t> lengths;
  const size_t stride = std::max<size_t>(1, good.size() / 1000);
  for (size_t n = good.size(); n-- > 0;)  // longest first: each case cuts the file shorter
    if (n < 128 || n + 64 >= good.size() || n % stride == 0) lengths.push_back(n);
  WriteBytes(bad, good);
  const TrialConfig config = Config(0.06);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (size_t n : lengths) {
    std::filesystem::resize_file(bad, n);
    const std::string e = ResumeError(bad, model, *tonic, config);
    ASSERT_NE(e, "") << "cut to " << n << " bytes: resumed";
    if (n < kMagicSize)
      EXPECT_CONTAINS(e, "'" + bad + "' is not a salamander snapshot");
    else
      EXPECT_CONTAINS(e, "snapshot '" + bad + "' is corrupt: ");
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("%zu truncations of a %zu-byte snapshot, each refused, in %.0f ms (%.0f ms CPU)\n", lengths.size(),
              good.size(), ms, cpu_ms);
  EXPECT_GE(lengths.size(), 1000u);
  // Bytes appended are refused too.
  WriteBytes(bad, good + std::string(8, '\0'));
  EXPECT_CONTAINS(ResumeError(bad, model, *tonic), "is corrupt: the file has ");
}

// A well-sealed file (right size and checksum) with a huge count or length in each kind of
// field: "corrupt" naming the block, no allocation of that size (the peak RSS stays put).
TEST(SnapshotIntegrity, HugeCountsAreCorruptWithoutAllocating) {
  const ModelParams model = LoadModelFile(kModelFile);
  const std::string snap = WorkFile("counts_source.snap");
  auto a = Tonic();
  TakeSnapshot(snap, model, *a);
  const std::vector<std::string> blocks = Blocks(ReadBytes(snap));
  ASSERT_EQ(blocks.size(), 4u);
  EXPECT_EQ(ResumeError(snap, model, *a), "");  // Seal(Blocks(file)) is the file
  EXPECT_EQ(Seal(blocks), ReadBytes(snap));

  const std::string bad = WorkFile("counts.snap");
  auto tonic = Tonic();
  const long rss0 = MaxRssKb();
  int cases = 0;
  auto check = [&](const std::string& file, const std::string& expected) {
    WriteBytes(bad, file);
    EXPECT_CONTAINS(ResumeError(bad, model, *tonic), "snapshot '" + bad + "' is corrupt: " + expected);
    ++cases;
  };
  // Block lengths in the block list (sealed after the edit).
  for (int b = 0; b < 4; ++b) {
    std::string f = Seal(blocks);
    size_t at = kMagicSize + 8;
    for (int i = 0; i < b; ++i) at += 8 + blocks[static_cast<size_t>(i)].size();
    SetU64(f, at, 1ull << 62);
    SetU64(f, f.size() - 8, Fnv1a64(f, kMagicSize, f.size() - 8));
    const char* names[] = {"identity", "state", "controller", "samples"};
    check(f, std::string(names[b]) + " block: length 4611686018427387904 exceeds the ");
  }
  // The identity's first string (the trial config's text).
  {
    std::vector<std::string> bl = blocks;
    SetU64(bl[0], 0, ~0ull);
    check(Seal(bl), "identity block: trial config length 18446744073709551615 does not fit in the ");
  }
  // The sample count, the first sample's segment count, joint angle count and touching count.
  const std::string& samples = blocks[3];
  const size_t seg_at = 8 + 8 + 8;  // count, utime, time_s
  const size_t nseg = U64At(samples, seg_at);
  ASSERT_EQ(nseg, 23u);
  const size_t joints_at = seg_at + 8 + nseg * 56;
  ASSERT_EQ(U64At(samples, joints_at), 27u);
  for (const auto& [at, expected] : std::vector<std::pair<size_t, std::string>>{
           {0, "samples block: sample count 1152921504606846976 does not fit in the "},
           {seg_at, "samples block: sample 0: segment count 1152921504606846976 does not fit in the "},
           {joints_at, "samples block: sample 0: joint angle count 1152921504606846976 does not fit in the "}}) {
    std::vector<std::string> bl = blocks;
    SetU64(bl[3], at, 1ull << 60);
    check(Seal(bl), expected);
  }
  // Counts inside the state text: the sizes the simulation has are the only ones it takes.
  for (const auto& [key, expected] : std::vector<std::pair<std::string, std::string>>{
           {"\nq ", "state block: state: q size mismatch"},
           {"\nheld ", "state block: state: held activation count mismatch"},
           {"\nanchors ", "state block: state: friction anchor count mismatch"}}) {
    std::vector<std::string> bl = blocks;
    const size_t at = bl[1].find(key);
    ASSERT_NE(at, std::string::npos) << key;
    bl[1].insert(at + key.size(), "999999999999");
    check(Seal(bl), expected);
  }
  // A sample of another shape (one joint angle fewer, the file sealed around it).
  {
    std::vector<std::string> bl = blocks;
    SetU64(bl[3], joints_at, 26);
    bl[3].erase(joints_at + 8, 8);
    check(Seal(bl), "samples block: sample 0 has 26 joint angle values, the simulation has 27");
  }
  const long grown_kb = MaxRssKb() - rss0;
  std::printf("%d crafted counts, each refused; peak RSS grew by %ld kB\n", cases, grown_kb);
  EXPECT_LT(grown_kb, 64 * 1024);
}

TEST(SnapshotIntegrity, OlderFormatsAreRefusedByName) {
  const ModelParams model = LoadModelFile(kModelFile);
  auto tonic = Tonic();
  const std::string f = WorkFile("old.snap");
  for (int format : {1, 2}) {
    WriteBytes(f, "salamander-snapshot-" + std::to_string(format) + std::string(64, '\0'));
    const std::string e = ResumeError(f, model, *tonic);
    EXPECT_CONTAINS(e, "snapshot '" + f + "' has format " + std::to_string(format) + " (");
    EXPECT_CONTAINS(e, "reads format 3: rerun the trial with --snapshot to make a new one");
  }
  WriteBytes(f, "hello");
  EXPECT_CONTAINS(ResumeError(f, model, *tonic), "'" + f + "' is not a salamander snapshot");
}

}  // namespace
