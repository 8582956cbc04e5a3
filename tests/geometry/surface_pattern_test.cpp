// The surface pattern (eq. 2, ventilation holes, opening gap) on a cylinder, where every angle is known.
#include "geometry/surface_pattern.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "geometry/cut_feature.hpp"
#include "geometry/solid.hpp"
#include "geometry/pattern_fixtures.hpp"
#include "test_meshes.hpp"

namespace orthocast::geometry {
namespace {

using test::kR, test::kL, test::tube, test::axis, test::params, test::kEnds;

double angle_deg(const Vec3& p) {
  double a = std::atan2(p.y(), p.x()) * 180 / M_PI;
  return a < 0 ? a + 360 : a;
}

TEST(SurfacePattern, HoleCentresLieAtTheAnglesOfEquation2) {
  const PatternParams p = params();
  const HoleLayout layout = plan_ventilation(tube(), axis(), p);
  const double theta = p.ventilation.blank_angle_deg;
  const int m = p.ventilation.holes_per_row;
  EXPECT_NEAR(layout.beta_deg, (360 - 2 * theta) / (m - 1), 1e-12);
  ASSERT_FALSE(layout.rows.empty());
  for (const HoleRow& row : layout.rows) {
    ASSERT_EQ(static_cast<int>(row.hole_centres.size()), m);
    EXPECT_NEAR(angle_deg(row.alpha), 0.0, 0.5);
    for (int j = 0; j < m; ++j) {
      const Vec3& c = row.hole_centres[j];
      EXPECT_NEAR(angle_deg(c), theta + j * layout.beta_deg, 0.5) << "hole " << j;
      EXPECT_NEAR(std::hypot(c.x(), c.y()), kR, 0.05);  // on the surface
      // No hole centre inside the blank strip around the marker direction.
      const double a = angle_deg(c);
      EXPECT_GE(std::min(a, 360 - a), theta - 0.5);
    }
  }
}

TEST(SurfacePattern, RowsAreEquallySpacedInsideTheMargins) {
  const PatternParams p = params();
  const HoleLayout layout = plan_ventilation(tube(), axis(), p);
  EXPECT_NEAR(layout.effective_length_mm, kL - 30, 1e-9);
  EXPECT_EQ(layout.rows.size(), 12u);  // floor(90 / 8) + 1
  for (std::size_t k = 1; k < layout.rows.size(); ++k) {
    EXPECT_NEAR(layout.rows[k].arc_mm - layout.rows[k - 1].arc_mm, 8.0, 0.2);
    EXPECT_NEAR(layout.rows[k].hole_centres[3].z() - layout.rows[k - 1].hole_centres[3].z(), 8.0, 0.2);
  }
  EXPECT_GE(layout.rows.front().arc_mm, 15.0);
  EXPECT_LE(layout.rows.back().arc_mm, kL - 15.0);
}

TEST(SurfacePattern, GapPathIsASmoothCurveOnTheSurfaceFromRimToRim) {
  const HoleLayout layout = plan_ventilation(tube(), axis(), params());
  std::vector<Vec3> alphas;
  for (const HoleRow& row : layout.rows) alphas.push_back(row.alpha);
  const GapPath gap = plan_gap(tube(), alphas, axis(), Vec3::UnitX());
  ASSERT_GT(gap.path.size(), 10u);
  EXPECT_NEAR(gap.path.front().z(), 0, 1e-6);
  EXPECT_NEAR(gap.path.back().z(), kL, 1e-6);
  EXPECT_NEAR(gap.length_mm, kL, 1.0);  // the straight line along the marker side
  for (const Vec3& q : gap.path) {
    EXPECT_NEAR(std::hypot(q.x(), q.y()), kR, 0.1);  // kept on the surface
    // Near the marker line (Dijkstra on the mesh graph plus smoothing is close to, not exactly, the
    // geodesic: ~1.4 mm at most here).
    EXPECT_LT(std::abs(angle_deg(q) > 180 ? angle_deg(q) - 360 : angle_deg(q)), 5.0);
  }
  // No zigzag: the turning angle per mm of path stays small.
  for (std::size_t i = 1; i + 1 < gap.path.size(); ++i) {
    const Vec3 a = gap.path[i] - gap.path[i - 1], b = gap.path[i + 1] - gap.path[i];
    const double turn = std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
    EXPECT_LT(turn / (0.5 * (a.norm() + b.norm())), 5.0) << "at " << i;
  }
}

TEST(SurfacePattern, HolesAreThroughHolesAndTheGapOpensTheCast) {
  const PatternParams p = params();
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, p);
  const std::size_t holes = pattern.holes.size();
  EXPECT_EQ(holes + pattern.holes_dropped, 12u * 10u);
  EXPECT_EQ(pattern.holes_dropped, 0);
  EXPECT_EQ(boundary_loops(pattern.with_holes).size(), 2 + holes);
  EXPECT_EQ(boundary_loops(pattern.with_holes_and_gap).size(), 1 + holes);  // the rims join through the gap
  const SolidParams sp{2.0, 1.0, 3};
  const std::vector<Plane> rims(kEnds.begin(), kEnds.end());
  const CastSolid fea = build_solid(pattern.with_holes, sp, rims);
  const CastSolid cast = build_solid(pattern.with_holes_and_gap, sp, rims);
  const CastSolid plain = build_solid(tube(), sp, rims);
  for (const CastSolid* s : {&fea, &cast}) {
    EXPECT_TRUE(s->report.closed);
    EXPECT_TRUE(s->report.manifold);
    EXPECT_EQ(s->report.self_intersections, 0u);
  }
  EXPECT_EQ(fea.report.genus, static_cast<int>(1 + holes));
  EXPECT_EQ(cast.report.genus, static_cast<int>(holes));
  const double d = p.ventilation.hole_diameter_mm;
  const double nominal = holes * M_PI * d * d / 4 * sp.thickness_mm;
  EXPECT_NEAR(plain.report.volume_mm3 - fea.report.volume_mm3, nominal, 0.10 * nominal);
  EXPECT_GT(fea.report.volume_mm3 - cast.report.volume_mm3, 0.5 * p.gap.width_mm * kL * sp.thickness_mm);
}

// Each boundary loop is matched to the hole that cut it - every hole's rim to its own hole, each once, the end
// rims and the gap to none - and a loop whose corners the remesh pulled inside its circle still to its hole.
TEST(SurfacePattern, EachLoopIsTheRimOfTheHoleThatCutIt) {
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, params());
  for (const SurfaceMesh* cut : {&pattern.with_holes, &pattern.with_holes_and_gap}) {
    const std::vector<std::vector<int>> loops = boundary_loops(*cut);
    const std::vector<int> hole_of = hole_of_boundary_loops(*cut, pattern.holes);
    ASSERT_EQ(hole_of.size(), loops.size());
    std::map<int, int> loops_of_hole;
    for (std::size_t l = 0; l < loops.size(); ++l) {
      if (hole_of[l] < 0) continue;
      ++loops_of_hole[hole_of[l]];
      Vec3 centroid = Vec3::Zero();  // the rim goes round its hole's centre
      for (int v : loops[l]) centroid += cut->vertices[v] / static_cast<double>(loops[l].size());
      EXPECT_LT((centroid - pattern.holes[hole_of[l]].centre).norm(), 0.3 * pattern.holes[hole_of[l]].radius_mm);
    }
    EXPECT_EQ(loops_of_hole.size(), pattern.holes.size());
    for (const auto& [hole, count] : loops_of_hole) EXPECT_EQ(count, 1) << "hole " << hole;
    EXPECT_EQ(loops.size() - pattern.holes.size(), cut == &pattern.with_holes ? 2u : 1u);  // rims (and gap)
  }
  // A square inscribed in a hole's circle, one corner pulled a third of the radius in: still that hole's.
  const Hole& h = pattern.holes.front();
  const Vec3 e1 = h.normal.unitOrthogonal(), e2 = h.normal.cross(e1);
  std::vector<Vec3> square;
  for (int k = 0; k < 4; ++k) {
    const double r = k == 0 ? 2.0 / 3.0 * h.radius_mm : h.radius_mm;
    square.push_back(h.centre + r * (std::cos(k * M_PI / 2) * e1 + std::sin(k * M_PI / 2) * e2));
  }
  std::vector<Vec3> far = square;
  for (Vec3& x : far) x += 50.0 * h.normal;
  EXPECT_EQ(hole_of_loops({square, far, {}}, pattern.holes), (std::vector<int>{0, -1, -1}));
}

