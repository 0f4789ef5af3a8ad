// Built with the helper; declares one parameter of every type (with ranges) so that the host's
// validation of the config section controller.params can be tested. Otherwise well behaved.
#include "salamander/plugin.hpp"

namespace {

const salamander_param_decl kParams[] = {
    {"gain", SALAMANDER_PARAM_DOUBLE, "1", "0.5", 0.0, 1.0, "activation of every muscle"},
    {"count", SALAMANDER_PARAM_INT, "1", "3", 1.0, 10.0, "a count"},
    {"enabled", SALAMANDER_PARAM_BOOL, "", "true", 0.0, 1.0, "a switch"},
    {"mode", SALAMANDER_PARAM_STRING, "", "walk", 0.0, 0.0, "a name"},
    {"phases", SALAMANDER_PARAM_LIST, "1", "[0, 0.5]", -1.0, 1.0, "a list"}};

class Params : public salamander::Controller {
 public:
  Params(const salamander::ControllerSetup& setup, const salamander::PluginParams& p)
      : act_(setup.muscle_names.size(), p.Bool("enabled") ? p.Number("gain") : 0.0) {}
  void Step(const salamander::Sensors&, std::vector<double>& act) override { act = act_; }

 private:
  std::vector<double> act_;
};

}  // namespace

SALAMANDER_PLUGIN(Params, "params", "0.0.1", "one parameter of each type (tests)", kParams)
