// The message of the exception a call is expected to throw, for tests that check what an error says.
#pragma once

#include <exception>
#include <string>

#include <gtest/gtest.h>

namespace kazeslam::test {

// The what() of the `Exception` that `call` throws; a test failure (and "") when it throws nothing.
// Exceptions of other types propagate, so that a wrong type fails the test too.
template <typename Exception = std::exception, typename Call>
std::string message_of(Call&& call) {
  try {
    call();
  } catch (const Exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception thrown";
  return {};
}

}  // namespace kazeslam::test
