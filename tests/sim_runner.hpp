#pragma once
// Runs the built salamander-sim from a test (SALAMANDER_SIM_EXE, SALAMANDER_TEST_WORK_DIR are
// compile definitions of the test target), with the environment's search paths removed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace salamander::testing_util {

inline std::string Quote(const std::string& s) { return "'" + s + "'"; }

struct RunResult {
  int rc = -1;
  std::string out;  // stdout and stderr
};

// Runs a shell command line; its exit code (128 + signal when killed) and its output.
inline RunResult RunCommand(const std::string& cmd) {
  RunResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    ADD_FAILURE() << "cannot run " << cmd;
    return r;
  }
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

inline RunResult Sim(const std::string& args) {
  return RunCommand("env -u SALAMANDER_PLUGIN_PATH -u SALAMANDER_CONFIG_PATH " + Quote(SALAMANDER_SIM_EXE) + " " +
                    args + " 2>&1");
}

// A fresh path in the test's work directory.
inline std::string WorkFile(const std::string& name) {
  std::filesystem::create_directories(SALAMANDER_TEST_WORK_DIR);
  const std::string p = std::string(SALAMANDER_TEST_WORK_DIR) + "/" + name;
  std::filesystem::remove(p);
  return p;
}

}  // namespace salamander::testing_util
