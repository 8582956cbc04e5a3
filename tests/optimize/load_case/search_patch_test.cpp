// The search's patch: the fea model within a ball round the loaded holes, closed and clamped at the cut.
#include "optimize/load_case/search_patch.hpp"

#include <gtest/gtest.h>

#include "optimize/optimize_fixtures.hpp"
#include "optimize/pipeline/design.hpp"

namespace orthocast::optimize {
namespace {

using test::cylinder_scan;
using test::tiny_config;

TEST(SearchPatch, IsTheFeaModelNearTheLoadedHolesClampedAtTheCut) {
  const DesignConfig config = tiny_config(0.5);
  const DesignResult design = run_design(cylinder_scan(), config);
  ASSERT_TRUE(design.pattern);
  const double radius = 14.0;
  const SearchPatch patch =
      search_patch(*design.pattern, design.fine_clip.centerline,
                   {design.fine_clip.ends.first, design.fine_clip.ends.second}, config, radius);
  EXPECT_TRUE(patch.solid.report.valid());
  EXPECT_LT(patch.solid.mesh.triangles.size(), design.fea_model.mesh.triangles.size() / 2);
  // The ball (its radius may grow a little where the sphere grazes a hole) ...
  EXPECT_GE(patch.radius_mm, radius);
  auto distance = [&](const geometry::Vec3& x) {
    double d = 1e300;
    for (const geometry::Vec3& c : patch.centres) d = std::min(d, (x - c).norm());
    return d;
  };
  ASSERT_EQ(patch.centres.size(), design.load.loaded_holes.size());
  for (const geometry::Vec3& v : patch.solid.mesh.vertices)
    EXPECT_LE(distance(v), patch.radius_mm + config.solid.thickness_mm + 0.5);
  // ... round the same loaded holes, whose rings hold the area they hold on the whole fea model (up to the
  // offset, whose smoothed directions differ a little near the cut) ...
  EXPECT_EQ(patch.load.loaded_holes, design.load.loaded_holes);
  EXPECT_NEAR(patch.load.loaded_area_mm2, design.load.loaded_area_mm2, 0.01 * design.load.loaded_area_mm2);
  // ... clamped on the cut's wall, which reaches the sphere.
  EXPECT_GT(patch.cut_wall_triangles, 0u);
  EXPECT_GE(patch.load.fixed_triangles.size(), patch.cut_wall_triangles);
  std::size_t on_sphere = 0;
  for (int f : patch.load.fixed_triangles) {
    EXPECT_EQ(patch.solid.face_kind[f], geometry::SolidFace::wall);
    for (int v : patch.solid.mesh.triangles[f])
      if (distance(patch.solid.mesh.vertices[v]) >= patch.radius_mm - 1e-6) ++on_sphere;
  }
  EXPECT_GT(on_sphere, 0u);
}

TEST(SearchPatch, NeedsALocalLoad) {
  DesignConfig config = tiny_config(0.5);
  const DesignResult design = run_design(cylinder_scan(), config);
  config.load.holes = 0;  // all holes loaded: no local load, the whole cast is the model
  EXPECT_THROW(search_patch(*design.pattern, design.fine_clip.centerline,
                            {design.fine_clip.ends.first, design.fine_clip.ends.second}, config, 14.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::optimize
