#pragma once
// The message of the primer::input_error a call throws, for tests that check error text.
#include <string>

#include "primer/error.hpp"

namespace primer::test {

template <class F>
std::string input_error_message(const F& call) {
  try {
    call();
  } catch (const primer::input_error& error) {
    return error.what();
  }
  return "no input_error thrown";
}

}  // namespace primer::test
