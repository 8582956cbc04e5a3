// The safety factor's error bar on a submodel: a part cut round the hot spot, driven by the coarse
// displacement.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>

#include "fem/analysis.hpp"
#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

using test::box_surface;
using test::tetgen_params;

// Per triangle of `part`, the triangle of `solid` in whose plane and inside which its centroid lies (-1:
// none, a cut face inside the solid).
std::vector<int> sources_by_centroid(const std::vector<Vec3>& solid_pts,
                                     const std::vector<std::array<int, 3>>& solid,
                                     const std::vector<Vec3>& part_pts,
                                     const std::vector<std::array<int, 3>>& part) {
  std::vector<int> source(part.size(), -1);
  for (std::size_t i = 0; i < part.size(); ++i) {
    const Vec3 c = (part_pts[part[i][0]] + part_pts[part[i][1]] + part_pts[part[i][2]]) / 3.0;
    for (std::size_t t = 0; t < solid.size() && source[i] < 0; ++t) {
      const Vec3 &a = solid_pts[solid[t][0]], &b = solid_pts[solid[t][1]], &d = solid_pts[solid[t][2]];
      const Vec3 n = (b - a).cross(d - a);
      if (std::abs(n.normalized().dot(c - a)) > 1e-9) continue;
      const double area = n.norm();
      const double l0 = (b - c).cross(d - c).dot(n) / (area * area),
                   l1 = (d - c).cross(a - c).dot(n) / (area * area);
      if (l0 >= -1e-9 && l1 >= -1e-9 && 1 - l0 - l1 >= -1e-9) source[i] = static_cast<int>(t);
    }
  }
  return source;
}

// A 40 x 4 x 4 mm cantilever clamped at x = 0 under a 20 N tip force (-z) on x = 40, on 4 mm elements, its
// safety factor beyond an 8 mm band at the clamp.
struct Cantilever {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  AnalysisSpec spec;
};
Cantilever cantilever() {
  Cantilever beam;
  box_surface(40, 4, 4, beam.points, beam.triangles);
  beam.spec.mesh = tetgen_params(4.0, false);
  beam.spec.exclude_near_supports_mm = 8;
  Selector clamp, tip;
  clamp.kind = tip.kind = Selector::Kind::plane;
  clamp.direction = tip.direction = Vec3::UnitX();
  tip.point = Vec3(40, 0, 0);
  beam.spec.cases.push_back(
      {"bent", "rim_force", {clamp}, {}, {}, {{tip, Vec3(0, 0, -20), 0, Vec3::UnitX()}}});
  return beam;
}

