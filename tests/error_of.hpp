#pragma once
// Bad-input tests compare error messages: the message of the nova::Error that `f` throws, or ""
// when it throws none (any other exception propagates and fails the test).
#include <functional>
#include <string>

#include "nova/core/error.hpp"

namespace nova::testing {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace nova::testing
