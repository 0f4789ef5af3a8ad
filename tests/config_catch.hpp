#pragma once
// Shared by the tests: run a callable that must throw salamander::ConfigError (or another
// exception type, What<E>).
#include <gtest/gtest.h>

#include <exception>
#include <functional>
#include <string>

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

// Runs f, which must throw E; returns what() ("" if it did not throw E).
template <class E>
std::string What(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception type, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "nothing was thrown";
  return "";
}

}  // namespace salamander::testing_util
