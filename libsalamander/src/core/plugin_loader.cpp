#include "salamander/plugin_loader.hpp"

#include <dirent.h>
#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <set>
#include <sstream>
#include <type_traits>

#include "salamander/plugin_api.h"
#include "salamander/trial.hpp"

#include "core/paths.hpp"
#include "core/plugin_guard.hpp"

namespace salamander {
using internal::Dirname;
using internal::IsFile;
using internal::ThisLibrary;
namespace {

std::string Join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}
const char* TypeName(salamander_param_type t) {
  switch (t) {
    case SALAMANDER_PARAM_DOUBLE: return "double";
    case SALAMANDER_PARAM_INT: return "int";
    case SALAMANDER_PARAM_BOOL: return "bool";
    case SALAMANDER_PARAM_STRING: return "string";
    case SALAMANDER_PARAM_LIST: return "list";
  }
  return "?";
}

}  // namespace

namespace {

constexpr const char* kPluginPathVar = "SALAMANDER_PLUGIN_PATH";

// The entries of SALAMANDER_PLUGIN_PATH (empty ones skipped). A relative entry is refused: it
// would name a folder under wherever the user stands (issue 13).
std::vector<std::string> EnvPluginDirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(kPluginPathVar)) {
    std::stringstream ss(env);
    for (std::string d; std::getline(ss, d, ':');) {
      if (d.empty()) continue;
      if (d[0] != '/')
        throw PluginError(std::string(kPluginPathVar) + ": entry '" + SanitizePluginText(d.c_str(), 4096) +
                          "' is a relative path; every entry must be an absolute folder (starting with /), "
                          "so that a plugin name never depends on the current directory");
      dirs.push_back(d);
    }
  }
  return dirs;
}

bool EndsWithSo(const std::string& s) { return s.size() > 3 && s.compare(s.size() - 3, 3, ".so") == 0; }

std::string RealPath(const std::string& p) {
  char buf[PATH_MAX];
  return realpath(p.c_str(), buf) ? std::string(buf) : p;
}

// The path must be a regular file (after symlinks); else a PluginError "WHO: what it is".
void CheckPluginFile(const std::string& path, const std::string& who) {
  if (IsFile(path)) return;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0)
    throw PluginError(who + ": " + (errno == ENOENT ? std::string("file not found") : std::strerror(errno)));
  throw PluginError(who + ": is " +
                    (S_ISDIR(st.st_mode)    ? "a directory"
                     : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                                            : "not a regular file") +
                    "; expected a shared library (.so)");
}

std::string JoinSanitized(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + SanitizePluginText(v[i].c_str());
  return s;
}

}  // namespace

std::vector<std::string> BuiltinPluginDirs() {
  std::vector<std::string> dirs;
  const std::string lib = ThisLibrary();
  // The build tree counts only for a library running from that build tree.
  if (!lib.empty() && Dirname(lib) == SALAMANDER_BUILD_LIB_DIR) dirs.push_back(SALAMANDER_BUILD_PLUGIN_DIR);
  if (!lib.empty()) {
    // <prefix>/lib/libsalamander.so -> <prefix>/lib/salamander/plugins
    std::string prefix = Dirname(Dirname(lib));
    dirs.push_back(prefix + "/" + SALAMANDER_INSTALL_PLUGIN_SUBDIR);
  }
  return dirs;
}

std::vector<std::string> PluginSearchPath() {
  std::vector<std::string> dirs = EnvPluginDirs();
  for (auto& d : BuiltinPluginDirs()) dirs.push_back(std::move(d));
  return dirs;
}

std::vector<std::string> KnownPlugins() {
  std::set<std::string> names;
  for (const auto& d : PluginSearchPath()) {
    DIR* dir = opendir(d.c_str());
    if (!dir) continue;
    while (dirent* e = readdir(dir)) {
      std::string n = e->d_name;
      if (EndsWithSo(n)) names.insert(n.substr(0, n.size() - 3));
    }
    closedir(dir);
  }
  return {names.begin(), names.end()};
}

