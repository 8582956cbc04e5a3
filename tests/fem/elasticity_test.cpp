// The in-house FEM against invariants and analytic solutions.
#include "fem/elasticity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

const Material kPP{"PP", 0.90, 1300.0, 0.42, 35.0};

// Nodes of a mesh on a plane x_k = value.
std::vector<int> nodes_where(const TetMesh& m, const std::function<bool(const Vec3&)>& pred) {
  std::vector<int> out;
  for (std::size_t v = 0; v < m.nodes.size(); ++v)
    if (pred(m.nodes[v])) out.push_back(static_cast<int>(v));
  return out;
}

std::vector<PressureFace> faces_where(const TetMesh& m, double p,
                                      const std::function<bool(const Vec3&)>& pred) {
  std::vector<PressureFace> out;
  for (const BoundaryFace& f : boundary_faces(m))
    if (pred(m.nodes[f.nodes[0]]) && pred(m.nodes[f.nodes[1]]) && pred(m.nodes[f.nodes[2]]))
      out.push_back({f, p});
  return out;
}

void add_rollers(LoadCase& lc, const TetMesh& m, int axis, double value) {
  for (int v : nodes_where(m, [&](const Vec3& x) { return std::abs(x[axis] - value) < 1e-9; }))
    lc.roller_nodes.push_back({v, Vec3::Unit(axis)});
}

class PatchTest : public ::testing::TestWithParam<int> {};

// Uniaxial compression of an irregularly meshed box: the exact field is linear, σxx = -p everywhere.
TEST_P(PatchTest, ReproducesTheLinearFieldExactly) {
  const double a = 10, b = 6, c = 4, p = 3.0;
  const test::GridMesh g = test::box_mesh(a, b, c, 4, 3, 3, 0.3);
  const TetMesh m = GetParam() == 10 ? make_quadratic(g.nodes, g.tets) : make_linear(g.nodes, g.tets);
  LoadCase lc;
  add_rollers(lc, m, 0, 0.0);
  add_rollers(lc, m, 1, 0.0);
  add_rollers(lc, m, 2, 0.0);
  lc.pressure = faces_where(m, p, [&](const Vec3& x) { return std::abs(x.x() - a) < 1e-9; });
  const ElasticSolution s = solve_elasticity(m, kPP, lc);
  for (std::size_t v = 0; v < m.nodes.size(); ++v) {
    const Vec3& x = m.nodes[v];
    const Vec3 exact(-p * x.x() / kPP.E_mpa, kPP.nu * p * x.y() / kPP.E_mpa, kPP.nu * p * x.z() / kPP.E_mpa);
    EXPECT_LT((s.displacement.segment<3>(3 * v) - exact).norm(), 1e-10) << "node " << v;
  }
  for (double vm : s.von_mises_gauss) EXPECT_NEAR(vm, p, 1e-9);
  EXPECT_NEAR(s.applied_force.x(), -p * b * c, 1e-9);
  EXPECT_LT(s.equilibrium_error, 1e-10);
  EXPECT_LT(s.relative_residual, 1e-10);
}
INSTANTIATE_TEST_SUITE_P(LinearAndQuadratic, PatchTest, ::testing::Values(4, 10));

// Lamé: thick-walled cylinder under internal pressure, plane strain (rollers on z = 0 and z = h),
// quarter model (rollers on x = 0 and y = 0).
TEST(Elasticity, LameCylinderMatchesTheFormulaWithinOnePercent) {
  const double ri = 20, ro = 40, h = 5, p = 3.0;
  const test::GridMesh g = test::grid_mesh(6, 24, 1, [&](double s, double t, double z) {
    const double r = ri + (ro - ri) * s, th = 0.5 * M_PI * t;
    return Vec3(r * std::cos(th), r * std::sin(th), h * z);
  });
  const TetMesh m = make_quadratic(g.nodes, g.tets);
  LoadCase lc;
  add_rollers(lc, m, 0, 0.0);
  add_rollers(lc, m, 1, 0.0);
  add_rollers(lc, m, 2, 0.0);
  add_rollers(lc, m, 2, h);
  lc.pressure =
      faces_where(m, p, [&](const Vec3& x) { return std::abs(std::hypot(x.x(), x.y()) - ri) < 1e-6; });
  const ElasticSolution s = solve_elasticity(m, kPP, lc);
  const double E = kPP.E_mpa, nu = kPP.nu, k = ri * ri * p / (ro * ro - ri * ri);
  auto u_exact = [&](double r) { return k * (1 + nu) / E * ((1 - 2 * nu) * r + ro * ro / r); };
  auto hoop_exact = [&](double r) { return k * (1 + ro * ro / (r * r)); };
  for (int v : nodes_where(m, [](const Vec3& x) { return std::abs(x.y()) < 1e-9; })) {
    const double r = m.nodes[v].x();
    if (r < ri - 1e-9) continue;
    EXPECT_NEAR(s.displacement[3 * v], u_exact(r), 0.01 * u_exact(r)) << "r = " << r;
  }
  // Hoop stress at the Gauss points nearest the bore and the outside, compared through von Mises-free
  // components: evaluate σ at element centroids along the x axis.
  for (std::size_t e = 0; e < m.element_count(); ++e) {
    const int* el = m.element(e);
    Vec3 c = Vec3::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * m.nodes[el[a]];
    const double r = std::hypot(c.x(), c.y()), th = std::atan2(c.y(), c.x());
    const auto sig = element_stress(m, e, kPP, s.displacement, Vec3(0.25, 0.25, 0.25));
    const double hoop = sig[0] * std::sin(th) * std::sin(th) + sig[1] * std::cos(th) * std::cos(th) -
                        2 * sig[3] * std::sin(th) * std::cos(th);
    EXPECT_NEAR(hoop, hoop_exact(r), 0.01 * hoop_exact(ri)) << "r = " << r;
  }
  EXPECT_LT(s.equilibrium_error, 1e-8);
}

