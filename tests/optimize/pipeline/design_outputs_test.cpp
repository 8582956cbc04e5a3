// What `orthocast design` writes, on the tiny ventilated cylinder: every file, design.json's sections agree
// with the result, loads.json round-trips, and an invalid design writes nothing.
#include "optimize/pipeline/design_outputs.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <fstream>
#include <nlohmann/json.hpp>

#include "optimize/load_case/analysis_spec.hpp"
#include "optimize/optimize_fixtures.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

class DesignOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    design_ = new DesignResult(run_design(test::cylinder_scan(), test::tiny_config(1.0)));
  }
  static void TearDownTestSuite() { delete design_; }
  void SetUp() override {
    // One folder per test: ctest runs the tests of this suite in parallel processes.
    out_ = fs::path(::testing::TempDir()) / (std::string("orthocast_design_outputs_") +
                                             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  static DesignResult* design_;
  fs::path out_;
};
DesignResult* DesignOutputs::design_ = nullptr;

TEST_F(DesignOutputs, WritesEveryFileAndDesignJsonAgreesWithTheResult) {
  const DesignConfig config = test::tiny_config(1.0);
  ASSERT_TRUE(design_->pattern);
  write_design_outputs(out_, "cylinder.stl", config, *design_, true);
  for (const char* f :
       {"cast.stl", "fea_model.stl", "loads.json", "design.json", "raw_clip.stl", "patterned_surface.stl",
        "slice_loops.vtk", "alpha_points.vtk", "hole_centres.vtk", "gap_path.vtk", "centerline.vtk"})
    EXPECT_TRUE(fs::exists(out_ / f)) << f;
  std::ifstream in(out_ / "design.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["holes"]["count"], design_->pattern->holes.size());
  EXPECT_EQ(j["holes"]["centers"].size(), design_->pattern->holes.size());
  ASSERT_EQ(j["holes"]["feature_ids"].size(), design_->pattern->holes.size());
  for (std::size_t h = 0; h < design_->pattern->holes.size(); ++h)
    EXPECT_EQ(j["holes"]["feature_ids"][h], design_->pattern->holes[h].feature);
  EXPECT_DOUBLE_EQ(j["solid"]["volume_mm3"].get<double>(), design_->solid.report.volume_mm3);
  EXPECT_DOUBLE_EQ(j["solid"]["mass_g"].get<double>(), design_->mass_g);
  EXPECT_EQ(j["fea_model"]["genus"], design_->fea_model.report.genus);
  EXPECT_DOUBLE_EQ(j["load"]["loaded_area_mm2"].get<double>(), design_->load.loaded_area_mm2);
  EXPECT_EQ(j["config"], nlohmann::json::parse(design_config_json(config)));
  EXPECT_EQ(j["units"]["length"], "mm");
  EXPECT_TRUE(j["gap"].contains("path"));
  // loads.json is the load case analyze takes: the same spec after a round trip.
  const fem::AnalysisSpec spec = load_analysis_spec(out_ / "loads.json");
  EXPECT_EQ(spec.cases.at(0).fixed.at(0).triangles, design_->load.fixed_triangles);
  EXPECT_EQ(spec.cases.at(0).pressure.at(0).faces.triangles, design_->load.pressure_triangles);
  // Each pressure ring names the hole feature it is round.
  const auto& rings = spec.cases.at(0).pressure.at(0).rings;
  ASSERT_EQ(rings.size(), design_->load.loaded_holes.size());
  for (std::size_t k = 0; k < rings.size(); ++k)
    EXPECT_EQ(rings[k].label,
              "hole feature " + std::to_string(design_->pattern->holes[design_->load.loaded_holes[k]].feature));
}

TEST_F(DesignOutputs, AnInvalidSolidWritesNothing) {
  DesignResult bad = *design_;
  bad.solid.report.self_intersections = 3;
  EXPECT_THROW(write_design_outputs(out_, "cylinder.stl", test::tiny_config(1.0), bad, false),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(out_));
}

}  // namespace
}  // namespace orthocast::optimize