std::string ResolvePlugin(const std::string& spec, const std::string& base_dir, PluginNote* note) {
  if (note) *note = PluginNote{};
  if (spec.empty()) throw PluginError("no controller plugin given; known: " + JoinSanitized(KnownPlugins()));
  if (spec.find('/') != std::string::npos) {
    // A path: absolute as is; relative against base_dir (a config file's folder) or the
    // current directory. Checked here, before anything is loaded.
    const bool joined = spec[0] != '/' && !base_dir.empty();
    const std::string path = joined ? base_dir + "/" + spec : spec;
    CheckPluginFile(path, joined ? "controller plugin '" + path + "' ('" + spec +
                                       "' in a config file, taken against the file's folder)"
                                 : "controller plugin '" + spec + "'");
    return RealPath(path);
  }
  // A name: only the plugin folders, never the current directory. "x.so" is the name "x".
  const std::string name = EndsWithSo(spec) ? spec.substr(0, spec.size() - 3) : spec;
  const std::string file = name + ".so";
  const std::vector<std::string> env_dirs = EnvPluginDirs();
  const std::vector<std::string> builtin = BuiltinPluginDirs();
  std::vector<std::string> tried;
  for (size_t i = 0; i < env_dirs.size() + builtin.size(); ++i) {
    const bool from_env = i < env_dirs.size();
    const std::string& d = from_env ? env_dirs[i] : builtin[i - env_dirs.size()];
    const std::string p = d + "/" + file;
    if (!IsFile(p)) {
      tried.push_back(d);
      continue;
    }
    const std::string found = RealPath(p);
    if (from_env && note) {
      for (const auto& b : builtin) {
        const std::string bp = b + "/" + file;
        if (IsFile(bp) && RealPath(bp) != found) {
          note->shadowed = RealPath(bp);
          note->text = "controller '" + name + "' is taken from " + kPluginPathVar + ": " + found +
                       "; it shadows the built-in " + note->shadowed;
          break;
        }
      }
    }
    return found;
  }
  const std::vector<std::string> known = KnownPlugins();
  throw PluginError("unknown controller '" + spec + "'" + SanitizePluginText(DidYouMean(spec, known).c_str()) + "; known: " +
                    JoinSanitized(known) +
                    " (searched: " + Join(tried, ":") +
                    "). A name is looked up only in these folders, never in the current directory: "
                    "write ./" + file + " for a file there");
}

std::string ResolveTrialPlugin(const TrialConfig& cfg, PluginNote* note) {
  return ResolvePlugin(cfg.controller, cfg.controller_base_dir, note);
}

// --- plugin text ------------------------------------------------------------------------------

namespace {

// The length of the valid UTF-8 character at text[i] (i < n), 0 if it is not one: overlong
// forms, surrogates, code points past U+10FFFF and cut sequences are invalid. *cp: its value.
size_t Utf8Char(const unsigned char* text, size_t i, size_t n, uint32_t* cp) {
  const unsigned char c = text[i];
  if (c < 0x80) {
    *cp = c;
    return 1;
  }
  const size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
  if (len == 0) return 0;
  uint32_t v = c & (len == 2 ? 0x1fu : len == 3 ? 0x0fu : 0x07u);
  for (size_t k = 1; k < len; ++k) {
    if (i + k >= n || (text[i + k] & 0xc0) != 0x80) return 0;
    v = (v << 6) | (text[i + k] & 0x3fu);
  }
  if ((len == 3 && v < 0x800) || (len == 4 && (v < 0x10000 || v > 0x10ffff)) || (v >= 0xd800 && v <= 0xdfff))
    return 0;
  *cp = v;
  return len;
}

// Characters that steer a terminal or reorder what it shows: C0 controls (newline and tab
// included), DEL, the C1 controls (U+009B is CSI on some terminals) and the bidirectional
// formatting characters.
bool IsControl(uint32_t cp) {
  return cp < 0x20 || (cp >= 0x7f && cp <= 0x9f) || cp == 0x61c || cp == 0x200e || cp == 0x200f ||
         (cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069);
}

// Appends the sanitised form of text[0, n) (up to a NUL) to out, keeping out at most max_bytes;
// returns false when it had to cut. Reads at most about max_bytes input bytes: every input byte
// gives at least one output byte.
bool AppendSanitized(std::string& out, const unsigned char* text, size_t n, size_t max_bytes) {
  static const char kHex[] = "0123456789abcdef";
  size_t i = 0;
  while (i < n && text[i]) {
    uint32_t cp = 0;
    size_t len = Utf8Char(text, i, n, &cp);
    // An invalid sequence is escaped from its lead byte alone (what follows is read afresh); a
    // control character as all its bytes.
    const bool escape = len == 0 || IsControl(cp);
    if (len == 0) len = 1;
    if (out.size() + (escape ? 4 * len : len) > max_bytes) return false;
    for (size_t k = 0; k < len; ++k) {
      if (escape) {
        out += "\\x";
        out += kHex[text[i + k] >> 4];
        out += kHex[text[i + k] & 15];
      } else {
        out += static_cast<char>(text[i + k]);
      }
    }
    i += len;
  }
  return true;
}

}  // namespace

