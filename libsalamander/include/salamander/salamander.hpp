#pragma once
/// @file salamander.hpp  Umbrella header of libsalamander.
#include "salamander/config.hpp"
#include "salamander/controller.hpp"
#include "salamander/files.hpp"
#include "salamander/metrics.hpp"
#include "salamander/model.hpp"
#include "salamander/plugin_guard.hpp"
#include "salamander/plugin_loader.hpp"
#include "salamander/sample.hpp"
#include "salamander/simulation.hpp"
#include "salamander/telemetry.hpp"
#include "salamander/trial.hpp"
#include "salamander/trial_spec.hpp"
