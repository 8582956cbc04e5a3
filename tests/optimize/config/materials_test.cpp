// The material library: every entry valid and sourced, printed ones weaker across their layers; a config
// names one, changes one ("base"), or gives its own; an unknown name is refused with the list; the echo
// round-trips.
#include "optimize/config/materials.hpp"

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "optimize/config/config.hpp"

namespace orthocast::optimize {
namespace {

const char* kClip =
    R"("clip": [{"point": [0,0,5], "normal": [0,0,1]}, {"point": [0,0,75], "normal": [0,0,-1]}])";

TEST(Materials, EveryEntryIsValidAndSaysWhereItsFiguresComeFrom) {
  ASSERT_EQ(material_library().size(), 4u);
  for (const fem::Material& m : material_library()) {
    EXPECT_NO_THROW(fem::validate(m)) << m.name;
    EXPECT_FALSE(m.source.empty()) << m.name;
  }
  EXPECT_EQ(library_material("PP").E_mpa, 1300);  // the paper's
  EXPECT_FALSE(library_material("PP").has_layer_strength());
  const fem::Material& pla = library_material("PLA-FDM");
  EXPECT_NEAR(pla.cross_layer_strength_mpa / pla.yield_mpa, 0.34,
              0.01);  // the cited study's upright / on edge
  const fem::Material& petg = library_material("PETG-FDM");
  EXPECT_NEAR(petg.cross_layer_strength_mpa / petg.yield_mpa, 25.0 / 44.0, 1e-12);
  EXPECT_EQ(material_library_names(), "PP, PLA-FDM, PETG-FDM, PA12-MJF");
}

TEST(Materials, AConfigNamesOneChangesOneOrGivesItsOwn) {
  const DesignConfig named = parse_design_config(std::string("{") + kClip + R"(, "material": "PETG-FDM"})");
  EXPECT_EQ(named.material.name, "PETG-FDM");
  EXPECT_EQ(named.material.cross_layer_strength_mpa, 25);
  EXPECT_EQ(named.material.source, library_material("PETG-FDM").source);
  const DesignConfig changed = parse_design_config(
      std::string("{") + kClip + R"(, "material": {"base": "PLA-FDM", "allowable_mpa": 30}})");
  EXPECT_EQ(changed.material.name, "PLA-FDM");
  EXPECT_EQ(changed.material.allowable_mpa, 30);
  EXPECT_EQ(changed.material.cross_layer_strength_mpa, 16);
  // The echo is the whole object, and reads back to the same material.
  const DesignConfig again = parse_design_config(design_config_json(changed));
  EXPECT_EQ(again.material.cross_layer_strength_mpa, 16);
  EXPECT_EQ(again.material.allowable_mpa, 30);
  EXPECT_EQ(again.material.source, changed.material.source);
  const DesignConfig own = parse_design_config(
      std::string("{") + kClip +
      R"(, "material": {"name": "PETG, our printer", "yield_mpa": 40, "cross_layer_strength_mpa": 22, "source": "our tests"}})");
  EXPECT_EQ(own.material.cross_layer_strength_mpa, 22);
  EXPECT_EQ(own.material.E_mpa, 1300);  // the rest is the paper's PP
}

TEST(Materials, AnUnknownNameOrAnImpossibleStrengthIsRefused) {
  test::expect_invalid(
      [] { parse_design_config(std::string("{") + kClip + R"(, "material": "ABS-FDM"})"); },
      "\"ABS-FDM\" is not in the material library: use one of PP, PLA-FDM, PETG-FDM, PA12-MJF");
  test::expect_invalid(
      [] {
        parse_design_config(std::string("{") + kClip + R"(, "material": {"base": "PLA", "E_mpa": 3000}})");
      },
      "is not in the material library");
  test::expect_invalid(
      [] {
        parse_design_config(std::string("{") + kClip +
                            R"(, "material": {"yield_mpa": 30, "cross_layer_strength_mpa": 40}})");
      },
      "cross_layer_strength_mpa must be between 0");
}

}  // namespace
}  // namespace orthocast::optimize