std::string SanitizePluginText(const char* text, size_t max_bytes) {
  if (!text) return "";
  std::string out;
  if (!AppendSanitized(out, reinterpret_cast<const unsigned char*>(text), static_cast<size_t>(-1), max_bytes))
    out += "\u2026";
  return out;
}

std::string SanitizePluginBuffer(const char* buf, size_t buf_size) {
  if (!buf) return "";
  std::string out;
  if (!AppendSanitized(out, reinterpret_cast<const unsigned char*>(buf), buf_size, kMaxPluginMessageBytes))
    out += "\u2026";
  return out;
}

struct PluginController::Impl {
  std::string path;
  int site = 0;  // the plugin guard's name for it (core/plugin_guard.hpp)
  void* handle = nullptr;
  const salamander_plugin* table = nullptr;
  void* instance = nullptr;
  size_t num_muscles = 0, num_joints = 0;
  std::vector<std::string> muscle_names;
  // Parameter storage kept alive for create().
  std::vector<salamander_param_value> values;
  std::vector<std::string> texts;
  std::vector<std::vector<double>> lists;
  std::string resolved_yaml;
  std::vector<double> out;
  mutable std::vector<const char*> tel_names;
  mutable std::vector<double> tel_values;
  // The plugin's strings as the host keeps them: sanitised copies (issue 13).
  std::string name, version;
  std::vector<PluginParamInfo> infos;
  uint32_t abi = SALAMANDER_PLUGIN_ABI_VERSION;  // the plugin's: sensors layout, gait()

  std::string Who() const { return "controller plugin '" + path + "'"; }
  [[noreturn]] void Fail(const std::string& what, double t) const {
    char buf[64];
    std::snprintf(buf, sizeof buf, " at t=%.6f s", t);
    throw ControllerError(Who() + ": " + what + buf);
  }
};

namespace {

// Reads `n` bytes at `offset` of fd; false if the file is shorter.
bool ReadAt(int fd, uint64_t offset, void* out, size_t n) {
  return pread(fd, out, n, static_cast<off_t>(offset)) == static_cast<ssize_t>(n);
}

// The ELF's header tables and loadable segments must lie inside the file: dlopen() maps a
// truncated plugin and the first touch of a page past its end is a SIGBUS that kills the host
// (issue 13). Files that are not ELF are left to dlopen(), whose message says so.
template <class Ehdr, class Phdr>
void CheckElfExtents(int fd, uint64_t size, const std::string& who) {
  Ehdr eh;
  if (!ReadAt(fd, 0, &eh, sizeof eh))
    throw PluginError(who + ": the file is truncated: " + std::to_string(size) + " bytes, shorter than its ELF header (" +
                      std::to_string(sizeof eh) + " bytes); rebuild or reinstall the plugin");
  auto fail = [&](const std::string& what, uint64_t end) {
    throw PluginError(who + ": the file is truncated or corrupt: it is " + std::to_string(size) + " bytes, but its " +
                      what + " ends at byte " + std::to_string(end) + "; rebuild or reinstall the plugin");
  };
  const uint64_t ph_end = uint64_t{eh.e_phoff} + uint64_t{eh.e_phnum} * eh.e_phentsize;
  if (eh.e_phentsize != sizeof(Phdr) && eh.e_phnum > 0)
    throw PluginError(who + ": corrupt ELF: program header entries of " + std::to_string(eh.e_phentsize) +
                      " bytes, expected " + std::to_string(sizeof(Phdr)));
  if (ph_end > size) fail("program header table", ph_end);
  if (eh.e_shoff != 0) {
    const uint64_t sh_end = uint64_t{eh.e_shoff} + uint64_t{eh.e_shnum} * eh.e_shentsize;
    if (sh_end > size) fail("section header table", sh_end);
  }
  for (unsigned k = 0; k < eh.e_phnum; ++k) {
    Phdr ph;
    if (!ReadAt(fd, eh.e_phoff + uint64_t{k} * sizeof ph, &ph, sizeof ph)) fail("program header table", ph_end);
    if (ph.p_type != PT_LOAD && ph.p_type != PT_DYNAMIC) continue;
    const uint64_t end = uint64_t{ph.p_offset} + ph.p_filesz;
    if (end > size) fail(std::string(ph.p_type == PT_LOAD ? "loadable segment " : "dynamic segment ") + std::to_string(k), end);
  }
}

void CheckElfFile(const std::string& path, const std::string& who) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // dlopen() reports it
  struct stat st {};
  unsigned char ident[EI_NIDENT] = {};
  try {
    if (fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ReadAt(fd, 0, ident, sizeof ident) &&
        std::memcmp(ident, ELFMAG, SELFMAG) == 0) {
      const uint64_t size = static_cast<uint64_t>(st.st_size);
      if (ident[EI_CLASS] == ELFCLASS64)
        CheckElfExtents<Elf64_Ehdr, Elf64_Phdr>(fd, size, who);
      else if (ident[EI_CLASS] == ELFCLASS32)
        CheckElfExtents<Elf32_Ehdr, Elf32_Phdr>(fd, size, who);
    }
  } catch (...) {
    close(fd);
    throw;
  }
  close(fd);
}

