// The in-house FEM against invariants and analytic solutions.
#include "fem/elasticity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fem/fem_meshes.hpp"
#include "fem/stress_measures.hpp"
#include "fem/tet_element.hpp"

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


// A tube clamped at z = 0 with a load on its end face z = L (the rim force and torque cases on a shape with
// known answers).
struct ClampedTube {
  TetMesh mesh;
  std::vector<BoundaryFace> end;
  LoadCase clamp;  // fixed nodes at z = 0
  double ro, ri, length;
};

ClampedTube clamped_tube(double ri, double ro, double length, int around, int radial, int along) {
  const test::GridMesh g = test::tube_mesh(ri, ro, length, around, radial, along);
  ClampedTube t{make_quadratic(g.nodes, g.tets), {}, {}, ro, ri, length};
  t.clamp.fixed_nodes = nodes_where(t.mesh, [](const Vec3& x) { return std::abs(x.z()) < 1e-9; });
  for (const BoundaryFace& f : boundary_faces(t.mesh))
    if (std::abs(t.mesh.nodes[f.nodes[0]].z() - length) < 1e-9 && std::abs(t.mesh.nodes[f.nodes[1]].z() - length) < 1e-9 &&
        std::abs(t.mesh.nodes[f.nodes[2]].z() - length) < 1e-9)
      t.end.push_back(f);
  return t;
}

// ∫ x² dA over a regular n-gon annulus (corners at angles 2πi/n, circumradii ri and ro).
double polygon_annulus_second_moment(double ri, double ro, int n) {
  auto disc = [&](double R) {  // Σ over the fan triangles (0, p_i, p_i+1): A/6 (x_i² + x_i x_j + x_j²)
    double I = 0;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n, b = 2 * M_PI * (i + 1) / n;
      const double A = 0.5 * R * R * std::sin(b - a), xa = R * std::cos(a), xb = R * std::cos(b);
      I += A / 6 * (xa * xa + xa * xb + xb * xb);
    }
    return I;
  };
  return disc(ro) - disc(ri);
}

TEST(Elasticity, TubeUnderATipForceBendsAsABeam) {
  // 100 N across a 10 / 8 mm tube 100 mm long: bending stress M c / I at mid-span, 50 mm (2.5 diameters)
  // from the clamp and the load; tip deflection F L³ / (3 E I) + F L / (κ G A) with the thin tube's
  // κ = 2 (1 + ν) / (4 + 3ν).
  ClampedTube t = clamped_tube(8, 10, 100, 32, 2, 40);
  const Vec3 force(100, 0, 0);
  LoadCase lc = t.clamp;
  lc.tractions.push_back(resultant_traction(t.mesh, t.end, force, Vec3::UnitZ(), 0));
  lc.moment_point = Vec3(0, 0, 0);
  const ElasticSolution s = solve_elasticity(t.mesh, kPP, lc);
  EXPECT_LT((s.applied_force - force).norm(), 1e-9 * force.norm());
  EXPECT_LT(s.equilibrium_error, 1e-8);
  EXPECT_LT(s.moment_equilibrium_error, 1e-8);
  EXPECT_NEAR(s.applied_moment.y(), force.x() * t.length, 1e-9 * force.x() * t.length);  // M = z × F

  const double I = polygon_annulus_second_moment(t.ri, t.ro, 32);
  const double bending = force.x() * (t.length / 2) * t.ro / I;
  int surface = 0;  // the node at (ro, 0, L/2), on the outer fibre
  for (std::size_t v = 0; v < t.mesh.nodes.size(); ++v)
    if ((t.mesh.nodes[v] - Vec3(t.ro, 0, t.length / 2)).norm() < 1e-9) surface = static_cast<int>(v);
  EXPECT_NEAR(s.von_mises_nodal[surface], bending, 0.02 * bending);

  const double A = 32 * 0.5 * std::sin(2 * M_PI / 32) * (t.ro * t.ro - t.ri * t.ri);
  const double G = kPP.E_mpa / (2 * (1 + kPP.nu)), kappa = 2 * (1 + kPP.nu) / (4 + 3 * kPP.nu);
  const double beam = force.x() * std::pow(t.length, 3) / (3 * kPP.E_mpa * I) + force.x() * t.length / (kappa * G * A);
  double tip = 0;
  const std::vector<int> end_nodes = nodes_where(t.mesh, [&](const Vec3& x) { return std::abs(x.z() - t.length) < 1e-9; });
  for (int v : end_nodes) tip += s.displacement[3 * v] / end_nodes.size();
  EXPECT_NEAR(tip, beam, 0.02 * beam);
}

