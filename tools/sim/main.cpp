// salamander-sim: run one trial from a config. See --help.
#include "sim_app.hpp"

int main(int argc, char** argv) { return salamander::tools::RunSimApp(argc, argv); }