std::string FormatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// The plugin's own parameter declarations (issue 13): a bounded count; every name non-empty,
// made of A-Z a-z 0-9 _ and unique; a known type; for numbers and lists min and max not NaN and
// min <= max; a default given. @throws PluginError naming the plugin, the parameter (index and
// name) and what was found against what was expected.
void CheckParamDecls(const salamander_plugin* t, const std::string& who) {
  if (t->num_params > kMaxPluginParams)
    throw PluginError(who + ": declares " + std::to_string(t->num_params) + " parameters; expected at most " +
                      std::to_string(kMaxPluginParams));
  std::set<std::string> seen;
  for (size_t i = 0; i < t->num_params; ++i) {
    const salamander_param_decl& p = t->params[i];
    const std::string at = who + ": parameter " + std::to_string(i);
    if (!p.name) throw PluginError(at + ": name is NULL; expected a name of A-Z a-z 0-9 _");
    const std::string shown = SanitizePluginText(p.name, 80);
    if (!p.name[0]) throw PluginError(at + ": name is empty; expected a name of A-Z a-z 0-9 _");
    const size_t n = strnlen(p.name, kMaxPluginNameBytes + 1);
    if (n > kMaxPluginNameBytes)
      throw PluginError(at + " ('" + shown + "'): name is longer than " + std::to_string(kMaxPluginNameBytes) +
                        " bytes");
    for (size_t k = 0; k < n; ++k) {
      const char c = p.name[k];
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
        throw PluginError(at + " ('" + shown + "'): name has the character '" +
                          SanitizePluginText(std::string(1, c).c_str()) + "' at byte " + std::to_string(k) +
                          "; expected a name of A-Z a-z 0-9 _ (it is a config key)");
    }
    const std::string name(p.name, n);
    const std::string id = at + " ('" + name + "')";
    if (!seen.insert(name).second)
      throw PluginError(id + ": duplicate name; an earlier parameter has the same name");
    std::underlying_type_t<salamander_param_type> type{};
    std::memcpy(&type, &p.type, sizeof type);  // any bit pattern, without reading a bad enum value
    const long long type_value = static_cast<long long>(type);
    if (type_value < SALAMANDER_PARAM_DOUBLE || type_value > SALAMANDER_PARAM_LIST)
      throw PluginError(id + ": type " + std::to_string(type_value) +
                        "; expected one of 0 (double), 1 (int), 2 (bool), 3 (string), 4 (list)");
    if (type == SALAMANDER_PARAM_DOUBLE || type == SALAMANDER_PARAM_INT || type == SALAMANDER_PARAM_LIST) {
      if (std::isnan(p.min) || std::isnan(p.max))
        throw PluginError(id + ": range min " + FormatDouble(p.min) + ", max " + FormatDouble(p.max) +
                          "; expected numbers (not NaN) with min <= max");
      if (p.min > p.max)
        throw PluginError(id + ": range min " + FormatDouble(p.min) + " > max " + FormatDouble(p.max) +
                          "; expected min <= max");
    }
    if (!p.default_value)
      throw PluginError(id + ": default_value is NULL; expected the YAML text of the default");
  }
}

