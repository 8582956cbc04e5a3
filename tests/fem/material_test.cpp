// The material: Lamé parameters from E and ν, and the range checks.
#include "fem/material.hpp"

#include <gtest/gtest.h>

namespace orthocast::fem {
namespace {

TEST(Material, LameParametersOfThePapersPP) {
  const Material pp;  // E 1300 MPa, ν 0.42
  EXPECT_NEAR(pp.mu_mpa(), 1300 / (2 * 1.42), 1e-12);
  EXPECT_NEAR(pp.lambda_mpa(), 1300 * 0.42 / (1.42 * (1 - 0.84)), 1e-9);
  EXPECT_NO_THROW(validate(pp));
}

TEST(Material, OutOfRangeFieldsAreNamed) {
  for (auto [field, change] : std::vector<std::pair<std::string, void (*)(Material&)>>{
           {"E", [](Material& m) { m.E_mpa = 0; }},
           {"nu", [](Material& m) { m.nu = 0.5; }},
           {"yield", [](Material& m) { m.yield_mpa = -1; }},
           {"density", [](Material& m) { m.density_g_cm3 = 0; }}}) {
    Material m;
    change(m);
    try {
      validate(m);
      ADD_FAILURE() << field << " out of range was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace orthocast::fem
