// The analysis report (report.md / report.html): its tables carry the analysis's own figures, with units, one
// row per load case and the governing case marked; the printing section appears with a slice.
#include "optimize/report/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "geometry/mesh_io.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "test_files.hpp"
#include "test_meshes.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

// A block clamped at x = 0 under two pressures on its far face, the second twice the first.
const char* kTwoCases = R"({"mesh": {"max_edge_mm": 1.5, "element": "linear"},
  "cases": [
    {"name": "light", "fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
     "pressure": [{"mpa": 1.0, "faces": {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}]},
    {"name": "heavy", "fixed": [{"plane": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
     "pressure": [{"mpa": 2.0, "faces": {"plane": {"point": [10, 0, 0], "normal": [1, 0, 0]}}}]}]})";

class AnalysisReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::own_test_folder("report_");
    geometry::write_stl(dir_ / "block.stl", test::box(10, 4, 2));
    spec_ = parse_analysis_spec(kTwoCases);
    analysis_ = analyze_solid_file(dir_ / "block.stl", spec_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string markdown() const { return test::read_text_file(dir_ / "report.md"); }
  // The report's row of the load-case table for `name` (its first cell starts with the name).
  static std::string case_row(const std::string& md, const std::string& name) {
    const std::size_t at = md.find("\n| " + name);
    return at == std::string::npos ? std::string() : md.substr(at + 1, md.find('\n', at + 1) - at - 1);
  }
  fs::path dir_;
  fem::AnalysisSpec spec_;
  SolidAnalysis analysis_;
};

TEST_F(AnalysisReport, TablesCarryTheAnalysisFiguresWithUnits) {
  write_analysis_report(dir_, dir_ / "block.stl", spec_, analysis_);
  const std::string md = markdown();
  ASSERT_FALSE(md.empty());
  EXPECT_TRUE(fs::exists(dir_ / "report.html"));
  EXPECT_NE(md.find("All lengths mm, stresses MPa, forces N, masses g."), std::string::npos);
  const fem::AnalysisResult& r = analysis_.fea;
  EXPECT_NE(md.find(fmt::format("| max displacement (mm) | {:.3f} at", r.max_displacement_mm)),
            std::string::npos);
  EXPECT_NE(md.find(fmt::format(") | {:.2f}", r.min_safety_factor)), std::string::npos) << md;
  // 80 mm3 of PP at its density.
  EXPECT_NE(md.find(fmt::format("| mass (g) | {:.1f}", 80.0 * spec_.material.density_g_cm3 / 1000)),
            std::string::npos);
  for (const char* column :
       {"loaded area (mm2)", "applied force (N)", "max displacement (mm)", "safety factor"})
    EXPECT_NE(md.find(column), std::string::npos) << column;
}

TEST_F(AnalysisReport, HasARowPerCaseAndMarksTheGoverningOne) {
  write_analysis_report(dir_, dir_ / "block.stl", spec_, analysis_);
  const std::string md = markdown();
  ASSERT_EQ(analysis_.fea.cases.size(), 2u);
  const std::string light = case_row(md, "light"), heavy = case_row(md, "heavy (governing)");
  ASSERT_FALSE(light.empty()) << md;
  ASSERT_FALSE(heavy.empty()) << md;  // twice the pressure: half the safety factor
  EXPECT_EQ(light.find("governing"), std::string::npos);
  const fem::CaseResult& l = analysis_.fea.cases[0];
  const fem::CaseResult& h = analysis_.fea.cases[1];
  EXPECT_NEAR(h.min_safety_factor, 0.5 * l.min_safety_factor, 1e-6 * l.min_safety_factor);
  // Each row: its loaded area (8 mm2), its applied force (pressure x area) and its own safety factor.
  EXPECT_NE(light.find("| 8.0 | 8.0 |"), std::string::npos) << light;
  EXPECT_NE(heavy.find("| 8.0 | 16.0 |"), std::string::npos) << heavy;
  EXPECT_NE(light.find(fmt::format("| {:.2f} |", l.min_safety_factor)), std::string::npos) << light;
  EXPECT_NE(heavy.find(fmt::format("| {:.2f} |", h.min_safety_factor)), std::string::npos) << heavy;
}

TEST_F(AnalysisReport, SaysHowTheCastPrintsWhenSliced) {
  write_analysis_report(dir_, dir_ / "block.stl", spec_, analysis_);
  EXPECT_EQ(markdown().find("## Printing"), std::string::npos);
  SliceReport slice;
  slice.program = "PrusaSlicer 2.5.0";
  slice.layer_height_mm = 0.2;
  slice.infill_percent = 100;
  slice.filament_mass_g = 57.26;
  slice.filament_volume_mm3 = 63620;
  slice.print_time_text = "7h 26m 0s";
  write_analysis_report(dir_, dir_ / "block.stl", spec_, analysis_, slice);
  const std::string md = markdown();
  EXPECT_NE(md.find("## Printing (PrusaSlicer 2.5.0"), std::string::npos);
  EXPECT_NE(md.find("0.20 mm layers, 100 % rectilinear infill: 57.3 g of filament (63620 mm³)"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("7h 26m 0s"), std::string::npos);
}

}  // namespace
}  // namespace orthocast::optimize
