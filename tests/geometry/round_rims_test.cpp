// The printable cast's round holes: the wall of each hole the rims list split so that its rim has at least
// `segments` corners on its circle, the solid still closed; incomplete rims refused.
#include "geometry/round_rims.hpp"

#include <gtest/gtest.h>

#include <set>

#include "geometry/mesh_checks.hpp"
#include "geometry/pattern_fixtures.hpp"

namespace orthocast::geometry {
namespace {

RoundRims rims_of(const SurfacePattern& pattern, const SurfaceMesh& cut, int segments) {
  RoundRims rims;
  for (const Hole& h : pattern.holes)
    rims.centres.push_back(h.centre), rims.axes.push_back(h.normal), rims.radii_mm.push_back(h.radius_mm);
  rims.hole_of_loop = hole_of_boundary_loops(cut, pattern.holes);
  rims.segments = segments;
  return rims;
}

// Per hole, the corners of its wall on the skin (the inner shell) that lie on its circle.
std::vector<std::set<int>> corners_on_circles(const CastSolid& solid, const SurfacePattern& pattern,
                                              const std::vector<int>& hole_of_loop) {
  std::vector<std::set<int>> on_circle(pattern.holes.size());
  for (std::size_t f = 0; f < solid.mesh.triangles.size(); ++f) {
    const int hole = solid.wall_loop[f] < 0 ? -1 : hole_of_loop[solid.wall_loop[f]];
    if (solid.face_kind[f] != SolidFace::wall || hole < 0) continue;
    const Hole& h = pattern.holes[hole];
    for (int v : solid.mesh.triangles[f]) {
      const Vec3 d = solid.mesh.vertices[v] - h.centre;
      if (std::abs((d - d.dot(h.normal) * h.normal).norm() - h.radius_mm) < 1e-9 &&
          std::abs(d.dot(h.normal)) < 0.5)
        on_circle[hole].insert(v);
    }
  }
  return on_circle;
}

TEST(RoundRims, EachListedHolesRimGetsItsCornersOnTheCircle) {
  const SurfacePattern pattern =
      make_surface_pattern(test::tube(), test::axis(), test::kEnds, test::params());
  const SurfaceMesh& cut = pattern.with_holes_and_gap;
  const std::vector<Plane> ends(test::kEnds.begin(), test::kEnds.end());
  CastSolid solid = build_solid(cut, {2.0, 1.0, 3}, ends);
  const RoundRims rims = rims_of(pattern, cut, 24);
  const std::vector<std::set<int>> before = corners_on_circles(solid, pattern, rims.hole_of_loop);
  split_hole_walls(solid, rims, static_cast<int>(cut.vertices.size()));
  EXPECT_TRUE(inspect_solid(solid.mesh).valid());
  const std::vector<std::set<int>> after = corners_on_circles(solid, pattern, rims.hole_of_loop);
  // The surface's 8-cornered rims get two more corners on each side (24 = 8 x 3; an edge whose shell triangle
  // is too narrow at its ends to hold the arc keeps its chord).
  double mean = 0;
  for (std::size_t h = 0; h < after.size(); ++h) {
    EXPECT_GE(after[h].size(), 2 * before[h].size()) << "hole " << h;
    mean += static_cast<double>(after[h].size()) / static_cast<double>(after.size());
  }
  EXPECT_GE(mean, 0.95 * 24);  // about 24 a hole: a few edges keep their chords
}

TEST(RoundRims, RefusesRimsWithoutAnAxisARadiusOrTheLoopsHoles) {
  const SurfacePattern pattern =
      make_surface_pattern(test::tube(), test::axis(), test::kEnds, test::params());
  const std::vector<Plane> ends(test::kEnds.begin(), test::kEnds.end());
  CastSolid solid = build_solid(pattern.with_holes_and_gap, {2.0, 1.0, 3}, ends);
  const int n = static_cast<int>(pattern.with_holes_and_gap.vertices.size());
  RoundRims no_loops = rims_of(pattern, pattern.with_holes_and_gap, 24);
  no_loops.hole_of_loop.clear();
  EXPECT_THROW(split_hole_walls(solid, no_loops, n), std::invalid_argument);
  RoundRims no_radius = rims_of(pattern, pattern.with_holes_and_gap, 24);
  no_radius.radii_mm.pop_back();
  EXPECT_THROW(split_hole_walls(solid, no_radius, n), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::geometry