const salamander_plugin* OpenTable(const std::string& path, void** handle) {
  CheckElfFile(path, "controller plugin '" + path + "'");
  // dlopen() runs the plugin's constructors and the entry point is its code: both are calls.
  internal::PluginCall call(internal::RegisterPluginSite("controller plugin '" + path + "'"), "load",
                            std::nan(""));
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) throw PluginError("controller plugin '" + path + "': cannot load: " + dlerror());
  auto entry = reinterpret_cast<salamander_plugin_entry_fn>(dlsym(h, SALAMANDER_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    dlclose(h);
    throw PluginError("controller plugin '" + path + "': entry point '" SALAMANDER_PLUGIN_ENTRY_SYMBOL
                      "' missing; is it a salamander plugin? (see salamander/plugin.hpp)");
  }
  const salamander_plugin* t = entry();
  if (!t) {
    dlclose(h);
    throw PluginError("controller plugin '" + path + "': entry point returned no table");
  }
  // Read what the messages need before dlclose() unmaps the table.
  const uint32_t abi_version = t->abi_version;
  if (abi_version < SALAMANDER_PLUGIN_ABI_VERSION_MIN || abi_version > SALAMANDER_PLUGIN_ABI_VERSION) {
    dlclose(h);
    throw PluginError("controller plugin '" + path + "': plugin ABI version " +
                      std::to_string(abi_version) + ", this host loads versions " +
                      std::to_string(SALAMANDER_PLUGIN_ABI_VERSION_MIN) + " to " +
                      std::to_string(SALAMANDER_PLUGIN_ABI_VERSION) +
                      "; rebuild the plugin against this libsalamander");
  }
  // Each ABI's table is the previous one with fields appended.
  const size_t needed = abi_version == 1 ? SALAMANDER_PLUGIN_V1_STRUCT_SIZE : sizeof(salamander_plugin);
  const uint32_t struct_size = t->struct_size;
  if (struct_size < needed) {
    dlclose(h);
    throw PluginError("controller plugin '" + path + "': function table is " +
                      std::to_string(struct_size) + " bytes, expected at least " + std::to_string(needed) +
                      " for ABI " + std::to_string(abi_version) + "; rebuild the plugin against this libsalamander");
  }
  if (!t->name || !t->create || !t->destroy || !t->step || !t->reset || !t->state_size ||
      !t->save_state || !t->restore_state || (t->num_params && !t->params)) {
    dlclose(h);
    throw PluginError("controller plugin '" + path + "': function table has null entries");
  }
  try {
    CheckParamDecls(t, "controller plugin '" + path + "'");
  } catch (...) {
    dlclose(h);
    throw;
  }
  *handle = h;
  return t;
}

// The declarations as the host keeps them: every string sanitised (names are checked already).
std::vector<PluginParamInfo> Infos(const salamander_plugin* t) {
  std::vector<PluginParamInfo> v;
  for (size_t i = 0; i < t->num_params; ++i) {
    const auto& p = t->params[i];
    v.push_back({SanitizePluginText(p.name), TypeName(p.type), SanitizePluginText(p.unit),
                 SanitizePluginText(p.default_value, kMaxPluginMessageBytes),
                 SanitizePluginText(p.doc, kMaxPluginMessageBytes), p.min, p.max});
  }
  return v;
}

}  // namespace

std::vector<PluginParamInfo> DescribePlugin(const std::string& path, std::string* name, std::string* version,
                                            std::string* description) {
  void* h = nullptr;
  const salamander_plugin* t = OpenTable(path, &h);
  auto v = Infos(t);
  if (name) *name = SanitizePluginText(t->name);
  if (version) *version = SanitizePluginText(t->version);
  if (description) *description = SanitizePluginText(t->description, kMaxPluginMessageBytes);
  dlclose(h);
  return v;
}

