// plugin.cpp -- exports the cpg controller through the C ABI (salamander_plugin_entry only).
#include "cpg/controller.hpp"
#include "cpg/params.hpp"
#include "salamander/plugin.hpp"

using salamander::cpg::CpgController;
using salamander::cpg::kCpgParams;

SALAMANDER_PLUGIN(CpgController, "cpg", "1.0.0",
                  "Amplitude-controlled phase-oscillator CPG (Ijspeert et al. 2007), 32 "
                  "oscillators integrated with SUNDIALS CVODE in lock-step with the mechanics",
                  kCpgParams)
