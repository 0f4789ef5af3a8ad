#pragma once
// Shared by the config tests: run a callable that must throw salamander::ConfigError.
#include <gtest/gtest.h>

#include <exception>
#include <functional>

#include "salamander/config.hpp"

namespace salamander::testing_util {

// Runs f, which must throw ConfigError; returns it (a default error if it did not throw).
inline ConfigError CatchConfigError(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ConfigError, got another exception: " << e.what();
    return ConfigError("<other>", -1, e.what());
  }
  ADD_FAILURE() << "expected ConfigError, nothing was thrown";
  return ConfigError("<none>", -1, "");
}

}  // namespace salamander::testing_util