// One list of what the pattern cuts: the gap, then every kept hole, each with its id; the topology follows.
TEST(SurfacePattern, ListsEveryFeatureItCutsWithItsId) {
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, params());
  ASSERT_EQ(pattern.features.size(), pattern.holes.size() + 1);
  EXPECT_EQ(pattern.features.front().kind, PatternFeature::Kind::gap);
  for (std::size_t i = 0; i < pattern.features.size(); ++i) {
    const PatternFeature& f = pattern.features[i];
    EXPECT_EQ(f.id, static_cast<int>(i));
    ASSERT_TRUE(f.shape);
    if (f.kind != PatternFeature::Kind::hole) continue;
    const Hole& h = pattern.holes.at(f.hole);
    EXPECT_EQ(f.hole, static_cast<int>(i) - 1);
    EXPECT_EQ(h.feature, f.id);  // the hole knows the feature that made it
    EXPECT_NEAR(f.shape->signed_distance(h.centre), -h.radius_mm, 1e-12);  // its ball
  }
  const int holes = static_cast<int>(pattern.holes.size());
  EXPECT_EQ(pattern_genus(pattern, PatternCut::holes), 1 + holes);
  EXPECT_EQ(pattern_genus(pattern, PatternCut::holes_and_gap), holes);
  EXPECT_FALSE(cuts(pattern.features.front(), PatternCut::holes));  // the fea model bonds the gap
}