TEST(Elasticity, TubeUnderATorqueShearsAsTheThinTubeFormula) {
  // 1 N·m about the axis of a 10 / 9.5 mm tube: τ = T / (2π r² t) at mid-wall, von Mises √3 τ, 30 mm from
  // both ends; the traction carries no net force.
  ClampedTube t = clamped_tube(9.5, 10, 60, 48, 2, 24);
  const double torque = 1000;
  LoadCase lc = t.clamp;
  lc.tractions.push_back(resultant_traction(t.mesh, t.end, Vec3::Zero(), Vec3::UnitZ(), torque));
  lc.moment_point = Vec3(0, 0, t.length);
  const ElasticSolution s = solve_elasticity(t.mesh, kPP, lc);
  EXPECT_LT(s.applied_force.norm(), 1e-9 * torque / t.ro);
  EXPECT_NEAR(s.applied_moment.z(), torque, 1e-9 * torque);
  EXPECT_LT(s.moment_equilibrium_error, 1e-8);
  const double r = 0.5 * (t.ro + t.ri), wall = t.ro - t.ri;
  const double tau = torque / (2 * M_PI * r * r * wall);
  for (double angle : {0.1, 1.7, 4.0}) {
    const ProbeResult p = probe(t.mesh, kPP, s, Vec3(r * std::cos(angle), r * std::sin(angle), t.length / 2));
    EXPECT_TRUE(p.inside);
    EXPECT_NEAR(p.von_mises_mpa, std::sqrt(3.0) * tau, 0.02 * std::sqrt(3.0) * tau) << angle;
  }
}