// A 40 x 4 x 4 mm cantilever clamped at x = 0 under a 20 N tip force (-z) on x = 40, its safety factor beyond
// an 8 mm band at the clamp (the hot spot on the top or bottom face at x = 8). The submodel is the first
// 20 mm of the beam (its own clamp, the cut at x = 20 carrying the coarse displacement); halved at the hot
// spot (here to 0.8 of its element, to keep the test small) it gives the stress the whole beam gives with the
// same ball, and both the beam formula's at their peaks (the peak sits at the band's edge, where the stress
// falls 3 % a mm along the beam: each is compared at its own peak). A displacement-driven submodel inherits
// the coarse model's stiffness error: the coarse beam is 1.3 % stiffer (compliance) than the finer one, and
// the submodel's peak 1.6 % lower than the whole beam's.
TEST(Submodel, ACantileverCutAtItsMiddleGivesTheWholeBeamsHotSpotCheck) {
  const Cantilever cantilevered = cantilever();
  const std::vector<Vec3>& pts = cantilevered.points;
  const std::vector<std::array<int, 3>>& tris = cantilevered.triangles;
  const AnalysisSpec& spec = cantilevered.spec;
  const AnalysisResult first = analyze_surface(pts, tris, spec);
  const HotSpot hot = find_hot_spot(first, spec.safety_factor_basis, 0);
  EXPECT_NEAR(hot.at.x(), 8, 2.0);

  Submodel part;
  box_surface(20, 4, 4, part.points, part.triangles);
  part.source = sources_by_centroid(pts, tris, part.points, part.triangles);
  part.box = Eigen::AlignedBox3d(Vec3(-4, -4, -4), Vec3(20, 8, 8));
  int cut = 0;
  for (std::size_t i = 0; i < part.source.size(); ++i)
    if (part.source[i] < 0) {
      ++cut;
      EXPECT_NEAR(part.points[part.triangles[i][0]].x(), 20, 1e-12);
    }
  EXPECT_EQ(cut, 8);  // the x = 20 face's 2 x 2 quads

  AnalysisSpec finer = spec;
  Selector ball;
  ball.kind = Selector::Kind::sphere;
  ball.point = hot.at;
  ball.radius_mm = hot.radius_mm;
  finer.local_size = {{ball, 0.8 * hot.edge_mm}};
  const AnalysisResult whole = analyze_surface(pts, tris, finer);
  const HotSpotCheck sub =
      check_hot_spot_on_submodel(pts, tris, part, spec, first, 0, 2.0, 0.8 * hot.edge_mm);
  EXPECT_EQ(sub.method, "on a submodel round the hot spot");
  EXPECT_NEAR(sub.refined_edge_mm, 0.8 * hot.edge_mm, 1e-12);
  EXPECT_LT(sub.dofs, whole.solution().dofs);
  auto beam = [](const Vec3& at) { return 6 * 20 * (40 - at.x()) / (4 * 4 * 4); };  // M c / I
  const BasisPeak whole_peak = safety_basis_peak(whole, spec.safety_factor_basis);
  EXPECT_NEAR(whole_peak.mpa, beam(whole_peak.at), 0.01 * beam(whole_peak.at));
  EXPECT_NEAR(sub.basis_mpa / beam(sub.basis_at), whole_peak.mpa / beam(whole_peak.at), 0.025);
  EXPECT_LT(first.solution().compliance_nmm, whole.solution().compliance_nmm);  // the coarse beam is stiffer
  EXPECT_NEAR(sub.safety_factor_change, std::abs(sub.min_safety_factor - first.min_safety_factor), 1e-12);

  // A band that leaves the hot spot outside the inner box, and a part without sources, are refused.
  EXPECT_THROW(check_hot_spot_on_submodel(pts, tris, part, spec, first, 0, 12.0), std::invalid_argument);
  Submodel unsourced = part;
  unsourced.source.clear();
  EXPECT_THROW(check_hot_spot_on_submodel(pts, tris, unsourced, spec, first, 0, 3.0), std::invalid_argument);
}

// A part cut off the clamped end holds no support triangles, yet its band must reach in from the solid's
// rims: the beam's peak nearest the clamp is at the band's edge (x ~ 8), never inside the band of a clamp
// that is not in the part.
TEST(Submodel, KeepsTheSolidsSupportBandWhenItsRimIsOutsideThePart) {
  const Cantilever cantilevered = cantilever();
  const std::vector<Vec3>& pts = cantilevered.points;
  const std::vector<std::array<int, 3>>& tris = cantilevered.triangles;
  const AnalysisSpec& spec = cantilevered.spec;
  const AnalysisResult first = analyze_surface(pts, tris, spec);

  Submodel part;  // x from 4 to 24: both ends are cuts
  box_surface(20, 4, 4, part.points, part.triangles);
  for (Vec3& p : part.points) p.x() += 4;
  part.source = sources_by_centroid(pts, tris, part.points, part.triangles);
  part.box = Eigen::AlignedBox3d(Vec3(4, -4, -4), Vec3(24, 8, 8));
  const HotSpotCheck sub = check_hot_spot_on_submodel(pts, tris, part, spec, first, 0, 1.0);
  EXPECT_GT(sub.inside.at.x(), 7.5);  // the band is measured from the clamp's nodes
  EXPECT_LT(sub.inside.at.x(), 10);
  const double beam = 6 * 20 * (40 - sub.inside.at.x()) / (4 * 4 * 4);  // M c / I
  EXPECT_NEAR(sub.inside.mpa, beam, 0.05 * beam);
}

}  // namespace
}  // namespace orthocast::fem
