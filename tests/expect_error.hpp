// One check for the bad-input tests: the call must throw std::invalid_argument whose one-line message
// contains `fragment` (the key, the problem or the fix it names).
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace orthocast::test {

template <class Call>
void expect_invalid(Call&& call, const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected an error containing: " << fragment;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace orthocast::test
