// One check for the bad-input and refusal tests: the call must throw `Exception` (std::invalid_argument for bad
// input; std::runtime_error where a stage refuses its result) whose one-line message contains `fragment` (the
// key, the problem or the fix it names).
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace orthocast::test {

template <class Exception, class Call>
void expect_error(Call&& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected an error containing: " << fragment;
  } catch (const Exception& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

template <class Call>
void expect_invalid(Call&& call, const std::string& fragment) {
  expect_error<std::invalid_argument>(std::forward<Call>(call), fragment);
}

}  // namespace orthocast::test
