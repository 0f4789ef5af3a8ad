#pragma once
/// @file plugin_loader.hpp  Finding, loading and guarding controller plugins.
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

/// Directories searched for a plugin given by name, in order: SALAMANDER_PLUGIN_PATH
/// (colon-separated), the build tree (only when this library runs from it), the install dir.
std::vector<std::string> PluginSearchPath();

/// Resolves a name ("prescribed") or a path ("./my.so", "/x/y.so"). First match wins.
/// @throws PluginError naming what was tried and listing the known plugins.
std::string ResolvePlugin(const std::string& name_or_path);

/// Names of the plugins found on the search path.
std::vector<std::string> KnownPlugins();

/// Description of one declared parameter (for --help and docs).
struct PluginParamInfo {
  std::string name, type, unit, default_value, doc;
  double min = 0, max = 0;
};

/// A controller backed by a plugin. Every call into the plugin is guarded: exceptions, error
/// codes, NaN, out-of-range activations and a wrong count become ControllerError.
class PluginController : public Controller {
 public:
  /// Loads the plugin at `path` (dlopen RTLD_NOW | RTLD_LOCAL), checks its ABI and validates
  /// `params` (the config section controller.<name>, may be a null node) against the declared
  /// parameters before create(). @throws PluginError or ConfigError (file:line and plugin path).
  PluginController(const std::string& path, const ConfigNode* params, const ControllerSetup& setup);
  ~PluginController() override;

  void Step(const Sensors& sensors, std::vector<double>& activations) override;
  void Reset() override;
  std::vector<uint8_t> SaveState() const override;
  void RestoreState(const std::vector<uint8_t>& state) override;
  std::vector<std::pair<std::string, double>> Telemetry() const override;
  std::string name() const override;

  const std::string& path() const;
  std::string version() const;
  std::vector<PluginParamInfo> params() const;
  /// The validated parameters as YAML (defaults filled in).
  std::string ResolvedParamsYaml() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Reads the declared parameters of a plugin without creating it.
std::vector<PluginParamInfo> DescribePlugin(const std::string& path, std::string* name = nullptr);

}  // namespace salamander
