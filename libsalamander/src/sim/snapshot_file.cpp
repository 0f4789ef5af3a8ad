// The snapshot file of a trial, format 3 (docs/decisions.md, "Snapshot integrity (issue 13)"):
//
//   "salamander-snapshot-3"            21 bytes, the magic
//   u64 size                           of the whole file, magic and checksum included
//   4 blocks, each u64 length + bytes: identity, state, controller, samples
//   u64 checksum                       FNV-1a 64 of every byte after the magic before it
//
// Integers and doubles are in the host's byte order (little-endian on every platform we build).
// The reader trusts nothing it has not bounded: the size field against the file's size, the
// checksum before any block is looked at (any one changed byte changes FNV-1a), then every
// length and count against the bytes left in its block, so that a file made on purpose with a
// right checksum is still "corrupt", never a huge allocation or a read past the end.
#include "sim/snapshot_file.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "salamander/config.hpp"
#include "salamander/plugin_loader.hpp"

namespace salamander::snapshot {
namespace {

constexpr const char* kMagic = "salamander-snapshot-3";
constexpr size_t kMagicSize = 21;
// Earlier formats, refused by name: 1 (salamander 0.1), 2 (0.2 before issue 13's integrity).
constexpr const char* kMagicV1 = "salamander-snapshot-1";
constexpr const char* kMagicV2 = "salamander-snapshot-2";
// Magic, size field, four block lengths, checksum.
constexpr size_t kMinFileSize = kMagicSize + 8 + 4 * 8 + 8;

uint64_t Fnv1a64(const char* data, size_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

[[noreturn]] void Corrupt(const std::string& path, const std::string& what) {
  throw std::runtime_error("snapshot '" + path + "' is corrupt: " + what);
}

// --- writing ---------------------------------------------------------------------------------

template <class T>
void Put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void PutString(std::string& out, const std::string& s) {
  Put<uint64_t>(out, s.size());
  out += s;
}
void PutVec(std::string& out, const std::vector<double>& v) {
  Put<uint64_t>(out, v.size());
  for (double d : v) Put(out, d);
}

std::string PackIdentity(const Identity& id) {
  std::string out;
  for (const std::string* s : {&id.config, &id.model, &id.controller_name, &id.controller_kind, &id.plugin_version,
                               &id.plugin_params})
    PutString(out, *s);
  return out;
}

std::string PackSamples(const std::vector<Sample>& samples) {
  std::string out;
  Put<uint64_t>(out, samples.size());
  for (const Sample& s : samples) {
    Put(out, s.utime);
    Put(out, s.time_s);
    Put<uint64_t>(out, s.segments.size());
    for (const auto& p : s.segments) {
      for (double d : p.position_m) Put(out, d);
      for (double d : p.quaternion) Put(out, d);
    }
    PutVec(out, s.joint_angle_rad);
    PutVec(out, s.joint_rate_rad_s);
    for (double d : s.com_m) Put(out, d);
    for (double d : s.com_velocity_m_s) Put(out, d);
    Put(out, s.heading_rad);
    PutVec(out, s.trunk_dorsal_z);
    Put(out, s.lowest_body_z_m);
    for (double d : s.foot_force_N) Put(out, d);
    for (const auto& p : s.foot_position_m)
      for (double d : p) Put(out, d);
    for (uint8_t b : s.foot_down) Put(out, b);
    PutVec(out, s.activation);
    Put(out, s.muscle_work_J);
    Put(out, s.kinetic_energy_J);
    PutVec(out, s.body_contact_force_N);
    Put<uint64_t>(out, s.body_touching.size());
    for (uint8_t t : s.body_touching) Put(out, t);
    PutVec(out, s.immersion);
    Put(out, s.gait_period_s);
    Put(out, s.drive);
    Put(out, s.drive_threshold);
  }
  return out;
}

// The fewest bytes one packed sample takes (every list empty): a bound for the sample count.
constexpr size_t kMinSampleBytes = 8 + 8 + 8 /*segments*/ + 8 + 8 /*joints*/ + 24 + 24 + 8 + 8 /*trunk*/ + 8 + 32 +
                                   96 + 4 + 8 /*activation*/ + 8 + 8 + 8 /*contact*/ + 8 /*touching*/ +
                                   8 /*immersion*/ + 8 + 8 + 8;

// --- reading ---------------------------------------------------------------------------------

// Reads one block's bytes [pos, end) of `buf`; every read is bounded by `end`, and every error
// names the snapshot and the block.
class Reader {
 public:
  // `where` names the part in messages ("samples block").
  Reader(const std::string& buf, size_t begin, size_t end, const std::string& path, std::string where)
      : buf_(buf), pos_(begin), end_(end), path_(path), where_(std::move(where)) {}

  size_t left() const { return end_ - pos_; }
  // Skips n bytes (n <= left()); returns where they began.
  size_t Skip(size_t n) {
    const size_t at = pos_;
    pos_ += n;
    return at;
  }
  bool done() const { return pos_ == end_; }

  [[noreturn]] void Fail(const std::string& what) const { Corrupt(path_, where_ + ": " + what); }

  template <class T>
  T Get(const char* what) {
    if (left() < sizeof(T))
      Fail(std::string(what) + ": " + std::to_string(sizeof(T)) + " bytes needed, " + std::to_string(left()) + " left");
    T v;
    std::memcpy(&v, buf_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  double F64(const char* what) { return Get<double>(what); }
  // A count of elements of `elem_bytes` each: it must fit in the bytes left.
  size_t Count(size_t elem_bytes, const std::string& what, const char* noun = "count") {
    const uint64_t n = Get<uint64_t>(what.c_str());
    if (n > left() / elem_bytes)
      Fail(what + " " + noun + " " + std::to_string(n) + " does not fit in the " + std::to_string(left()) +
           " bytes left");
    return static_cast<size_t>(n);
  }
  std::string String(const std::string& what) {
    const size_t n = Count(1, what, "length");
    std::string s = buf_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<double> Vec(const std::string& what) {
    std::vector<double> v(Count(sizeof(double), what));
    for (double& d : v) d = F64(what.c_str());
    return v;
  }

 private:
  const std::string& buf_;
  size_t pos_, end_;
  const std::string& path_;
  std::string where_;
};

Identity UnpackIdentity(Reader in) {
  Identity id;
  id.config = in.String("trial config");
  id.model = in.String("model");
  id.controller_name = in.String("controller name");
  id.controller_kind = in.String("controller kind");
  id.plugin_version = in.String("plugin version");
  id.plugin_params = in.String("plugin parameters");
  if (!in.done()) in.Fail(std::to_string(in.left()) + " bytes after its last field");
  return id;
}

std::vector<Sample> UnpackSamples(Reader in) {
  const size_t n = in.Count(kMinSampleBytes, "sample");
  std::vector<Sample> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string at = "sample " + std::to_string(i) + ": ";
    Sample s;
    s.utime = in.Get<int64_t>("utime");
    s.time_s = in.F64("time");
    s.segments.resize(in.Count(7 * sizeof(double), at + "segment"));
    for (auto& p : s.segments) {
      for (double& d : p.position_m) d = in.F64("segment position");
      for (double& d : p.quaternion) d = in.F64("segment quaternion");
    }
    s.joint_angle_rad = in.Vec(at + "joint angle");
    s.joint_rate_rad_s = in.Vec(at + "joint rate");
    for (double& d : s.com_m) d = in.F64("com");
    for (double& d : s.com_velocity_m_s) d = in.F64("com velocity");
    s.heading_rad = in.F64("heading");
    s.trunk_dorsal_z = in.Vec(at + "trunk dorsal z");
    s.lowest_body_z_m = in.F64("lowest body z");
    for (double& d : s.foot_force_N) d = in.F64("foot force");
    for (auto& p : s.foot_position_m)
      for (double& d : p) d = in.F64("foot position");
    for (uint8_t& b : s.foot_down) b = in.Get<uint8_t>("foot down");
    s.activation = in.Vec(at + "activation");
    s.muscle_work_J = in.F64("muscle work");
    s.kinetic_energy_J = in.F64("kinetic energy");
    s.body_contact_force_N = in.Vec(at + "body contact force");
    s.body_touching.resize(in.Count(1, at + "body touching"));
    for (uint8_t& t : s.body_touching) t = in.Get<uint8_t>("body touching");
    s.immersion = in.Vec(at + "immersion");
    s.gait_period_s = in.F64("gait period");
    s.drive = in.F64("drive");
    s.drive_threshold = in.F64("drive threshold");
    out.push_back(std::move(s));
  }
  if (!in.done()) in.Fail(std::to_string(in.left()) + " bytes after the last sample");
  return out;
}

// --- identity messages -----------------------------------------------------------------------

// The first line where two texts differ, as " (first difference: 'a' in the snapshot, 'b' in
// this run)"; lines are cut to 100 characters.
std::string FirstDifference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ha = static_cast<bool>(std::getline(sa, la)), hb = static_cast<bool>(std::getline(sb, lb));
    if (!ha && !hb) return "";
    if (!ha) la = "(end)";
    if (!hb) lb = "(end)";
    if (la != lb) break;
  }
  auto cut = [](std::string s) {
    const size_t start = s.find_first_not_of(' ');
    s = start == std::string::npos ? "" : s.substr(start);
    return s.size() > 100 ? s.substr(0, 97) + "..." : s;
  };
  return " (first difference: '" + cut(la) + "' in the snapshot, '" + cut(lb) + "' in this run)";
}

std::string DescribeController(const Identity& id) {
  if (id.controller_kind == "plugin")
    return "plugin '" + id.controller_name + "' version " + (id.plugin_version.empty() ? "(none)" : id.plugin_version) +
           " with parameters " + HashText(id.plugin_params);
  return "controller '" + id.controller_name + "' (the caller's own: identified by its name only)";
}

}  // namespace


Identity IdentityOf(const TrialConfig& config, const ModelParams& model, const Controller& controller) {
  Identity id;
  id.config = config.root.Dump();
  id.model = ModelText(model);
  id.controller_name = controller.name();
  if (const auto* plugin = dynamic_cast<const PluginController*>(&controller)) {
    id.controller_kind = "plugin";
    id.plugin_version = plugin->version();
    id.plugin_params = plugin->ResolvedParamsYaml();
  } else {
    id.controller_kind = "library";
  }
  return id;
}

std::string Encode(const Identity& identity, const std::string& state, const std::vector<uint8_t>& controller_state,
                   const std::vector<Sample>& samples) {
  std::string out(kMagic, kMagicSize);
  Put<uint64_t>(out, 0);  // the size, filled in below
  auto block = [&](const std::string& bytes) {
    Put<uint64_t>(out, bytes.size());
    out += bytes;
  };
  block(PackIdentity(identity));
  block(state);
  block(std::string(controller_state.begin(), controller_state.end()));
  block(PackSamples(samples));
  const uint64_t size = out.size() + 8;
  std::memcpy(&out[kMagicSize], &size, sizeof size);
  Put<uint64_t>(out, Fnv1a64(out.data() + kMagicSize, out.size() - kMagicSize));
  return out;
}

Contents Decode(const std::string& bytes, const std::string& path) {
  const std::string magic = bytes.substr(0, kMagicSize);
  auto old_format = [&](int format, const char* made_by) {
    return std::runtime_error("snapshot '" + path + "' has format " + std::to_string(format) + " (" + made_by +
                              "); salamander " + LibraryVersion() +
                              " reads format 3: rerun the trial with --snapshot to make a new one");
  };
  if (magic == kMagicV1) throw old_format(1, "salamander 0.1");
  if (magic == kMagicV2) throw old_format(2, "a build before snapshot checksums");
  if (magic != kMagic) throw std::runtime_error("'" + path + "' is not a salamander snapshot");
  if (bytes.size() < kMinFileSize)
    Corrupt(path, "cut short: " + std::to_string(bytes.size()) + " bytes, a snapshot has at least " +
                      std::to_string(kMinFileSize));
  uint64_t size = 0;
  std::memcpy(&size, bytes.data() + kMagicSize, sizeof size);
  if (size != bytes.size())
    Corrupt(path, "the file has " + std::to_string(bytes.size()) + " bytes, its header says " + std::to_string(size) +
                      " (cut short or damaged)");
  const size_t body_end = bytes.size() - 8;
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body_end, sizeof stored);
  const uint64_t computed = Fnv1a64(bytes.data() + kMagicSize, body_end - kMagicSize);
  if (stored != computed)
    Corrupt(path, "checksum " + Hex(computed) + " of its " + std::to_string(body_end - kMagicSize) +
                      " bytes, stored " + Hex(stored) + " (the file was damaged)");