// A slender cantilever (L/h = 20) under a uniform pressure on its top face: tip deflection against
// Timoshenko beam theory. Linear tetrahedra lock in bending and come out far too stiff.
TEST(Elasticity, CantileverTipDeflectionWithinTwoPercentAndLinearTetsLock) {
  const double L = 100, b = 5, h = 5, p = 0.01;
  const test::GridMesh g = test::box_mesh(L, b, h, 40, 2, 2);
  const double q = p * b, I = b * h * h * h / 12, E = kPP.E_mpa, G = kPP.mu_mpa();
  const double theory = q * std::pow(L, 4) / (8 * E * I) + q * L * L / (2 * (5.0 / 6.0) * G * b * h);
  double tip[2] = {0, 0};
  for (int order : {10, 4}) {
    const TetMesh m = order == 10 ? make_quadratic(g.nodes, g.tets) : make_linear(g.nodes, g.tets);
    LoadCase lc;
    lc.fixed_nodes = nodes_where(m, [](const Vec3& x) { return std::abs(x.x()) < 1e-9; });
    lc.pressure = faces_where(m, p, [&](const Vec3& x) { return std::abs(x.z() - h) < 1e-9; });
    const ElasticSolution s = solve_elasticity(m, kPP, lc);
    const std::vector<int> end = nodes_where(m, [&](const Vec3& x) { return std::abs(x.x() - L) < 1e-9; });
    double sum = 0;
    for (int v : end) sum += s.displacement[3 * v + 2];
    tip[order == 10 ? 0 : 1] = -sum / end.size();
    EXPECT_NEAR(s.applied_force.z(), -p * L * b, 1e-9);
    EXPECT_LT(s.equilibrium_error, 1e-8);
  }
  EXPECT_NEAR(tip[0], theory, 0.02 * theory);
  EXPECT_LT(tip[1], 0.5 * theory) << "linear tets should lock: " << tip[1] << " vs " << theory;
}

TEST(Elasticity, SameStressAtAThousandfoldAndAThousandthScale) {
  const double p = 2.0;
  double vm_ref = -1, u_ref = -1;
  for (double k : {1.0, 1e3, 1e-3}) {
    const test::GridMesh g = test::box_mesh(20 * k, 4 * k, 4 * k, 10, 2, 2);
    const TetMesh m = make_quadratic(g.nodes, g.tets);
    LoadCase lc;
    lc.fixed_nodes = nodes_where(m, [](const Vec3& x) { return std::abs(x.x()) < 1e-15; });
    lc.pressure = faces_where(m, p, [&](const Vec3& x) { return std::abs(x.z() - 4 * k) < 1e-9 * k; });
    const ElasticSolution s = solve_elasticity(m, kPP, lc);
    const double vm = *std::max_element(s.von_mises_gauss.begin(), s.von_mises_gauss.end());
    const double u = s.displacement.cwiseAbs().maxCoeff() / k;
    if (vm_ref < 0) vm_ref = vm, u_ref = u;
    EXPECT_NEAR(vm, vm_ref, 1e-6 * vm_ref) << "scale " << k;
    EXPECT_NEAR(u, u_ref, 1e-6 * u_ref) << "scale " << k;
  }
}

TEST(Elasticity, TooFewConstraintsIsAClearError) {
  const test::GridMesh g = test::box_mesh(10, 2, 2, 5, 1, 1);
  const TetMesh m = make_quadratic(g.nodes, g.tets);
  LoadCase none;
  EXPECT_THROW(solve_elasticity(m, kPP, none), std::invalid_argument);
  LoadCase line;  // nodes on one edge only: rotation about that edge stays free
  line.fixed_nodes =
      nodes_where(m, [](const Vec3& x) { return std::abs(x.y()) < 1e-9 && std::abs(x.z()) < 1e-9; });
  try {
    solve_elasticity(m, kPP, line);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("too few constraints"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orthocast::fem
