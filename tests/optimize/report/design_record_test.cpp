// The design record: SHA-256 against the standard's test vector, and a record made from a design folder's
// outputs whose figures are those files' own - the scan's hash, the material's source, every case's safety
// factor as fea.json has it - rendered to HTML with no Markdown left and the user's text never taken as
// markup.
#include "optimize/report/design_record.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "expect_error.hpp"
#include "optimize/version.hpp"
#include "test_files.hpp"

namespace orthocast::optimize {
namespace {

using json = nlohmann::json;

TEST(DesignRecord, Sha256MatchesTheStandardsTestVector) {
  // FIPS 180-2, appendix B.1: SHA-256("abc").
  const std::string abc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
  EXPECT_EQ(sha256_of_text("abc"), abc);
  const auto dir = test::own_test_folder("record_");
  std::ofstream(dir / "abc.txt", std::ios::binary) << "abc";
  EXPECT_EQ(sha256_of_file(dir / "abc.txt"), abc);
  test::expect_invalid([&] { sha256_of_file(dir / "missing.stl"); }, "cannot be read");
}

// A design folder's outputs, reduced to what the record reads.
void write_outputs(const std::filesystem::path& dir, bool analysed) {
  const json config = {
      {"material",
       {{"name", "PLA-FDM"},
        {"E_mpa", 2400},
        {"yield_mpa", 47},
        {"density_g_cm3", 1.24},
        {"cross_layer_strength_mpa", 16},
        {"source", "a cited study"}}},
      {"clearance_mm", 0.5},
      {"record", {{"patient_code", "P-7 | <script>alert(1)</script>"}, {"prescriber", "Dr. **B**"}}}};
  const json solid = {{"closed", true}, {"manifold", true},     {"self_intersections", 0}, {"components", 1},
                      {"genus", 12},    {"volume_mm3", 5000.0}, {"thickness_mm", 2.0},     {"mass_g", 6.2}};
  const json design = {
      {"config", config},
      {"solid", solid},
      {"fea_model", solid},
      {"input", {{"format", "stl-binary"}, {"file_triangles", 12}}},
      {"holes", {{"count", 11}, {"diameter_mm", 3.0}, {"open_area_fraction", 0.04}}},
      {"print", {{"file", "cast_print.stl"}, {"stands_on_rim", "second"}, {"height_mm", 180.0}}}};
  std::ofstream(dir / "design.json") << design.dump(2);
  std::ofstream(dir / "loads.json") << json{{"stress", {{"build_direction", {0, 0, 1}}}}}.dump(2);
  if (!analysed) return;
  const json result = {{"min_safety_factor", 1.234567891},    {"min_safety_factor_von_mises", 2.5},
                       {"safety_factor_criterion", "layers"}, {"max_displacement_mm", 0.8},
                       {"equilibrium_error", 1e-14},          {"min_safety_factor_error", 0.02}};
  json second = result;
  second["min_safety_factor"] = 3.14159;
  second["safety_factor_criterion"] = "von_mises";
  second.erase("min_safety_factor_error");
  json fea = {{"results", result},
              {"mesh", {{"element_type", "C3D10"}, {"elements", 1000}, {"dofs", 6000}}},
              {"cases", json::array({{{"name", "paper"}, {"kind", "hole_pressure"}, {"results", result}},
                                     {{"name", "twist"}, {"kind", "rim_torque"}, {"results", second}}})}};
  fea["results"]["governing_case"] = "paper";
  std::ofstream(dir / "fea.json") << fea.dump(2);
}

TEST(DesignRecord, HoldsTheInputsHashesTheSoftwareAndFeaJsonsSafetyFactors) {
  const auto dir = test::own_test_folder("record_");
  write_outputs(dir, true);
  std::ofstream(dir / "scan.stl", std::ios::binary) << "solid s\nendsolid s\n";
  write_design_record(dir, dir / "scan.stl");
  const json r = json::parse(test::read_text_file(dir / "design_record.json"));
  EXPECT_EQ(r["inputs"]["scan"]["sha256"], sha256_of_file(dir / "scan.stl"));
  EXPECT_EQ(r["inputs"]["scan"]["file"], "scan.stl");
  EXPECT_EQ(r["software"]["version"], orthocast_version());
  EXPECT_EQ(r["software"]["commit"], orthocast_build_commit());
  EXPECT_TRUE(r["software"]["libraries"].contains("CGAL"));
  EXPECT_EQ(r["material"]["source"], "a cited study");
  EXPECT_EQ(r["record"]["prescriber"], "Dr. **B**");
  ASSERT_EQ(r["verification"]["cases"].size(), 2u);
  EXPECT_EQ(r["verification"]["cases"][0]["min_safety_factor"].get<double>(),
            1.234567891);  // fea.json's, exactly
  EXPECT_EQ(r["verification"]["cases"][0]["safety_factor_criterion"], "layers");
  EXPECT_EQ(r["verification"]["cases"][1]["min_safety_factor"].get<double>(), 3.14159);
  EXPECT_TRUE(r["verification"]["cases"][1]["error"].is_null());
  EXPECT_EQ(r["print"]["build_direction"], json::array({0, 0, 1}));
  for (const char* key : {"assumptions", "sign_off", "checks", "design", "units"})
    EXPECT_TRUE(r.contains(key)) << key;
  // The page: tables rendered, no Markdown left, the user's text shown as text.
  const std::string html = test::read_text_file(dir / "design_record.html");
  EXPECT_NE(html.find("<table>"), std::string::npos);
  for (const char* markup : {"|---", "## ", "<script>", "<strong>B</strong>"})
    EXPECT_EQ(html.find(markup), std::string::npos) << markup;
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);  // the user's text, shown as typed
  EXPECT_NE(html.find("Dr. **B**"), std::string::npos);
}

TEST(DesignRecord, ADesignNotAnalysedSaysSoAndAMissingOutputIsNamed) {
  const auto dir = test::own_test_folder("record_");
  write_outputs(dir, false);
  std::ofstream(dir / "scan.stl") << "solid s\nendsolid s\n";
  const json r = design_record_json(dir, dir / "scan.stl");
  EXPECT_FALSE(r["verification"]["analysed"].get<bool>());
  EXPECT_NE(design_record_markdown(r).find("Not analysed"), std::string::npos);
  // A cast without load cases has no loads.json: its record has no build direction.
  std::filesystem::remove(dir / "loads.json");
  EXPECT_FALSE(design_record_json(dir, dir / "scan.stl")["print"].contains("build_direction"));
  std::filesystem::remove(dir / "design.json");
  test::expect_invalid([&] { design_record_json(dir, dir / "scan.stl"); }, "design.json");
}

// With Chromium installed the record prints to a PDF; without it there is no printer to find (the CLI then
// refuses --record-pdf before it designs anything).
TEST(DesignRecord, PrintsToPdfWithChromiumAndFindsNoPrinterWithoutIt) {
  const auto dir = test::own_test_folder("record_");
  write_outputs(dir, true);
  std::ofstream(dir / "scan.stl") << "solid s\nendsolid s\n";
  write_design_record(dir, dir / "scan.stl");
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", dir.c_str(), 1);
  const bool none_without = !find_record_printer();
  setenv("PATH", saved.c_str(), 1);
  EXPECT_TRUE(none_without);
  const auto printer = find_record_printer();
  if (!printer) GTEST_SKIP() << "Chromium is not installed";
  write_design_record_pdf(dir, *printer);
  EXPECT_EQ(test::read_text_file(dir / "design_record.pdf").substr(0, 5), "%PDF-");
  EXPECT_FALSE(std::filesystem::exists(dir / "design_record.pdf.partial"));
}

}  // namespace
}  // namespace orthocast::optimize
