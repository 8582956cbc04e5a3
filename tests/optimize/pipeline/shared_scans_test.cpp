// Solids from the shared limb meshes at the walls where their shells meet themselves (a real scan's
// wrinkles under 4 mm, a MakeHuman knee under 3 mm): every one closed, manifold, outward and free of
// self-intersections, with holes and gap. The full grid (every scan and thickness) is validation/scan_matrix.
#include <gtest/gtest.h>

#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/pipeline/design.hpp"
#include "shared_data.hpp"
#include "test_meshes.hpp"

namespace orthocast::optimize {
namespace {

using geometry::Plane;
using geometry::Vec3;

// The clip planes and marker validation/scan_matrix derives from the landmarks of ../shared/data/README.md.
struct SharedCase {
  const char* scan;
  std::array<Plane, 2> clip;
  Vec3 marker;
  double thickness_mm;
};

void expect_clean_solid(const SharedCase& c) {
  const auto path = test::shared_data(c.scan);
  DesignConfig config =
      load_design_config(std::filesystem::path(ORTHOCAST_SOURCE_DIR) / "tools/examples/forearm.json");
  config.clip = c.clip;
  config.marker = c.marker;
  config.solid.thickness_mm = c.thickness_mm;
  config.remesh.target_edge_mm = 1.5;  // coarser than the default, to keep the test short
  const DesignResult r = run_design(path, config, {});
  ASSERT_TRUE(r.pattern);
  EXPECT_GT(r.pattern->holes.size(), 50u);
  for (const geometry::CastSolid* s : {&r.solid, &r.fea_model})
    EXPECT_TRUE(s->report.valid()) << c.scan << ": " << s->report.self_intersections << " self-intersections";
  EXPECT_EQ(r.solid.report.genus, static_cast<int>(r.pattern->holes.size()));
  EXPECT_EQ(r.fea_model.report.genus, static_cast<int>(r.pattern->holes.size()) + 1);
  EXPECT_NEAR(r.solid.thickness_mean_mm, c.thickness_mm, 0.02 * c.thickness_mm);
}

TEST(SharedScans, AmpScanResidualLimbAtFourMillimetres) {
  ORTHOCAST_REQUIRE_SHARED_DATA(test::shared_data("ampscan_limb_b.stl"));
  expect_clean_solid({"ampscan_limb_b.stl",
                      {Plane{Vec3(0, 0, -170), Vec3::UnitZ()}, Plane{Vec3(0, 0, 20), -Vec3::UnitZ()}},
                      Vec3(43.57, 0.84, -71.16),
                      4.0});
}

TEST(SharedScans, LowerLegAtThreeMillimetres) {
  ORTHOCAST_REQUIRE_SHARED_DATA(test::shared_data("lowerleg_foot_coarse.stl"));
  const Vec3 knee(158.1, -369.5, 32.0), ankle(219.6, -744.8, -0.9);
  const Vec3 axis = (ankle - knee).normalized();
  expect_clean_solid({"lowerleg_foot_coarse.stl",
                      {Plane{knee + 0.12 * (ankle - knee), axis}, Plane{knee + 0.85 * (ankle - knee), -axis}},
                      Vec3(185.89, -550.71, 38.84),
                      3.0});
}

// A depth camera's forearm (validation/depth_camera_study.py): ~10 mm facets, 0.5 mm noise, a flap pinched 40
// mm beyond the elbow; the default design at 3 mm gives a valid cast with holes and gap, the pinch never
// read.
TEST(SharedScans, DepthCameraForearmAtThreeMillimetresWithDefaults) {
  const auto coarse = test::shared_data("forearm_hand_coarse.stl");
  ORTHOCAST_REQUIRE_SHARED_DATA(coarse);
  geometry::ImportParams as_is;
  as_is.smoothing.steps = 0;
  const geometry::SurfaceMesh scan = test::depth_camera_scan(geometry::import_scan(coarse, as_is).mesh, 10.0,
                                                             0.5, Vec3(292.0, 367.7, -15.5));
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "depth_camera_forearm.stl";
  geometry::write_stl(file, scan);
  DesignConfig config =
      load_design_config(std::filesystem::path(ORTHOCAST_SOURCE_DIR) / "tools/examples/forearm.json");
  config.solid.thickness_mm = 3.0;
  const DesignResult r = run_design(file, config);
  std::filesystem::remove(file);
  EXPECT_NO_THROW(require_valid_solid(r));
  EXPECT_EQ(r.input.repairs.total(), 0u);  // the pinch is beyond the region
  EXPECT_GT(r.input.smoothing.refined_to_edge_mm, 0.0);
  ASSERT_TRUE(r.pattern);
  EXPECT_GT(r.pattern->holes.size(), 150u);
  EXPECT_EQ(r.solid.report.genus, static_cast<int>(r.pattern->holes.size()));
}

// A config the cli sweep found (validation/sweep_cases/, validation/README "cli_sweep.py").
DesignConfig sweep_case_config(const std::string& file) {
  return load_design_config(std::filesystem::path(ORTHOCAST_SOURCE_DIR) / "validation/sweep_cases" / file);
}

// A sweep config (validation/sweep_cases/tetgen_segfault_forearm_hand_coarse.json) whose stitched fea model held a
// cap - a vertex almost on its opposite edge - that made TetGen abort: the solid stage flips it away.
TEST(SharedScans, ASweepConfigWhoseFeaModelHeldACapComesOutWithoutOne) {
  const auto coarse = test::shared_data("forearm_hand_coarse.stl");
  ORTHOCAST_REQUIRE_SHARED_DATA(coarse);
  const DesignConfig config = sweep_case_config("tetgen_segfault_forearm_hand_coarse.json");
  const DesignResult r = run_design(coarse, config);
  EXPECT_NO_THROW(require_valid_solid(r));
  for (const geometry::CastSolid* s : {&r.solid, &r.fea_model}) EXPECT_EQ(s->report.caps, 0u);
  ASSERT_TRUE(r.pattern);
  EXPECT_EQ(r.fea_model.report.genus, static_cast<int>(r.pattern->holes.size()) + 1);
}

// Two sweep configs whose features are narrow against the surface edges: a 1.1 mm gap on a 2.2 mm remesh
// (AmpScan b; the cut's interpolated gap edges stood half-way into the gap and an edge across it was left
// whole, so the walls met and the gap was bridged) and 2.7 mm holes on a 2 mm remesh (the coarse forearm;
// the rims came out of the cut so far inside their circles that the remesh collapsed two into slits). Both
// give valid casts of the pattern's topology: the gap cuts the cast open, every hole goes through.
TEST(SharedScans, SweepConfigsWithFeaturesNarrowAgainstTheEdgesGiveValidCastsOfThePatternsTopology) {
  for (const auto& [scan, config_file] :
       {std::pair{"ampscan_limb_b.stl", "flare_si_ampscan_limb_b.json"},
        std::pair{"forearm_hand_coarse.stl", "slit_holes_forearm_hand_coarse.json"}}) {
    const auto path = test::shared_data(scan);
    ORTHOCAST_REQUIRE_SHARED_DATA(path);
    const DesignConfig config = sweep_case_config(config_file);
    const DesignResult r = run_design(path, config);
    EXPECT_NO_THROW(require_valid_solid(r)) << config_file;
    ASSERT_TRUE(r.pattern);
    EXPECT_EQ(r.solid.report.genus, static_cast<int>(r.pattern->holes.size())) << config_file;
    EXPECT_EQ(r.fea_model.report.genus, static_cast<int>(r.pattern->holes.size()) + 1) << config_file;
  }
}

}  // namespace
}  // namespace orthocast::optimize
