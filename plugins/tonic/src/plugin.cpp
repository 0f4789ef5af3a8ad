// plugin.cpp -- exports the tonic controller through the C ABI (salamander_plugin_entry only).
#include "salamander/plugin.hpp"
#include "tonic/tonic.hpp"

using salamander::tonic::kTonicParams;
using salamander::tonic::TonicController;

SALAMANDER_PLUGIN(TonicController, "tonic", "1.0.0",
                  "Constant activation per muscle kind (axial, protractor, retractor, abductor, "
                  "adductor, extensor, flexor), e.g. for standing",
                  kTonicParams)
