// Built with the helper; the constructor throws, so create() fails with this message.
#include <stdexcept>

#include "salamander/plugin.hpp"

namespace {

const salamander_param_decl kParams[] = {
    {"table", SALAMANDER_PARAM_STRING, "", "gaits/missing.csv", 0.0, 0.0, "gait table file"}};

class CreateFails : public salamander::Controller {
 public:
  CreateFails(const salamander::ControllerSetup&, const salamander::PluginParams& p) {
    throw std::runtime_error("create_fails: cannot open gait table '" + p.Text("table") + "'");
  }
  void Step(const salamander::Sensors&, std::vector<double>&) override {}
};

}  // namespace

SALAMANDER_PLUGIN(CreateFails, "create_fails", "0.0.1", "create always fails (tests)", kParams)