PluginController::PluginController(const std::string& path, const ConfigNode* params,
                                   const ControllerSetup& setup)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.table = OpenTable(path, &m.handle);
  const salamander_plugin* t = m.table;
  const std::string who = m.Who();
  m.abi = t->abi_version;
  m.name = SanitizePluginText(t->name);
  m.version = SanitizePluginText(t->version);
  m.infos = Infos(t);
  m.site = internal::RegisterPluginSite("controller plugin '" + m.name + "' (" + path + ")");

  // Validate the config section against the declared parameters.
  ConfigNode section = params && !params->IsNull() ? *params : ConfigNode::LoadString("{}", "<defaults>");
  if (!section.IsMap()) section.Fail("controller parameters of " + who + " must be a map");
  std::vector<std::string> declared;
  for (size_t i = 0; i < t->num_params; ++i) declared.push_back(t->params[i].name);
  for (const auto& key : section.Keys()) {
    bool ok = false;
    for (const auto& d : declared) ok |= d == key;
    if (!ok)
      section[key].Fail("unknown parameter '" + key + "' for " + who + DidYouMean(key, declared) +
                        "; declared: " + Join(declared));
  }
  m.values.resize(t->num_params);
  m.texts.resize(t->num_params);
  m.lists.resize(t->num_params);
  std::ostringstream yaml;
  for (size_t i = 0; i < t->num_params; ++i) {
    const salamander_param_decl& d = t->params[i];
    ConfigNode node = section.Has(d.name)
                          ? section[d.name]
                          : ConfigNode::LoadString(std::string("v: ") + (d.default_value ? d.default_value : "~"),
                                                   who + " default of '" + d.name + "'")["v"];
    salamander_param_value& v = m.values[i];
    v.name = d.name;
    v.type = d.type;
    const std::string ctx = "parameter '" + std::string(d.name) + "' of " + who;
    auto range = [&](double x, const ConfigNode& n) {
      if (x < d.min || x > d.max) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "; expected %g to %g", d.min, d.max);
        n.Fail(ctx + ": value " + n.Text() + " out of range" + buf);
      }
    };
    try {
      switch (d.type) {
        case SALAMANDER_PARAM_DOUBLE:
          v.number = node.AsDouble();
          range(v.number, node);
          yaml << d.name << ": " << node.Text() << "\n";
          break;
        case SALAMANDER_PARAM_INT:
          v.number = static_cast<double>(node.AsInt());
          range(v.number, node);
          yaml << d.name << ": " << node.Text() << "\n";
          break;
        case SALAMANDER_PARAM_BOOL:
          v.number = node.AsBool() ? 1 : 0;
          yaml << d.name << ": " << (v.number ? "true" : "false") << "\n";
          break;
        case SALAMANDER_PARAM_STRING:
          m.texts[i] = node.AsString();
          yaml << d.name << ": " << m.texts[i] << "\n";
          break;
        case SALAMANDER_PARAM_LIST:
          m.lists[i] = node.AsDoubles();
          yaml << d.name << ": [";
          for (size_t k = 0; k < m.lists[i].size(); ++k) {
            range(m.lists[i][k], node.at(k));
            yaml << (k ? ", " : "") << node.at(k).Text();
          }
          yaml << "]\n";
          break;
      }
    } catch (const ConfigError& e) {
      throw ConfigError(e.file(), e.line(), e.message().find(who) == std::string::npos
                                                ? e.message() + " (" + ctx + ")"
                                                : e.message());
    }
  }
  for (size_t i = 0; i < t->num_params; ++i) {
    m.values[i].text = m.texts[i].c_str();
    m.values[i].list = m.lists[i].data();
    m.values[i].list_size = m.lists[i].size();
  }
  m.resolved_yaml = yaml.str();

  std::vector<const char*> mn, jn;
  for (const auto& s : setup.muscle_names) mn.push_back(s.c_str());
  for (const auto& s : setup.joint_names) jn.push_back(s.c_str());
  m.muscle_names = setup.muscle_names;
  m.num_muscles = mn.size();
  m.num_joints = jn.size();
  salamander_create_args args{mn.size(), mn.data(), jn.size(), jn.data(), setup.control_step_s,
                              setup.seed, m.values.size(), m.values.data()};
  char err[1024] = {0};
  int rc = SALAMANDER_ERROR;
  try {
    internal::PluginCall call(m.site, "create", std::nan(""));
    rc = t->create(&args, &m.instance, err, sizeof err);
  } catch (...) {
    std::snprintf(err, sizeof err, "create() threw an exception across the C boundary");
  }
  if (rc != SALAMANDER_OK || !m.instance) {
    m.instance = nullptr;
    dlclose(m.handle);
    m.handle = nullptr;
    throw PluginError(who + ": create failed: " + (err[0] ? SanitizePluginBuffer(err, sizeof err) : "no message"));
  }
  m.out.assign(m.num_muscles, 0.0);
}

PluginController::~PluginController() {
  // A destructor cannot throw: a plugin's exception is reported and the instance dropped.
  if (impl_->instance) {
    try {
      internal::PluginCall call(impl_->site, "destroy", std::nan(""));
      impl_->table->destroy(impl_->instance);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: %s: destroy() threw an exception across the C boundary: %s\n",
                   impl_->Who().c_str(), SanitizePluginText(e.what(), kMaxPluginMessageBytes).c_str());
    } catch (...) {
      std::fprintf(stderr, "warning: %s: destroy() threw an exception across the C boundary\n", impl_->Who().c_str());
    }
  }
  // The handle stays open: a plugin's code may still back static data we hold (names).
}

