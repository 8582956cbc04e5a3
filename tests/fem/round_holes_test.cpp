// Round holes: the radial map from a hole's facets onto its circle, and the stress concentration of a
// round hole in a plate under tension against Howland's / Peterson's Kt.
#include "fem/round_holes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "expect_error.hpp"
#include "fem/analysis.hpp"
#include "fem/fem_meshes.hpp"
#include "fem/tetgen_mesher.hpp"

namespace orthocast::fem {
namespace {

constexpr double kPi = 3.14159265358979323846;

RoundHole z_hole(const test::HolePlate& plate, double radius_mm) {
  RoundHole hole;
  hole.axis = Vec3::UnitZ();
  hole.radius_mm = radius_mm;
  hole.wall.kind = Selector::Kind::triangles;
  hole.wall.triangles = plate.wall;
  return hole;
}

double radius(const Vec3& p) { return std::hypot(p.x(), p.y()); }

TEST(HoleRounding, PutsTheWallOnItsCylinderAndLeavesCornersOnItAndFarPointsAlone) {
  const test::HolePlate plate = test::plate_with_hole(20, 20, 2, 6, 8, 3);  // an octagonal hole, r = 3
  const HoleRounding rounding(plate.points, plate.triangles, {z_hole(plate, 3.0)});
  EXPECT_EQ(rounding.rounded(), 1);
  EXPECT_NEAR(rounding.max_gap_mm(), 3 * (1 - std::cos(kPi / 8)), 1e-9);
  const double side = 2 * 3 * std::sin(kPi / 8);  // the fall-off length L
  for (const Vec3& p : plate.points)
    if (radius(p) < 3 + 1e-9 || radius(p) > 3 + side)
      EXPECT_LT((rounding(p) - p).norm(), 1e-12);  // the wall's corners, and points beyond the fall-off
    else
      EXPECT_GE(radius(rounding(p)), radius(p));  // shells on a corner's ray: the kink averaged away
  for (int i = 0; i < 8; ++i)
    for (double f : {0.25, 0.5, 0.8})
      for (double z : {0.0, 0.7, 2.0}) {  // along each side, on both rims and up the wall
        const double a0 = 2 * kPi * i / 8, a1 = 2 * kPi * (i + 1) / 8;
        const Vec3 side = (1 - f) * Vec3(3 * std::cos(a0), 3 * std::sin(a0), z) +
                          f * Vec3(3 * std::cos(a1), 3 * std::sin(a1), z);
        const Vec3 round = rounding(side);
        EXPECT_NEAR(radius(round), 3.0, 1e-9);
        EXPECT_NEAR(round.z(), z, 1e-12);
        EXPECT_NEAR(std::atan2(round.y(), round.x()), std::atan2(side.y(), side.x()), 1e-12);  // radial
      }
  // Off the wall the move falls off and stays one-to-one along a ray through a side's middle.
  const double phi = 2 * kPi / 16;
  double last = 0;
  for (double rho = 3 * std::cos(kPi / 8) + 1e-9; rho < 12; rho += 0.01) {
    const Vec3 p(rho * std::cos(phi), rho * std::sin(phi), 2.0);
    const double moved = radius(rounding(p));
    EXPECT_GT(moved, last);
    last = moved;
    if (rho > 3 + 2 * 3 * std::sin(kPi / 8)) {
      EXPECT_NEAR(moved, rho, 1e-12);  // beyond a side's length
    }
  }
}

TEST(HoleRounding, MovesCornersOffTheCircleOntoIt) {
  test::HolePlate plate = test::plate_with_hole(20, 20, 2, 6, 8, 3);
  for (int t : plate.wall)
    for (int v : plate.triangles[t])
      if (std::abs(radius(plate.points[v]) - 3) < 1e-9 &&
          std::lround(std::atan2(plate.points[v].y(), plate.points[v].x()) / (kPi / 4)) % 2) {
        plate.points[v].head<2>() *= 0.93;  // every other corner inside the circle
      }
  const HoleRounding rounding(plate.points, plate.triangles, {z_hole(plate, 3.0)});
  EXPECT_GT(rounding.max_gap_mm(), 3 - 0.93 * 3);  // a side's middle is further in than its corners
  EXPECT_LT(rounding.max_gap_mm(), 3 - 0.93 * 3 * std::cos(kPi / 8));
  for (int t : plate.wall)
    for (int v : plate.triangles[t]) {
      EXPECT_NEAR(radius(rounding(plate.points[v])), 3.0, 1e-9);
      const Vec3 mid = 0.5 * (plate.points[plate.triangles[t][0]] + plate.points[plate.triangles[t][1]]);
      EXPECT_NEAR(radius(rounding(mid)), 3.0, 1e-9);
    }
}

// A twisted hole: the upper rim's corners turned 5° against the lower's, so the wall's facets are not the
// blend of the two rims' polygons the map interpolates. Given the split surface's source triangles, every
// point of the split wall lands on the cylinder; by the map alone the facets' edges stay off it (the
// groove a fine FE mesh resolves as a notch).
TEST(HoleRounding, PutsEveryPointOfATwistedWallOnItsCylinder) {
  test::HolePlate plate = test::plate_with_hole(20, 20, 2, 6, 8, 3);
  std::set<int> wall_points;
  for (int t : plate.wall) wall_points.insert(plate.triangles[t].begin(), plate.triangles[t].end());
  const Eigen::AngleAxisd twist(5.0 * kPi / 180, Vec3::UnitZ());
  for (int v : wall_points)
    if (plate.points[v].z() > 1) plate.points[v] = twist * plate.points[v];
  HoleRounding rounding(plate.points, plate.triangles, {z_hole(plate, 3.0)});
  ASSERT_EQ(rounding.rounded(), 1);
  SplitSurface split = split_surface_to_size(plate.points, plate.triangles,
                                             std::vector<double>(plate.points.size(), 0.3));
  std::vector<Vec3> by_map = split.points;
  rounding.apply(split.points, split.triangles, split.source);
  HoleRounding(plate.points, plate.triangles, {z_hole(plate, 3.0)}).apply(by_map, split.triangles);
  const std::set<int> wall(plate.wall.begin(), plate.wall.end());
  double off_exact = 0, off_map = 0;
  int on_wall = 0;
  for (std::size_t t = 0; t < split.triangles.size(); ++t) {
    if (!wall.count(split.source[t])) continue;
    for (int v : split.triangles[t]) {
      off_exact = std::max(off_exact, std::abs(radius(split.points[v]) - 3.0));
      off_map = std::max(off_map, std::abs(radius(by_map[v]) - 3.0));
      ++on_wall;
    }
  }
  EXPECT_GT(on_wall, 100);
  EXPECT_LT(off_exact, 1e-12);
  EXPECT_GT(off_map, 1e-3);  // the interpolated map alone leaves the twisted facets' edges off the cylinder
}

TEST(HoleRounding, RefusesARadiusOfZeroAndLeavesAWallThatIsNotARingRoundItsAxisFaceted) {
  const test::HolePlate plate = test::plate_with_hole(20, 20, 2, 6, 8, 3);
  test::expect_invalid([&] { HoleRounding(plate.points, plate.triangles, {z_hole(plate, 0.0)}); },
                       "round hole 0: its radius must be > 0 mm");
  RoundHole off_axis = z_hole(plate, 3.0);
  off_axis.centre = Vec3(8, 0, 0);  // the wall is on one side of this axis
  const HoleRounding rounding(plate.points, plate.triangles, {off_axis});
  EXPECT_EQ(rounding.rounded(), 0);
  EXPECT_EQ(rounding.skipped(), 1);
  for (const Vec3& p : plate.points) EXPECT_EQ(rounding(p), p);
}

// A 4 mm hole in a 20 mm wide, 40 mm long, 1 mm thick plate under 1 MPa tension: Howland's / Peterson's
// (Pilkey, Peterson's Stress Concentration Factors, chart 4.1) Kt_n = 3 - 3.14 (d/W) + 3.667 (d/W)^2 - 1.527
// (d/W)^3 on the net section, so the peak hoop stress is Kt_n / (1 - d/W) MPa. ν = 0 makes the plane-stress
// answer the exact 3D one (no thickness effect, and the clamped end constrains nothing). The hole is a 12-gon
// rounded by the map as the surface is split, meshed at 0.5 mm; left faceted, the same mesh puts a singular
// peak at its corners. The converged study is validation/kt_benchmark (within 2 %).
TEST(HoleRounding, APlateWithARoundHoleInTensionGivesPetersonsKt) {
  const double L = 40, W = 20, d = 4, q = d / W;
  const test::HolePlate plate = test::plate_with_hole(L, W, 1.0, d, 12, 3);
  AnalysisSpec spec;
  spec.material.nu = 0;
  spec.mesh.keep_surface = false;
  spec.mesh.max_edge_mm = 3.0;
  Selector clamped, pulled, near_hole;
  clamped.kind = pulled.kind = Selector::Kind::plane;
  clamped.point = Vec3(-L / 2, 0, 0), pulled.point = Vec3(L / 2, 0, 0);
  clamped.direction = pulled.direction = Vec3::UnitX();
  near_hole.kind = Selector::Kind::sphere;
  near_hole.radius_mm = d;
  spec.cases.emplace_back().fixed = {clamped};
  spec.cases.back().pressure = {{-1.0, pulled}};
  spec.local_size = {{near_hole, 0.5}};
  spec.round_holes = {z_hole(plate, d / 2)};
  const AnalysisResult r = analyze_surface(plate.points, plate.triangles, spec);
  const double kt_net = 3 - 3.14 * q + 3.667 * q * q - 1.527 * q * q * q;
  const double peak = kt_net / (1 - q);
  EXPECT_EQ(r.round_holes, 1);
  EXPECT_NEAR(r.max_von_mises_gauss_mpa, peak, 0.03 * peak);
  EXPECT_NEAR(r.max_von_mises_nodal_mpa, peak, 0.08 * peak);           // nodal averages: coarser at this mesh
  EXPECT_LT(std::abs(radius(r.max_von_mises_gauss_at) - d / 2), 0.2);  // at the hole's edge
  EXPECT_LT(std::abs(r.max_von_mises_gauss_at.y()), 0.1 * d + d / 2);  // across the load
  EXPECT_GT(std::abs(r.max_von_mises_gauss_at.y()), 0.4 * d);
  spec.round_holes.clear();
  const AnalysisResult faceted = analyze_surface(plate.points, plate.triangles, spec);
  EXPECT_GT(faceted.max_von_mises_gauss_mpa, 1.15 * peak);
}

}  // namespace
}  // namespace orthocast::fem
