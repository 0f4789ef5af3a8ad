#pragma once
// The snapshot file of a trial (--snapshot / --resume), format 3: what it was taken with (its
// identity), the simulation state, the controller's state and the samples so far, guarded by
// a size field and a checksum. Private to the library (trial.cpp); docs/decisions.md, "Snapshot
// integrity (issue 13)", describes the layout.
#include <cstdint>
#include <string>
#include <vector>

#include "salamander/controller.hpp"
#include "salamander/model.hpp"
#include "salamander/sample.hpp"
#include "salamander/trial.hpp"

namespace salamander::snapshot {

/// What a snapshot was taken with. Two identities must be equal for a resume.
struct Identity {
  std::string config;              ///< the resolved trial text (TrialConfig::root.Dump())
  std::string model;               ///< ModelText(): every model value, exactly
  std::string controller_name;     ///< Controller::name()
  std::string controller_kind;     ///< "plugin" (a PluginController) or "library" (any other)
  std::string plugin_version;      ///< plugins only
  std::string plugin_params;       ///< plugins only: ResolvedParamsYaml()
};

/// The identity of a run: its trial config, model and controller (name; for a plugin also its
/// version and resolved parameters, not the library file's bytes or path).
Identity IdentityOf(const TrialConfig& config, const ModelParams& model, const Controller& controller);

struct Contents {
  Identity identity;
  std::string state;                    ///< Simulation::SaveState()
  std::vector<uint8_t> controller_state;  ///< Controller::SaveState()
  std::vector<Sample> samples;
};

/// The bytes of a snapshot file.
std::string Encode(const Identity& identity, const std::string& state, const std::vector<uint8_t>& controller_state,
                   const std::vector<Sample>& samples);

/// Reads and checks a snapshot file: the magic (formats 1 and 2 are refused by name), the size
/// field, the checksum, then every block with every count bounded by the bytes left.
/// @throws std::runtime_error naming `path`: "snapshot 'PATH' is corrupt: ..." and the like.
Contents Decode(const std::string& bytes, const std::string& path);
Contents ReadFile(const std::string& path);

/// @throws std::runtime_error naming `path` and every part that differs (trial config, model,
/// controller), with both sides' hashes (and the controller's name and version).
void CheckIdentity(const Identity& snapshot, const Identity& run, const std::string& path);

/// Checks that the samples have the simulation's shape (`reference`: a sample of the resuming
/// simulation): sizes of every per-segment, per-joint and per-muscle list.
/// @throws std::runtime_error "snapshot 'PATH' is corrupt: samples block: ...".
void CheckSampleShape(const std::vector<Sample>& samples, const Sample& reference, const std::string& path);

}  // namespace salamander::snapshot