TEST(SurfacePattern, HolesTooCloseToTheGapAreDroppedAndCounted) {
  PatternParams p = params();
  p.ventilation.blank_angle_deg = 3;  // the first and last holes of each row sit on the gap
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, p);
  EXPECT_EQ(pattern.holes_dropped, 2 * 12);
  for (const Hole& h : pattern.holes) {
    const double a = angle_deg(h.centre);
    EXPECT_GT(std::min(a, 360 - a), 3.0);
  }
}

TEST(SurfacePattern, BadParametersAreRefused) {
  auto expect = [](PatternParams p, const char* fragment) {
    try {
      plan_ventilation(tube(), axis(), p);
      FAIL() << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  PatternParams p = params();
  p.ventilation.holes_per_row = 1;
  expect(p, "at least 2");
  p = params();
  p.ventilation.blank_angle_deg = 180;
  expect(p, "[0, 180)");
  p = params();
  p.ventilation.hole_diameter_mm = 12;  // 10 holes of 12 mm on a 126 mm loop
  p.ventilation.row_spacing_mm = 14;
  expect(p, "no 1.5 mm ligament");
  p = params();
  p.ventilation.row_spacing_mm = 4;  // rows closer than a hole plus a ligament
  expect(p, "leave no ligament");
  p = params();
  p.marker = Vec3(100, 0, 60);
  expect(p, "off the cast surface");
  p = params();
  p.margin_mm = {70, 70};
  expect(p, "longer than the centerline");
}

TEST(SurfacePattern, HolesSmallAgainstTheEdgesAreRoundPolygons) {
  // 1.2 mm holes in a surface of ~1 mm edges would cut triangles and squares (fewer than min_rim_edges);
  // the refinement round them gives each rim about rim_segments edges, all on the hole's circle.
  PatternParams p = params();
  p.ventilation.hole_diameter_mm = 1.2;
  p.ventilation.row_spacing_mm = 6;
  p.gap.enabled = false;
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, p);
  ASSERT_FALSE(pattern.hole_rims.levels.empty());
  EXPECT_NEAR(pattern.hole_rims.levels.front().edge_mm, M_PI * 1.2 / p.ventilation.rim_segments, 1e-12);
  const auto loops = boundary_loops(pattern.with_holes);
  ASSERT_EQ(loops.size(), 2 + pattern.holes.size());
  // About rim_segments edges (isotropic remeshing keeps edges within 4/5 ... 4/3 of its target); the rims
  // have ~126.
  for (const auto& loop : loops) EXPECT_GE(loop.size(), 3u * p.ventilation.rim_segments / 4);
  const CastSolid s = build_solid(pattern.with_holes, {3.0, 1.0, 3}, {kEnds.begin(), kEnds.end()});
  EXPECT_TRUE(s.report.valid()) << s.report.self_intersections << " self-intersections";
  EXPECT_EQ(s.report.genus, static_cast<int>(1 + pattern.holes.size()));
  // Holes the surface resolves are left alone - unless the remesh after the cut is coarser than the surface
  // (its target decides the rims: 3 mm holes at 2.5 mm edges would keep three or four corners).
  p.ventilation.hole_diameter_mm = 3.0;
  EXPECT_TRUE(make_surface_pattern(tube(), axis(), kEnds, p).hole_rims.levels.empty());
  p.remesh_edge_mm = 2.5;
  EXPECT_FALSE(make_surface_pattern(tube(), axis(), kEnds, p).hole_rims.levels.empty());
}

TEST(SurfacePattern, HoleRimsLieOnTheirCirclesAndTheCastsHaveCastRimSegmentsCorners) {
  PatternParams p = params();
  p.ventilation.hole_diameter_mm = 4.0;  // rims of ~12 corners on the ~1 mm surface
  const SurfacePattern pattern = make_surface_pattern(tube(), axis(), kEnds, p);
  const double r = 0.5 * p.ventilation.hole_diameter_mm;
  auto hole_of = [&](const std::vector<int>& loop, const SurfaceMesh& m) -> const Hole* {
    Vec3 c = Vec3::Zero();
    for (int v : loop) c += m.vertices[v];
    c /= static_cast<double>(loop.size());
    for (const Hole& h : pattern.holes)
      if ((h.centre - c).norm() < 0.5 * r) return &h;
    return nullptr;
  };
  auto check = [&](const SurfaceMesh& m, std::size_t min_corners) {
    int holes = 0;
    for (const auto& loop : boundary_loops(m)) {
      const Hole* h = hole_of(loop, m);
      if (!h) continue;
      ++holes;
      EXPECT_GE(loop.size(), min_corners);
      for (int v : loop) {  // radially about the hole's axis, r from it
        const Vec3 d = m.vertices[v] - h->centre;
        EXPECT_NEAR((d - d.dot(h->normal) * h->normal).norm(), r, 1e-9);
      }
    }
    EXPECT_EQ(holes, static_cast<int>(pattern.holes.size()));
  };
  check(pattern.with_holes, 8);
  check(pattern.with_holes_and_gap, 8);
  // The printable cast: every hole's wall split to cast_rim_segments quads at least, corners on the circle.
  RoundRims round;
  for (const Hole& h : pattern.holes)
    round.centres.push_back(h.centre), round.axes.push_back(h.normal), round.radii_mm.push_back(h.radius_mm);
  round.hole_of_loop = hole_of_boundary_loops(pattern.with_holes_and_gap, pattern.holes);
  round.segments = p.ventilation.cast_rim_segments;
  const std::vector<Plane> rims(kEnds.begin(), kEnds.end());
  const CastSolid cast = build_solid(pattern.with_holes_and_gap, {2.0, 1.0, 3}, rims, round);
  EXPECT_TRUE(cast.report.valid()) << cast.report.self_intersections << " self-intersections";
  EXPECT_EQ(cast.report.genus, static_cast<int>(pattern.holes.size()));
  std::map<int, int> wall_faces;
  for (std::size_t f = 0; f < cast.mesh.triangles.size(); ++f)
    if (cast.face_kind[f] == SolidFace::wall && !cast.loop_is_rim[cast.wall_loop[f]])
      ++wall_faces[cast.wall_loop[f]];
  ASSERT_GE(wall_faces.size(), pattern.holes.size());
  int round_walls = 0;
  for (const auto& [loop, faces] : wall_faces) round_walls += faces >= 2 * p.ventilation.cast_rim_segments;
  EXPECT_EQ(round_walls, static_cast<int>(pattern.holes.size())) << wall_faces.size() << " wall loops";
  const CastSolid faceted = build_solid(pattern.with_holes_and_gap, {2.0, 1.0, 3}, rims);
  EXPECT_NEAR(cast.report.volume_mm3, faceted.report.volume_mm3, 0.01 * faceted.report.volume_mm3);
  EXPECT_LT(cast.report.volume_mm3, faceted.report.volume_mm3);  // round holes remove a little more
}

}  // namespace
}  // namespace orthocast::geometry
