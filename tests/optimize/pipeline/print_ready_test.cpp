// Print-ready outputs: the clearance moves the cast off the skin, the cast is posed for the printer, and the
// slicer's print time is read as PrusaSlicer writes it.
#include <gtest/gtest.h>

#include <cmath>

#include "optimize/optimize_fixtures.hpp"
#include "optimize/pipeline/design.hpp"
#include "optimize/pipeline/slicer.hpp"

namespace orthocast::optimize {
namespace {

// Mean distance from the z axis of the vertices with z in [30, 50] (the cylinder's middle).
double mean_radius(const geometry::SurfaceMesh& m) {
  double sum = 0;
  int count = 0;
  for (const geometry::Vec3& p : m.vertices)
    if (p.z() > 30 && p.z() < 50) sum += std::hypot(p.x(), p.y()), ++count;
  return sum / count;
}

TEST(PrintReady, TheClearanceMovesTheCastsInnerSurfaceOffTheSkin) {
  DesignConfig config = test::tiny_config(1.0);
  const DesignResult snug = run_design(test::cylinder_scan(), config);
  config.clearance_mm = 1.5;
  const DesignResult padded = run_design(test::cylinder_scan(), config);
  ASSERT_NO_THROW(require_valid_solid(padded));
  EXPECT_NEAR(mean_radius(snug.remeshed), 20.0, 0.05);
  EXPECT_NEAR(mean_radius(padded.remeshed), 21.5, 0.05);
  EXPECT_NEAR(padded.solid.thickness_mean_mm, config.solid.thickness_mm, 0.05);
  EXPECT_GT(padded.mass_g, snug.mass_g * 1.03);  // a wider tube of the same wall (radius 20 -> 21.5: +7 %)
  EXPECT_EQ(padded.solid.report.genus, static_cast<int>(padded.pattern->holes.size()));
}

TEST(PrintReady, TheCastStandsOnARimOnTheBed) {
  const DesignResult r = run_design(test::cylinder_scan(), test::tiny_config(1.0));
  const geometry::PrintPose& p = r.print;
  double lowest = 1e9;
  for (const geometry::Vec3& v : p.mesh.vertices) lowest = std::min(lowest, v.z());
  EXPECT_EQ(lowest, 0.0);
  EXPECT_GT(p.bed_contact_mm2, 100.0);  // the rim's annulus, ~2 pi r t
  EXPECT_NEAR(p.height_mm, std::abs(r.fine_clip.ends.first.signed_distance(r.fine_clip.ends.second.point)),
              0.5);
  EXPECT_EQ(p.mesh.triangles.size(), r.solid.mesh.triangles.size());
}

TEST(PrintReady, PrintTimesReadAsPrusaSlicerWritesThem) {
  EXPECT_EQ(parse_print_time("7h 54m 47s"), 7 * 3600 + 54 * 60 + 47);
  EXPECT_EQ(parse_print_time("1d 2h 3m 4s"), 86400 + 2 * 3600 + 3 * 60 + 4);
  EXPECT_EQ(parse_print_time("12m 5s"), 12 * 60 + 5);
  EXPECT_EQ(parse_print_time("soon"), -1);
}

}  // namespace
}  // namespace orthocast::optimize
