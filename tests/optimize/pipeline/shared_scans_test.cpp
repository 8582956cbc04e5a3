// Solids from the shared limb meshes at the walls where their shells meet themselves (a real scan's
// wrinkles under 4 mm, a MakeHuman knee under 3 mm): every one closed, manifold, outward and free of
// self-intersections, with holes and gap. The full grid (every scan and thickness) is validation/scan_matrix.
#include <gtest/gtest.h>

#include "geometry/scan_import.hpp"
#include "optimize/pipeline/design.hpp"
#include "shared_data.hpp"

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

}  // namespace
}  // namespace orthocast::optimize