  // The blocks, each bounded by the bytes before the checksum.
  Reader file(bytes, kMagicSize + 8, body_end, path, "block list");
  size_t block_begin[4], block_end[4];
  const char* const names[4] = {"identity", "state", "controller", "samples"};
  for (int b = 0; b < 4; ++b) {
    const uint64_t n = file.Get<uint64_t>((std::string(names[b]) + " block length").c_str());
    if (n > file.left())
      Corrupt(path, std::string(names[b]) + " block: length " + std::to_string(n) + " exceeds the " +
                        std::to_string(file.left()) + " bytes left");
    block_begin[b] = file.Skip(static_cast<size_t>(n));
    block_end[b] = block_begin[b] + static_cast<size_t>(n);
  }
  if (!file.done()) file.Fail(std::to_string(file.left()) + " bytes after the last block");
  Contents c;
  c.identity = UnpackIdentity(Reader(bytes, block_begin[0], block_end[0], path, "identity block"));
  c.state = bytes.substr(block_begin[1], block_end[1] - block_begin[1]);
  c.controller_state.assign(bytes.begin() + static_cast<std::ptrdiff_t>(block_begin[2]),
                            bytes.begin() + static_cast<std::ptrdiff_t>(block_end[2]));
  c.samples = UnpackSamples(Reader(bytes, block_begin[3], block_end[3], path, "samples block"));
  return c;
}

Contents ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open snapshot '" + path + "'");
  // The magic first: the rest is read only from a file that starts as a snapshot (not, say,
  // all of /dev/zero).
  std::string bytes(kMagicSize, '\0');
  in.read(&bytes[0], static_cast<std::streamsize>(kMagicSize));
  bytes.resize(static_cast<size_t>(in.gcount()));
  if (bytes == kMagic) {
    std::ostringstream rest;
    rest << in.rdbuf();
    bytes += rest.str();
  }
  if (in.bad()) throw std::runtime_error("cannot read snapshot '" + path + "'");
  return Decode(bytes, path);
}

