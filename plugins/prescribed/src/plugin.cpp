// plugin.cpp -- exports the prescribed controller through the C ABI (salamander_plugin_entry only).
#include "prescribed/controller.hpp"
#include "prescribed/params.hpp"
#include "salamander/plugin.hpp"

using salamander::prescribed::kPrescribedParams;
using salamander::prescribed::PrescribedController;

SALAMANDER_PLUGIN(PrescribedController, "prescribed", "1.0.0",
                  "Open-loop pattern generators of Harischandra, Cabelguen & Ekeberg 2010 "
                  "(Eqs. 2-3): walking, trotting, swimming and turning",
                  kPrescribedParams)
