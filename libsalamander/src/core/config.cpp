#include "salamander/config.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace salamander {

namespace {
// Control bytes (a NUL in a --set argument, an escape sequence in a file) as \xNN, so the
// message reaches the terminal whole and harmless (what() is a C string).
std::string Printable(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 && c != '\n' && c != '\t') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else if (c == 0x7f) {
      out += "\\x7f";
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}
}  // namespace

ConfigError::ConfigError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(Printable(file + ":" + std::to_string(line) + ": " + message)),
      file_(file),
      line_(line),
      message_(message) {}

std::string ConfigError::Report() const {
  return line_ > 0 ? what() : Printable(file_ + ": " + message_);
}

namespace {

std::string FormatRangeNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string NumberRange::Describe() const {
  const std::string lo = FormatRangeNumber(min), hi = FormatRangeNumber(max);
  if (integer) return "an integer from " + (min_exclusive ? "above " + lo : lo) + " to " + hi;
  if (min_exclusive && min == 0) return "a positive number up to " + hi;
  if (min_exclusive) return "a number > " + lo + " and <= " + hi;
  return "a number from " + lo + " to " + hi;
}

namespace {

struct Origin {
  std::string source;
  int line;
};

// Checks what the node API cannot see: anchors, aliases, duplicate keys, non-finite numbers.
class StrictChecker : public YAML::EventHandler {
 public:
  explicit StrictChecker(std::string file) : file_(std::move(file)) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override {
    Value(m, "~");
    Anchor(m, a);
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override {
    Value(m, "*");
    Throw(m, "YAML aliases (*name) are not allowed; write the value out");
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                const std::string& value) override {
    Value(m, value);
    Anchor(m, a);
    std::string v = value;
    std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
    static const std::set<std::string> kNonFinite = {
        ".nan", ".inf", "+.inf", "-.inf", "nan", "inf", "+inf", "-inf", "infinity",
        "-infinity", "+infinity"};
    if (kNonFinite.count(v))
      Throw(m, "non-finite number '" + value + "' is not allowed; expected a finite number");
    char* end = nullptr;
    errno = 0;
    double d = std::strtod(value.c_str(), &end);
    if (!value.empty() && end && *end == '\0' && !std::isfinite(d))
      Throw(m, "number '" + value + "' overflows; expected a finite number");
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    Value(m, "");
    Anchor(m, a);
    stack_.push_back({false, true, {}, {}, -1});
  }
  void OnSequenceEnd() override { stack_.pop_back(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                  YAML::EmitterStyle::value) override {
    Value(m, "");
    Anchor(m, a);
    stack_.push_back({true, true, {}, {}, -1});
  }
  void OnMapEnd() override { stack_.pop_back(); }

 private:
  struct Level {
    bool is_map;
    bool expect_key;
    std::set<std::string> keys;
    std::string key;  // map: the key being read or whose value is being read
    int index;        // sequence: the element being read
  };
  void Anchor(const YAML::Mark& m, YAML::anchor_t a) {
    if (a != YAML::NullAnchor) Throw(m, "YAML anchors (&name) are not allowed; write the value out");
  }
  // Tracks key/value alternation in maps (to find duplicate keys) and the element index in
  // sequences, so that messages name the dotted key path ("body.segments[0].mass_g").
  void Value(const YAML::Mark& m, const std::string& scalar) {
    if (stack_.empty()) return;
    Level& l = stack_.back();
    if (!l.is_map) {
      ++l.index;
      return;
    }
    if (l.expect_key) {
      l.key = scalar;
      if (!l.keys.insert(scalar).second) Throw(m, "duplicate key '" + Path() + "'");
    }
    l.expect_key = !l.expect_key;
  }
  std::string Path() const {
    std::string p;
    for (const Level& l : stack_) {
      if (!l.is_map) {
        p += "[" + std::to_string(l.index) + "]";
      } else if (!l.key.empty()) {
        p += (p.empty() ? "" : ".") + l.key;
      }
    }
    return p;
  }
  [[noreturn]] void Throw(const YAML::Mark& m, const std::string& msg) {
    const std::string path = Path();
    const bool names_key = msg.rfind("duplicate key", 0) == 0;
    throw ConfigError(file_, m.line + 1, path.empty() || names_key ? msg : "key '" + path + "': " + msg);
  }
  std::string file_;
  std::vector<Level> stack_;
};

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

struct ConfigNode::Impl {
  struct Doc {
    std::string file;
    bool from_file = false;  // read by LoadFile (file is its path)
    std::map<std::string, Origin> overrides;  // dotted path -> where a --set came from
  };
  std::shared_ptr<Doc> doc;
  YAML::Node node;
  std::string path;
  int line = 1;

  std::string Child(const std::string& key) const { return path.empty() ? key : path + "." + key; }
  Origin Where() const {
    for (std::string p = path;; ) {
      auto it = doc->overrides.find(p);
      if (it != doc->overrides.end()) return it->second;
      auto dot = p.rfind('.');
      if (p.empty()) break;
      p = dot == std::string::npos ? "" : p.substr(0, dot);
      if (p.empty()) break;
    }
    return {doc->file, line};
  }
};

ConfigNode::ConfigNode() : impl_(std::make_shared<Impl>()) {
  impl_->doc = std::make_shared<Impl::Doc>();
  impl_->node = YAML::Node(YAML::NodeType::Map);
}
ConfigNode::~ConfigNode() = default;
ConfigNode::ConfigNode(const ConfigNode&) = default;
ConfigNode& ConfigNode::operator=(const ConfigNode&) = default;
ConfigNode::ConfigNode(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

namespace {

// What a path is, for a message: "a directory", "a FIFO (named pipe)", ...
const char* KindOf(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// True if the text has no YAML content: only blanks, comments and document markers.
bool HasNoContent(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    if (line.compare(b, 3, "---") == 0 && line.find_first_not_of(" \t\r", b + 3) == std::string::npos) continue;
    return false;
  }
  return true;
}

}  // namespace

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  // Opened without blocking, so a FIFO is reported instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw ConfigError(path, 0, std::string("cannot open config file: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw ConfigError(path, 0, std::string("cannot read config file: ") + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw ConfigError(path, 0, std::string("is ") + KindOf(st.st_mode) + ", not a config file (expected a YAML file)");
  }
  if (static_cast<uint64_t>(st.st_size) > kMaxConfigBytes) {
    ::close(fd);
    throw ConfigError(path, 0, "config file is " + std::to_string(st.st_size) + " bytes; the limit is " +
                                   std::to_string(kMaxConfigBytes) + " bytes (1 MiB)");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw ConfigError(path, 0, std::string("cannot read config file: ") + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > kMaxConfigBytes) {  // the file grew while we read it
      ::close(fd);
      throw ConfigError(path, 0, "config file is larger than the limit of " + std::to_string(kMaxConfigBytes) +
                                     " bytes (1 MiB)");
    }
  }
  ::close(fd);
  if (HasNoContent(text))
    throw ConfigError(path, 0, "config file is empty (no keys); expected a YAML map of keys");
  ConfigNode root = LoadString(text, path);
  root.impl_->doc->from_file = true;
  return root;
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(source, 0, "config text is " + std::to_string(text.size()) + " bytes; the limit is " +
                                     std::to_string(kMaxConfigBytes) + " bytes (1 MiB)");
  try {
    {
      std::stringstream ss(text);
      YAML::Parser parser(ss);
      StrictChecker checker(source);
      int docs = 0;
      while (parser.HandleNextDocument(checker)) {
        if (++docs > 1) throw ConfigError(source, 1, "more than one YAML document");
      }
    }
    auto impl = std::make_shared<Impl>();
    impl->doc = std::make_shared<Impl::Doc>();
    impl->doc->file = source;
    impl->node = YAML::Load(text);
    if (!impl->node.IsDefined() || impl->node.IsNull()) impl->node = YAML::Node(YAML::NodeType::Map);
    if (!impl->node.IsMap()) throw ConfigError(source, 1, "expected a map of keys at the top level");
    impl->line = 1;
    return ConfigNode(impl);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
}

bool ConfigNode::IsMap() const { return impl_->node.IsMap(); }
bool ConfigNode::IsSequence() const { return impl_->node.IsSequence(); }
bool ConfigNode::IsScalar() const { return impl_->node.IsScalar(); }
bool ConfigNode::IsNull() const { return !impl_->node.IsDefined() || impl_->node.IsNull(); }

bool ConfigNode::Has(const std::string& key) const {
  return impl_->node.IsMap() && impl_->node[key].IsDefined();
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (!impl_->node.IsMap()) Fail("'" + impl_->path + "' must be a map to have key '" + key + "'");
  YAML::Node child = impl_->node[key];
  if (!child.IsDefined()) {
    std::string where = impl_->path.empty() ? "the top level" : "'" + impl_->path + "'";
    Fail("missing key '" + impl_->Child(key) + "' in " + where);
  }
  auto impl = std::make_shared<Impl>();
  impl->doc = impl_->doc;
  impl->node = child;
  impl->path = impl_->Child(key);
  // The key's own line: a block map's or list's value node starts on the line below it.
  int line = child.Mark().line;
  for (auto it = impl_->node.begin(); it != impl_->node.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      if (it->first.Mark().line >= 0) line = it->first.Mark().line;
      break;
    }
  impl->line = line >= 0 ? line + 1 : impl_->line;
  return ConfigNode(impl);
}

ConfigNode ConfigNode::at(size_t i) const {
  if (!impl_->node.IsSequence()) Fail("'" + impl_->path + "' must be a list");
  if (i >= impl_->node.size()) Fail("'" + impl_->path + "' has no element " + std::to_string(i));
  auto impl = std::make_shared<Impl>();
  impl->doc = impl_->doc;
  impl->node = impl_->node[i];
  impl->path = impl_->path + "[" + std::to_string(i) + "]";
  impl->line = impl->node.Mark().line >= 0 ? impl->node.Mark().line + 1 : impl_->line;
  return ConfigNode(impl);
}

size_t ConfigNode::size() const { return impl_->node.size(); }

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!impl_->node.IsMap()) return keys;
  for (auto it = impl_->node.begin(); it != impl_->node.end(); ++it) {
    if (!it->first.IsScalar()) {
      const int line = it->first.Mark().line >= 0 ? it->first.Mark().line + 1 : impl_->line;
      throw ConfigError(impl_->Where().source, line,
                        "a key in '" + impl_->path + "' is a list or map; keys must be plain names");
    }
    keys.push_back(it->first.Scalar());
  }
  return keys;
}

std::string ConfigNode::Text() const {
  return impl_->node.IsScalar() ? impl_->node.Scalar() : std::string();
}

double ConfigNode::AsDouble() const {
  if (!impl_->node.IsScalar())
    Fail("key '" + impl_->path + "': expected a number, found a " +
         (impl_->node.IsMap() ? "map" : impl_->node.IsSequence() ? "list" : "null"));
  const std::string& s = impl_->node.Scalar();
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0')
    Fail("key '" + impl_->path + "': expected a number, found '" + s + "'");
  if (!std::isfinite(v)) Fail("key '" + impl_->path + "': expected a finite number, found '" + s + "'");
  return v;
}

double ConfigNode::AsDouble(double min, double max) const {
  double v = AsDouble();
  if (v < min || v > max) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "': value %s is out of range; expected %g to %g",
                  Text().c_str(), min, max);
    Fail("key '" + impl_->path + buf);
  }
  return v;
}

