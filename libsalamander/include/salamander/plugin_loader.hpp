#pragma once
/// @file plugin_loader.hpp  Finding, loading and guarding controller plugins.
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "salamander/config.hpp"
#include "salamander/controller.hpp"

namespace salamander {

/// A plugin could not be found, loaded or created (bad input: exit 1).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded plugin failed while the trial ran (exit 2): what(), the plugin path and the time.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The most telemetry values one plugin may report (more is the plugin's failure, exit 2).
inline constexpr size_t kMaxPluginTelemetryValues = 4096;
/// The largest controller state a plugin may save, in bytes (64 MiB; ours are under 1 kB).
inline constexpr size_t kMaxPluginStateBytes = size_t{64} << 20;

struct TrialConfig;

/// Directories searched for a plugin given by name, in order: each entry of
/// SALAMANDER_PLUGIN_PATH (colon-separated; empty entries skipped), the build tree's plugins
/// (only when this library runs from its build tree), <prefix>/lib/salamander/plugins. Never the
/// current directory. @throws PluginError naming the variable and the entry when an entry of
/// SALAMANDER_PLUGIN_PATH is relative (does not start with '/').
std::vector<std::string> PluginSearchPath();

/// The built-in plugin folders: PluginSearchPath() without the SALAMANDER_PLUGIN_PATH entries.
std::vector<std::string> BuiltinPluginDirs();

/// What ResolvePlugin found besides the file (the library never prints; the tools do).
struct PluginNote {
  /// The built-in plugin (build tree or install folder) of the same name that a plugin taken
  /// from a SALAMANDER_PLUGIN_PATH folder hides, or "".
  std::string shadowed;
  /// "controller 'tonic' is taken from SALAMANDER_PLUGIN_PATH: /a/tonic.so; it shadows the
  /// built-in /b/tonic.so", or "" when there is nothing to say.
  std::string text;
};

/// Resolves a controller spec to a plugin file (absolute, symlinks resolved). Nothing is loaded:
/// every check on the path happens before any dlopen().
/// - A spec with a '/' is a path. An absolute one is used as is; a relative one is taken
///   against `base_dir` ("" = the current directory; see ResolveTrialPlugin).
/// - A spec without '/' is a name, looked up as DIR/NAME.so in PluginSearchPath(), first match
///   wins; never in the current directory. "x.so" without a slash is the name "x".
/// @throws PluginError naming the spec and what was tried (and listing the known plugins).
std::string ResolvePlugin(const std::string& name_or_path, const std::string& base_dir = "",
                          PluginNote* note = nullptr);

/// Resolves a trial's controller.plugin as the user wrote it: a relative path written in a
/// config file is taken against that file's folder (TrialConfig::controller_base_dir), one
/// given on the command line (--controller, --set) against the current directory.
std::string ResolveTrialPlugin(const TrialConfig& cfg, PluginNote* note = nullptr);

/// Names of the plugins found on the search path.
std::vector<std::string> KnownPlugins();

/// The longest plugin-supplied name, version or telemetry name the host keeps, in bytes.
inline constexpr size_t kMaxPluginNameBytes = 256;
/// The longest plugin-supplied description or error message the host keeps, in bytes.
inline constexpr size_t kMaxPluginMessageBytes = 1024;
/// The most parameters a plugin may declare.
inline constexpr size_t kMaxPluginParams = 1024;

/// Plugin-supplied text made safe to print and to keep: control characters (every byte below
/// 0x20, newline and tab included, and 0x7f), the C1 controls U+0080..U+009F, the bidirectional
/// formatting characters and invalid UTF-8 become "\xNN" (one per byte); the result is cut at
/// `max_bytes` (on a character boundary) with "…" appended. Reads up to the NUL. null -> "".
std::string SanitizePluginText(const char* text, size_t max_bytes = kMaxPluginNameBytes);
/// The same for an error buffer the plugin wrote into (char err[N]): reads at most `buf_size`
/// bytes, so an unterminated message is safe; kept to kMaxPluginMessageBytes.
std::string SanitizePluginBuffer(const char* buf, size_t buf_size);

/// Description of one declared parameter (for --help and docs).
struct PluginParamInfo {
  std::string name, type, unit, default_value, doc;
  double min = 0, max = 0;
};

/// A controller backed by a plugin. Every call into the plugin is guarded: exceptions, error
/// codes, NaN, out-of-range activations and a wrong count become ControllerError.
class PluginController : public Controller {
 public:
  /// Loads the plugin at `path` (dlopen RTLD_NOW | RTLD_LOCAL), checks its ABI and its parameter
  /// declarations (names, types, ranges), and validates `params` (the config section
  /// controller.<name>, may be a null node) against them before create(). The plugin's strings
  /// (name, version, parameter texts, messages) are kept sanitised (SanitizePluginText).
  /// @throws PluginError or ConfigError (file:line and plugin path).
  PluginController(const std::string& path, const ConfigNode* params, const ControllerSetup& setup);
  ~PluginController() override;

  void Step(const Sensors& sensors, std::vector<double>& activations) override;
  void Reset() override;
  std::vector<uint8_t> SaveState() const override;
  void RestoreState(const std::vector<uint8_t>& state) override;
  std::vector<std::pair<std::string, double>> Telemetry() const override;
  /// ABI 2: the plugin's gait() (zeros if it has none); ABI 1: the period from its
  /// "frequency_Hz" telemetry value, the convention before ABI 2.
  ControllerGait Gait() const override;
  std::string name() const override;
  /// The plugin's ABI version (1 or 2).
  uint32_t abi_version() const;

  const std::string& path() const;
  std::string version() const;
  std::vector<PluginParamInfo> params() const;
  /// The validated parameters as YAML (defaults filled in).
  std::string ResolvedParamsYaml() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Reads the declared parameters of a plugin without creating it (checked as for loading; the
/// strings sanitised). @throws PluginError.
std::vector<PluginParamInfo> DescribePlugin(const std::string& path, std::string* name = nullptr,
                                            std::string* version = nullptr, std::string* description = nullptr);

}  // namespace salamander
