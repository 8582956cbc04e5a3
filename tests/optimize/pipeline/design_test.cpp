// The whole design pipeline on a small real limb mesh (the coarse MakeHuman forearm, 3.7k triangles).
#include "optimize/pipeline/design.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "expect_error.hpp"
#include "geometry/mesh_io.hpp"
#include "optimize/pipeline/design_outputs.hpp"
#include "shared_data.hpp"
#include "test_meshes.hpp"

namespace orthocast::optimize {
namespace {

namespace fs = std::filesystem;

const fs::path kCoarseForearm = fs::path(ORTHOCAST_SHARED_DATA) / "forearm_hand_coarse.stl";

// Clip planes at 12 % and 95 % of the elbow->wrist axis (../shared/data/README.md landmarks).
DesignConfig forearm_config() {
  DesignConfig c = parse_design_config(R"({
    "clip": [{"point": [327.10, 336.81, 32.70], "normal": [0.5226, -0.4599, 0.7179]},
             {"point": [425.28, 250.41, 167.57], "normal": [-0.5226, 0.4599, -0.7179]}],
    "remesh": {"target_edge_mm": 2.0, "iterations": 2}})");
  return c;
}

class Design : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(kCoarseForearm)) return;
    scan_ = new geometry::ImportedScan(geometry::import_scan(kCoarseForearm, {}));
    result_ = new DesignResult(run_design(*scan_, forearm_config()));
  }
  static void TearDownTestSuite() {
    delete scan_;
    delete result_;
  }
  void SetUp() override { ORTHOCAST_REQUIRE_SHARED_DATA(kCoarseForearm); }
  static geometry::ImportedScan* scan_;
  static DesignResult* result_;
};
geometry::ImportedScan* Design::scan_ = nullptr;
DesignResult* Design::result_ = nullptr;

TEST_F(Design, ForearmCastIsAClosedValidSolid) {
  const geometry::SolidReport& s = result_->solid.report;
  EXPECT_TRUE(s.closed);
  EXPECT_TRUE(s.manifold);
  EXPECT_TRUE(s.outward);
  EXPECT_EQ(s.self_intersections, 0u);
  EXPECT_EQ(s.components, 1);
  EXPECT_EQ(s.genus, 1);
  EXPECT_NO_THROW(require_valid_solid(*result_));
  EXPECT_NEAR(result_->solid.thickness_mean_mm, 2.0, 0.05);
  EXPECT_DOUBLE_EQ(result_->mass_g, s.volume_mm3 * 0.90 / 1000.0);
  // A 2 mm shell: volume ~ thickness x mean of inner and outer area / 2 ... within 10 % of area x t / 2.
  EXPECT_NEAR(s.volume_mm3, 0.5 * s.surface_area_mm2 * 2.0, 0.1 * s.volume_mm3);
}

TEST_F(Design, ASolidOfTheWrongTopologyIsRefusedNamingWhatToChange) {
  // The solids' reports as a bridged gap, merged holes or a solid in pieces would leave them: closed and
  // free of self-intersections, but not the shape the pattern makes.
  DesignResult r = *result_;
  const auto check = [&] { require_valid_solid(r); };
  r.pattern.emplace();
  r.pattern->holes.resize(3);
  r.pattern->gap.path = {geometry::Vec3(0, 0, 0), geometry::Vec3(0, 0, 10)};
  using Kind = geometry::PatternFeature::Kind;
  r.pattern->features = {{Kind::gap, 0, -1, nullptr}, {Kind::hole, 1, 0, nullptr}, {Kind::hole, 2, 1, nullptr},
                         {Kind::hole, 3, 2, nullptr}};
  r.solid.report.genus = 3;      // three through-holes, the gap cuts the tube open
  r.fea_model.report.genus = 4;  // ... and the tube's own handle (gap bonded)
  EXPECT_NO_THROW(check());
  r.solid.report.genus = 4;
  test::expect_error<std::runtime_error>(check, "bridges the opening gap; widen gap.width_mm");
  r.solid.report.genus = 2;
  test::expect_error<std::runtime_error>(check, "holes merged or did not cut through");
  r.solid.report.genus = 3;
  r.fea_model.report.components = 2;
  test::expect_error<std::runtime_error>(check, "fea model comes out in 2 pieces");
}

TEST_F(Design, CenterlineRunsAlongTheForearm) {
  const geometry::Vec3 axis(0.5226, -0.4599, 0.7179);
  const auto& cl = result_->fine_clip.centerline;
  const geometry::Vec3 chord = (cl.points.back() - cl.points.front()).normalized();
  EXPECT_GT(chord.dot(axis.normalized()), 0.97);
  // 83 % of the 226.4 mm elbow-wrist distance, less what the fine clip trims.
  EXPECT_GT(cl.length_mm, 150);
  EXPECT_LT(cl.length_mm, 200);
  for (double r : cl.radius_mm) {
    EXPECT_GT(r, 10);
    EXPECT_LT(r, 60);
  }
}

TEST_F(Design, RotatedAndMovedScanGivesTheSameVolume) {
  const auto T = test::some_rigid_motion();
  geometry::ImportedScan moved = *scan_;
  moved.mesh = test::transformed(scan_->mesh, T);
  DesignConfig c = forearm_config();
  for (auto& p : c.clip) {
    p.point = T * p.point;
    p.normal = T.linear() * p.normal;
  }
  const DesignResult r = run_design(moved, c);
  EXPECT_NEAR(r.solid.report.volume_mm3, result_->solid.report.volume_mm3,
              0.005 * result_->solid.report.volume_mm3);
}

TEST_F(Design, ClipPlaneMissingTheScanIsAnError) {
  DesignConfig c = forearm_config();
  // A plane far beyond the scan: the whole limb lies on its removed side.
  c.clip[0].point = geometry::Vec3(2000, 0, 0);
  EXPECT_THROW(run_design(*scan_, c), std::invalid_argument);
}

TEST_F(Design, OutputsAreWrittenAndComplete) {
  const fs::path out = fs::path(::testing::TempDir()) / "design_outputs";
  fs::remove_all(out);
  write_design_outputs(out, kCoarseForearm, forearm_config(), *result_, true);
  for (const char* f : {"cast.stl", "design.json", "raw_clip.stl", "fine_clip.stl", "flared.stl",
                        "remeshed.stl", "centerline.vtk"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const geometry::ImportedScan back = geometry::import_scan(out / "cast.stl", {});
  EXPECT_EQ(back.mesh.triangles.size(), result_->solid.mesh.triangles.size());
  const std::string json = design_report_json(kCoarseForearm, forearm_config(), *result_);
  for (const char* key :
       {"\"centerline\"", "\"length_mm\"", "\"ends\"", "\"self_intersections\"", "\"volume_mm3\"",
        "\"surface_area_mm2\"", "\"mass_g\"", "\"thickness_mm\"", "\"timings_s\"", "\"units\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  fs::remove_all(out);
}

}  // namespace
}  // namespace orthocast::optimize