int64_t ConfigNode::AsInt() const {
  if (!impl_->node.IsScalar()) Fail("key '" + impl_->path + "': expected an integer");
  const std::string& s = impl_->node.Scalar();
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE)
    Fail("key '" + impl_->path + "': expected an integer, found '" + s + "'");
  return v;
}

double ConfigNode::AsNumber(const NumberRange& range, const std::string& unit) const {
  const double v = range.integer ? static_cast<double>(AsInt()) : AsDouble();
  if (!range.Contains(v))
    Fail("key '" + impl_->path + "': value " + Text() + " is out of range; expected " + range.Describe() +
         (unit.empty() ? "" : " (" + unit + ")"));
  return v;
}

uint64_t ConfigNode::AsUint64() const {
  const std::string s = impl_->node.IsScalar() ? impl_->node.Scalar() : "";
  const auto bad = [&](const std::string& why) {
    Fail("key '" + impl_->path + "': " + why + ", found '" + s +
         "'; expected an integer from 0 to 18446744073709551615");
  };
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
    bad(s.size() > 0 && s[0] == '-' ? "negative value" : "not a non-negative integer");
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno == ERANGE || *end != '\0') bad("value too large");
  return static_cast<uint64_t>(v);
}

bool ConfigNode::AsBool() const {
  const std::string s = impl_->node.IsScalar() ? impl_->node.Scalar() : "";
  if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  Fail("key '" + impl_->path + "': expected true or false, found '" + s + "'");
}

