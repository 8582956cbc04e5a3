// The boundary loads: the area of a face inside the paper's rings, a pressure's consistent nodal forces, and
// a resultant force and torque spread as a traction whose nodal forces sum back to them.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/elasticity.hpp"
#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

TEST(BoundaryLoads, AreaInsideRingsIsTheTrianglesShareInsideTheAnnulus) {
  PressureRing ring;
  ring.centre = Vec3::Zero();
  ring.axis = Vec3::UnitZ();
  ring.inner_radius_mm = 0;
  ring.outer_radius_mm = 10;
  const Vec3 a(1, 1, 0), b(3, 1, 0), c(1, 3, 0);  // inside: its whole area
  EXPECT_NEAR(area_inside_rings(a, b, c, {ring}), triangle_area(a, b, c), 1e-12);
  EXPECT_EQ(area_inside_rings(a + Vec3(20, 0, 0), b + Vec3(20, 0, 0), c + Vec3(20, 0, 0), {ring}), 0.0);
  // A triangle cut by the circle x = 10 through its middle: about half inside (the quadrature resolves
  // the cut to the sub-triangles' size, a sixteenth of the triangle's).
  const Vec3 p(8, -1, 0), q(12, -1, 0), r(10, 1, 0);
  const double inside = area_inside_rings(p, q, r, {ring});
  EXPECT_NEAR(inside / triangle_area(p, q, r), 0.5, 0.06);
}

TEST(BoundaryLoads, PressureAndTractionNodalForcesSumToTheirResultants) {
  const test::GridMesh g = test::box_mesh(10, 4, 4, 5, 2, 2);
  const TetMesh mesh = make_quadratic(g.nodes, g.tets);
  std::vector<BoundaryFace> end;  // the faces at x = 10
  for (const BoundaryFace& f : boundary_faces(mesh)) {
    bool at_end = true;
    for (int k = 0; k < 3; ++k) at_end &= std::abs(mesh.nodes[f.nodes[k]].x() - 10) < 1e-9;
    if (at_end) end.push_back(f);
  }
  ASSERT_FALSE(end.empty());
  const Vec3 force(0, 30, -20);
  const TractionLoad t = resultant_traction(mesh, end, force, Vec3::UnitX(), 500);
  Vec3 sum = Vec3::Zero(), moment = Vec3::Zero();
  const Vec3 centre(10, 2, 2);
  double area = 0;
  for (const BoundaryFace& f : end)
    area += traction_face_forces(mesh, t, f, [&](int node, const Vec3& fn) {
      sum += fn;
      moment += (mesh.nodes[node] - centre).cross(fn);
    });
  EXPECT_NEAR(area, 16.0, 1e-9);
  EXPECT_LT((sum - force).norm(), 1e-9 * force.norm());
  EXPECT_NEAR(moment.x(), 500, 1e-6);
  // 2 MPa on the same faces: 32 N along the inward normal (-x), in all.
  LoadCase load;
  Vec3 pushed = Vec3::Zero();
  for (const BoundaryFace& f : end)
    pressure_face_forces(mesh, load, PressureFace{f, 2.0, -1}, [&](int, const Vec3& fn) { pushed += fn; });
  EXPECT_LT((pushed - Vec3(-32, 0, 0)).norm(), 1e-9);
}

}  // namespace
}  // namespace orthocast::fem
