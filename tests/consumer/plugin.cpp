// An out-of-tree plugin: every muscle at one constant level.
#include "salamander/plugin.hpp"

namespace {
class Constant : public salamander::Controller {
 public:
  Constant(const salamander::ControllerSetup&, const salamander::PluginParams& p) : level_(p.Number("level")) {}
  void Step(const salamander::Sensors&, std::vector<double>& e) override { e.assign(e.size(), level_); }

 private:
  double level_;
};
const salamander_param_decl kParams[] = {
    {"level", SALAMANDER_PARAM_DOUBLE, "1", "0.1", 0.0, 1.0, "activation of every muscle"}};
}  // namespace

SALAMANDER_PLUGIN(Constant, "consumer_plugin", "1.0.0", "constant activation (consumer test)", kParams)