void PluginController::Step(const Sensors& s, std::vector<double>& activations) {
  Impl& m = *impl_;
  if (s.joint_angle_rad.size() != m.num_joints || s.joint_rate_rad_s.size() != m.num_joints)
    m.Fail("sensor snapshot has the wrong number of joints", s.time_s);
  salamander_sensors in{};
  in.struct_size = static_cast<uint32_t>(sizeof in);
  in.time_s = s.time_s;
  in.num_joints = m.num_joints;
  in.joint_angle_rad = s.joint_angle_rad.data();
  in.joint_rate_rad_s = s.joint_rate_rad_s.data();
  for (int k = 0; k < 3; ++k) {
    in.com_m[k] = s.com_m[k];
    in.com_velocity_m_s[k] = s.com_velocity_m_s[k];
  }
  in.heading_rad = s.heading_rad;
  for (int k = 0; k < 4; ++k) {
    in.foot_force_N[k] = s.foot_force_N[k];
    in.foot_down[k] = s.foot_down[k];
  }
  char err[1024] = {0};
  int rc = SALAMANDER_ERROR;
  // Sentinel: a plugin that writes fewer values than asked leaves NaN behind.
  std::fill(m.out.begin(), m.out.end(), std::nan(""));
  try {
    internal::PluginCall call(m.site, "step", s.time_s);
    if (m.abi == 1) {
      // ABI 1: the same fields without struct_size.
      salamander_sensors_v1 v1{};
      v1.time_s = in.time_s;
      v1.num_joints = in.num_joints;
      v1.joint_angle_rad = in.joint_angle_rad;
      v1.joint_rate_rad_s = in.joint_rate_rad_s;
      std::memcpy(v1.com_m, in.com_m, sizeof v1.com_m);
      std::memcpy(v1.com_velocity_m_s, in.com_velocity_m_s, sizeof v1.com_velocity_m_s);
      v1.heading_rad = in.heading_rad;
      std::memcpy(v1.foot_force_N, in.foot_force_N, sizeof v1.foot_force_N);
      std::memcpy(v1.foot_down, in.foot_down, sizeof v1.foot_down);
      rc = m.table->step(m.instance, reinterpret_cast<const salamander_sensors*>(&v1), m.out.data(), m.num_muscles,
                         err, sizeof err);
    } else {
      rc = m.table->step(m.instance, &in, m.out.data(), m.num_muscles, err, sizeof err);
    }
  } catch (const std::exception& e) {
    m.Fail("step threw an exception across the C boundary: " + SanitizePluginText(e.what(), kMaxPluginMessageBytes),
           s.time_s);
  } catch (...) {
    m.Fail("step threw an exception across the C boundary", s.time_s);
  }
  if (rc != SALAMANDER_OK) m.Fail(std::string("step failed: ") + (err[0] ? SanitizePluginBuffer(err, sizeof err) : "no message"), s.time_s);
  for (size_t i = 0; i < m.num_muscles; ++i) {
    const double e = m.out[i];
    if (std::isnan(e))
      m.Fail("step returned NaN (or left unset) for muscle '" + m.muscle_names[i] + "'", s.time_s);
    if (e < 0 || e > 1) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%g", e);
      m.Fail("step returned activation " + std::string(buf) + " for muscle '" + m.muscle_names[i] +
                 "'; expected a value in [0, 1]",
             s.time_s);
    }
  }
  activations = m.out;
}

namespace {

// Calls one entry of the plugin's table: an exception escaping it (across the C boundary)
// becomes a ControllerError naming the plugin and the call, never std::terminate.
template <class Call>
auto Guarded(const PluginController::Impl& m, const char* call, Call&& f) -> decltype(f()) {
  const std::string who = m.Who();
  try {
    internal::PluginCall scope(m.site, call, std::nan(""));
    return f();
  } catch (const std::exception& e) {
    throw ControllerError(who + ": " + call + "() threw an exception across the C boundary: " +
                          SanitizePluginText(e.what(), kMaxPluginMessageBytes));
  } catch (...) {
    throw ControllerError(who + ": " + call + "() threw an exception across the C boundary");
  }
}

}  // namespace

void PluginController::Reset() {
  char err[1024] = {0};
  const auto* t = impl_->table;
  void* inst = impl_->instance;
  if (Guarded(*impl_, "reset", [&] { return t->reset(inst, err, sizeof err); }) != SALAMANDER_OK)
    throw ControllerError(impl_->Who() + ": reset failed: " + SanitizePluginBuffer(err, sizeof err));
}

