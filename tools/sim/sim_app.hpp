#pragma once
namespace salamander::tools {
/// The whole of salamander-sim; returns the exit code (DESIGN 10b).
int RunSimApp(int argc, char** argv);
}  // namespace salamander::tools