TEST(Elasticity, CasesWithNestedSupportsShareOneFactorization) {
  // The tube clamped at one end under a tip force, and clamped at both ends under a pressure inside:
  // solved together (one factorization: the second case's extra fixed nodes are held at zero) and alone.
  ClampedTube t = clamped_tube(8, 10, 40, 16, 1, 10);
  LoadCase bending = t.clamp;
  bending.tractions.push_back(resultant_traction(t.mesh, t.end, Vec3(0, 50, 0), Vec3::UnitZ(), 0));
  LoadCase both = t.clamp;
  for (int v : nodes_where(t.mesh, [&](const Vec3& x) { return std::abs(x.z() - t.length) < 1e-9; }))
    both.fixed_nodes.push_back(v);
  both.pressure = faces_where(t.mesh, 1.0, [&](const Vec3& x) { return std::hypot(x.x(), x.y()) < 8.01; });
  LoadCase torsion = t.clamp;
  torsion.tractions.push_back(resultant_traction(t.mesh, t.end, Vec3::Zero(), Vec3::UnitZ(), 500));
  const std::vector<ElasticSolution> together =
      solve_elasticity_cases(t.mesh, kPP, {both, bending, torsion}, {"both", "bending", "torsion"});
  ASSERT_EQ(together.size(), 3u);
  const std::vector<LoadCase> alone = {both, bending, torsion};
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(together[c].factorization, 0) << c;
    const ElasticSolution single = solve_elasticity(t.mesh, kPP, alone[c]);
    EXPECT_EQ(together[c].free_dofs, single.free_dofs) << c;
    EXPECT_LT((together[c].displacement - single.displacement).norm(), 1e-8 * single.displacement.norm()) << c;
    EXPECT_LT((together[c].reaction - single.reaction).norm(), 1e-6 * single.reaction.norm()) << c;
    EXPECT_LT(together[c].equilibrium_error + together[c].moment_equilibrium_error, 1e-9) << c;
    EXPECT_LT(together[c].relative_residual, 1e-9) << c;
  }
  // Supports that do not nest (the other end clamped alone) get a factorization of their own.
  LoadCase other;
  other.fixed_nodes = nodes_where(t.mesh, [&](const Vec3& x) { return std::abs(x.z() - t.length) < 1e-9; });
  other.pressure = both.pressure;
  const std::vector<ElasticSolution> split = solve_elasticity_cases(t.mesh, kPP, {bending, other});
  EXPECT_EQ(split[0].factorization, 0);
  EXPECT_EQ(split[1].factorization, 1);
  LoadCase loose;
  loose.pressure = both.pressure;
  try {
    solve_elasticity_cases(t.mesh, kPP, {bending, loose}, {"bending", "loose"});
    ADD_FAILURE() << "a case without supports was solved";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("case 'loose': too few constraints"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace orthocast::fem

namespace orthocast::fem {
namespace {

// A displacement prescribed on the whole boundary of an irregular box, u = G x + c with G a general
// (non-symmetric) gradient: the quadratic elements hold the linear field exactly inside, the stress is the
// uniform D ε of its symmetric part, and the reactions balance (no other load). A fixed node among the
// prescribed stays at zero.
TEST(Elasticity, APrescribedLinearFieldIsReproducedInside) {
  const test::GridMesh g = test::box_mesh(4, 3, 2, 4, 3, 2, 0.25);
  const TetMesh m = make_quadratic(g.nodes, g.tets);
  Eigen::Matrix3d G;
  G << 1e-3, 2e-4, -3e-4, 5e-4, -2e-3, 1e-4, 0, 4e-4, 1.5e-3;
  const Vec3 c(0.01, -0.02, 0.03);
  LoadCase lc;
  std::vector<char> on_boundary(m.nodes.size(), 0);
  for (const BoundaryFace& f : boundary_faces(m))
    for (int k = 0; k < 6; ++k) on_boundary[f.nodes[k]] = 1;
  for (std::size_t v = 0; v < m.nodes.size(); ++v)
    if (on_boundary[v]) lc.prescribed_nodes.push_back({static_cast<int>(v), G * m.nodes[v] + c});
  const ElasticSolution s = solve_elasticity(m, kPP, lc);
  double worst = 0;
  for (std::size_t v = 0; v < m.nodes.size(); ++v)
    worst = std::max(worst, (s.displacement.segment<3>(3 * v) - (G * m.nodes[v] + c)).norm());
  EXPECT_LT(worst, 1e-12);
  const Eigen::Matrix3d eps = 0.5 * (G + G.transpose());
  Vec6 strain;
  strain << eps(0, 0), eps(1, 1), eps(2, 2), 2 * eps(0, 1), 2 * eps(1, 2), 2 * eps(2, 0);
  const double expected = von_mises(elasticity_matrix(kPP) * strain);
  for (double vm : s.von_mises_gauss) ASSERT_NEAR(vm, expected, 1e-9 * expected);
  EXPECT_LT(s.equilibrium_error, 1e-12);
  EXPECT_GT(s.reaction.norm(), 0);

  lc.fixed_nodes = {lc.prescribed_nodes.front().node};
  const ElasticSolution held = solve_elasticity(m, kPP, lc);
  EXPECT_EQ(held.displacement.segment<3>(3 * lc.fixed_nodes.front()).norm(), 0.0);
  lc.prescribed_nodes.front().displacement_mm = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(solve_elasticity(m, kPP, lc), std::invalid_argument);
}

// The element locator finds the element of any point inside (the displacement it interpolates is the
// quadratic field itself) and extrapolates from the nearest element for a point just outside.
TEST(ElementLocator, InterpolatesAQuadraticFieldAnywhereInside) {
  const test::GridMesh g = test::box_mesh(5, 4, 3, 5, 4, 3, 0.3);
  const TetMesh m = make_quadratic(g.nodes, g.tets);
  auto field = [](const Vec3& x) { return Vec3(x.x() * x.y(), x.z() * x.z() - x.x(), 0.5 * x.y() + x.x() * x.z()); };
  Eigen::VectorXd u(3 * m.nodes.size());
  for (std::size_t v = 0; v < m.nodes.size(); ++v) u.segment<3>(3 * v) = field(m.nodes[v]);
  const ElementLocator locator(m);
  for (const Vec3& x : {Vec3(0.1, 0.1, 0.1), Vec3(2.5, 2, 1.5), Vec3(4.9, 3.9, 2.9), Vec3(1.234, 3.21, 0.77)}) {
    EXPECT_TRUE(locator.locate(x).inside) << x.transpose();
    EXPECT_LT((locator.displacement_at(u, x) - field(x)).norm(), 1e-12) << x.transpose();
  }
  const ElementLocator::Hit outside = locator.locate(Vec3(5.001, 2, 1.5));
  EXPECT_FALSE(outside.inside);
  EXPECT_LT((locator.displacement_at(u, Vec3(5.001, 2, 1.5)) - field(Vec3(5.001, 2, 1.5))).norm(), 1e-9);
  const ElementLocator none(m, Eigen::AlignedBox3d(Vec3(10, 10, 10), Vec3(11, 11, 11)));
  EXPECT_THROW(none.locate(Vec3(1, 1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace orthocast::fem