std::vector<uint8_t> PluginController::SaveState() const {
  char err[1024] = {0};
  size_t n = 0;
  const auto* t = impl_->table;
  void* inst = impl_->instance;
  if (Guarded(*impl_, "state_size", [&] { return t->state_size(inst, &n, err, sizeof err); }) != SALAMANDER_OK)
    throw ControllerError(impl_->Who() + ": state_size failed: " + SanitizePluginBuffer(err, sizeof err));
  if (n > kMaxPluginStateBytes)
    throw ControllerError(impl_->Who() + ": state_size() reports " + std::to_string(n) +
                          " bytes; a controller's state may have at most " + std::to_string(kMaxPluginStateBytes) +
                          " bytes (kMaxPluginStateBytes)");
  std::vector<uint8_t> buf(n);
  if (Guarded(*impl_, "save_state", [&] { return t->save_state(inst, buf.data(), n, err, sizeof err); }) !=
      SALAMANDER_OK)
    throw ControllerError(impl_->Who() + ": save_state failed: " + SanitizePluginBuffer(err, sizeof err));
  return buf;
}

void PluginController::RestoreState(const std::vector<uint8_t>& state) {
  char err[1024] = {0};
  const auto* t = impl_->table;
  void* inst = impl_->instance;
  if (Guarded(*impl_, "restore_state",
              [&] { return t->restore_state(inst, state.data(), state.size(), err, sizeof err); }) != SALAMANDER_OK)
    throw ControllerError(impl_->Who() + ": restore_state failed: " + SanitizePluginBuffer(err, sizeof err));
}

std::vector<std::pair<std::string, double>> PluginController::Telemetry() const {
  std::vector<std::pair<std::string, double>> v;
  const auto* t = impl_->table;
  void* inst = impl_->instance;
  if (!t->telemetry) return v;
  size_t n = Guarded(*impl_, "telemetry", [&] { return t->telemetry(inst, nullptr, nullptr, 0); });
  if (n > kMaxPluginTelemetryValues)
    throw ControllerError(impl_->Who() + ": telemetry() reports " + std::to_string(n) +
                          " values; a plugin may report at most " + std::to_string(kMaxPluginTelemetryValues) +
                          " (kMaxPluginTelemetryValues)");
  impl_->tel_names.assign(n, nullptr);
  impl_->tel_values.assign(n, 0.0);
  n = std::min(n, Guarded(*impl_, "telemetry", [&] {
                 return t->telemetry(inst, impl_->tel_names.data(), impl_->tel_values.data(), n);
               }));
  for (size_t i = 0; i < n; ++i)
    if (impl_->tel_names[i]) v.emplace_back(SanitizePluginText(impl_->tel_names[i]), impl_->tel_values[i]);
  return v;
}

ControllerGait PluginController::Gait() const {
  ControllerGait g;
  const auto* t = impl_->table;
  void* inst = impl_->instance;
  if (impl_->abi == 1) {
    // ABI 1 had no gait(): its convention was a telemetry value named "frequency_Hz".
    for (const auto& kv : Telemetry())
      if (kv.first == "frequency_Hz" && kv.second > 0) g.period_s = 1.0 / kv.second;
    return g;
  }
  if (!t->gait) return g;
  salamander_gait out{};
  char err[1024] = {0};
  if (Guarded(*impl_, "gait", [&] { return t->gait(inst, &out, err, sizeof err); }) != SALAMANDER_OK)
    throw ControllerError(impl_->Who() + ": gait failed: " + SanitizePluginBuffer(err, sizeof err));
  if (!(std::isfinite(out.period_s) && out.period_s >= 0) || !std::isfinite(out.drive) ||
      !(std::isfinite(out.drive_threshold) && out.drive_threshold >= 0)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "gait() returned period %g s, drive %g, threshold %g; expected a period >= 0 "
                  "and finite drive and threshold >= 0", out.period_s, out.drive, out.drive_threshold);
    throw ControllerError(impl_->Who() + ": " + buf);
  }
  g.period_s = out.period_s;
  g.drive = out.drive;
  g.drive_threshold = out.drive_threshold;
  return g;
}

uint32_t PluginController::abi_version() const { return impl_->abi; }

std::string PluginController::name() const { return impl_->name; }
const std::string& PluginController::path() const { return impl_->path; }
std::string PluginController::version() const { return impl_->version; }
std::vector<PluginParamInfo> PluginController::params() const { return impl_->infos; }
std::string PluginController::ResolvedParamsYaml() const { return impl_->resolved_yaml; }

}  // namespace salamander