std::string ConfigNode::AsString() const {
  if (!impl_->node.IsScalar()) Fail("key '" + impl_->path + "': expected text");
  return impl_->node.Scalar();
}

std::vector<double> ConfigNode::AsDoubles() const {
  if (!impl_->node.IsSequence()) Fail("key '" + impl_->path + "': expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < size(); ++i) out.push_back(at(i).AsDouble());
  return out;
}

namespace {
std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

double ConfigNode::GetDouble(const std::string& key, double fallback) const {
  if (Has(key)) return (*this)[key].AsDouble();
  impl_->node[key] = FormatDouble(fallback);
  return fallback;
}
int64_t ConfigNode::GetInt(const std::string& key, int64_t fallback) const {
  if (Has(key)) return (*this)[key].AsInt();
  impl_->node[key] = std::to_string(fallback);
  return fallback;
}
bool ConfigNode::GetBool(const std::string& key, bool fallback) const {
  if (Has(key)) return (*this)[key].AsBool();
  impl_->node[key] = fallback ? "true" : "false";
  return fallback;
}
std::string ConfigNode::GetString(const std::string& key, const std::string& fallback) const {
  if (Has(key)) return (*this)[key].AsString();
  impl_->node[key] = fallback;
  return fallback;
}

std::vector<std::string> ClosestNames(const std::string& given, const std::vector<std::string>& known, size_t max) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  const std::string g = lower(given);
  const size_t limit = std::max<size_t>(1, g.size() / 3);
  std::vector<std::pair<size_t, std::string>> scored;
  std::vector<size_t> prev2, prev, cur;
  for (const std::string& name : known) {
    if (name == given) continue;  // the name itself (a case-only difference is a suggestion)
    const std::string k = lower(name);
    // Edit distance with adjacent transpositions (optimal string alignment: "cgp" is one step
    // from "cpg"), three rows.
    prev2.assign(k.size() + 1, 0);
    prev.resize(k.size() + 1);
    cur.resize(k.size() + 1);
    for (size_t j = 0; j <= k.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= g.size(); ++i) {
      cur[0] = i;
      for (size_t j = 1; j <= k.size(); ++j) {
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (g[i - 1] == k[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && g[i - 1] == k[j - 2] && g[i - 2] == k[j - 1]) cur[j] = std::min(cur[j], prev2[j - 2] + 1);
      }
      prev2 = prev;
      std::swap(prev, cur);
    }
    const size_t d = prev[k.size()];
    if (d <= limit && d < g.size()) scored.emplace_back(d, name);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (const auto& [d, name] : scored) {
    if (out.size() == max) break;
    if (std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  }
  return out;
}

std::string DidYouMean(const std::string& given, const std::vector<std::string>& known) {
  const std::vector<std::string> c = ClosestNames(given, known);
  if (c.empty()) return "";
  std::string s = " (did you mean ";
  for (size_t i = 0; i < c.size(); ++i) s += (i == 0 ? "" : i + 1 == c.size() ? " or " : ", ") + ("'" + c[i] + "'");
  return s + "?)";
}

void ConfigNode::CheckKeys(const std::vector<std::string>& allowed) const {
  if (!impl_->node.IsMap()) Fail("'" + impl_->path + "' must be a map");
  for (const std::string& k : Keys()) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      ConfigNode child = (*this)[k];
      std::string where = impl_->path.empty() ? "at the top level" : "in '" + impl_->path + "'";
      child.Fail("unknown key '" + child.path() + "' " + where + DidYouMean(k, allowed) + "; known keys: " +
                 Join(allowed));
    }
  }
}

void ConfigNode::Fail(const std::string& message) const {
  Origin o = impl_->Where();
  throw ConfigError(o.source, o.line, message);
}

const std::string& ConfigNode::file() const { return impl_->doc->file; }
bool ConfigNode::from_file() const { return impl_->doc->from_file; }
int ConfigNode::line() const { return impl_->Where().line; }
const std::string& ConfigNode::path() const { return impl_->path; }
std::string ConfigNode::where() const {
  Origin o = impl_->Where();
  return o.source + ":" + std::to_string(o.line);
}

std::string ConfigNode::Dump() const {
  YAML::Emitter out;
  out << impl_->node;
  return std::string(out.c_str()) + "\n";
}

void ConfigNode::Set(const std::string& dotted_key, const std::string& value_text,
                     const std::string& source) {
  if (dotted_key.empty()) throw ConfigError(source, 0, "empty key");
  YAML::Node value;
  try {
    std::stringstream ss(value_text);
    YAML::Parser parser(ss);
    StrictChecker checker(source);
    int docs = 0;
    while (parser.HandleNextDocument(checker))
      if (++docs > 1) throw ConfigError(source, 0, "value '" + value_text + "' of '" + dotted_key +
                                                       "' is not a single YAML value");
    value = YAML::Load(value_text);
  } catch (const ConfigError& e) {
    throw ConfigError(source, 0, "value '" + value_text + "' of '" + dotted_key + "': " + e.message());
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, 0, "value '" + value_text + "' of '" + dotted_key +
                                     "' is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ks(dotted_key);
  for (std::string p; std::getline(ks, p, '.');) {
    if (p.empty()) throw ConfigError(source, 0, "malformed key '" + dotted_key + "'");
    parts.push_back(p);
  }
  std::vector<YAML::Node> chain{impl_->node};
  std::string path = impl_->path;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    path = path.empty() ? parts[i] : path + "." + parts[i];
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
      impl_->doc->overrides[path] = {source, 0};  // a map that exists only through this --set
    } else if (!next.IsMap()) {
      throw ConfigError(source, 0, "cannot set '" + dotted_key + "': '" + path + "' is not a map");
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  std::string full = impl_->path.empty() ? dotted_key : impl_->path + "." + dotted_key;
  impl_->doc->overrides[full] = {source, 0};
}

std::pair<std::string, std::string> ParseSetArgument(const std::string& arg,
                                                     const std::string& source) {
  auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 > arg.size())
    throw ConfigError(source, 0, "expected key=value, found '" + arg + "'");
  std::string key = arg.substr(0, eq);
  std::string value = arg.substr(eq + 1);
  if (value.empty()) throw ConfigError(source, 0, "empty value in '" + arg + "'");
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-'))
      throw ConfigError(source, 0, "malformed key '" + key + "' in '" + arg + "'");
  return {key, value};
}

std::string HashText(const std::string& text) {
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace salamander