void CheckIdentity(const Identity& snap, const Identity& run, const std::string& path) {
  std::vector<std::string> parts, details;
  if (snap.config != run.config) {
    parts.push_back("trial config");
    details.push_back("trial config " + HashText(snap.config) + " in the snapshot, " + HashText(run.config) +
                      " in this run" + FirstDifference(snap.config, run.config));
  }
  if (snap.model != run.model) {
    parts.push_back("model");
    details.push_back("model " + HashText(snap.model) + " in the snapshot, " + HashText(run.model) + " in this run" +
                      FirstDifference(snap.model, run.model));
  }
  if (snap.controller_name != run.controller_name || snap.controller_kind != run.controller_kind ||
      snap.plugin_version != run.plugin_version || snap.plugin_params != run.plugin_params) {
    parts.push_back("controller");
    std::string d = DescribeController(snap) + " in the snapshot, " + DescribeController(run) + " in this run";
    if (snap.controller_kind == "plugin" && run.controller_kind == "plugin" && snap.plugin_params != run.plugin_params)
      d += FirstDifference(snap.plugin_params, run.plugin_params);
    details.push_back(d);
  }
  if (parts.empty()) return;
  std::string msg = "snapshot '" + path + "' was taken with another ";
  for (size_t i = 0; i < parts.size(); ++i)
    msg += (i == 0 ? "" : i + 1 == parts.size() ? " and another " : ", another ") + parts[i];
  msg += ": ";
  for (size_t i = 0; i < details.size(); ++i) msg += (i ? "; " : "") + details[i];
  throw std::runtime_error(msg);
}

void CheckSampleShape(const std::vector<Sample>& samples, const Sample& ref, const std::string& path) {
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    auto check = [&](const char* what, size_t n, size_t expected) {
      if (n != expected)
        Corrupt(path, "samples block: sample " + std::to_string(i) + " has " + std::to_string(n) + " " + what +
                          " values, the simulation has " + std::to_string(expected));
    };
    check("segment", s.segments.size(), ref.segments.size());
    check("joint angle", s.joint_angle_rad.size(), ref.joint_angle_rad.size());
    check("joint rate", s.joint_rate_rad_s.size(), ref.joint_rate_rad_s.size());
    check("trunk dorsal z", s.trunk_dorsal_z.size(), ref.trunk_dorsal_z.size());
    check("activation", s.activation.size(), ref.activation.size());
    check("body contact force", s.body_contact_force_N.size(), ref.body_contact_force_N.size());
    check("body touching", s.body_touching.size(), ref.body_touching.size());
    check("immersion", s.immersion.size(), ref.immersion.size());
  }
}

}  // namespace salamander::snapshot
