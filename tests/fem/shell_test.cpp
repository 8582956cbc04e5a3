// The shell element against what it must reproduce exactly (rigid motions, constant curvature) and a thin
// tube against beam and torsion theory: the search model's own cases (a force across a tube's free end, a
// twist about its axis, the other end clamped).
#include "fem/shell.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "expect_error.hpp"

namespace orthocast::fem {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::array<Eigen::Vector2d, 3> some_triangle() {
  return {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(4.1, 0.7), Eigen::Vector2d(1.2, 3.3)};
}

TEST(ShellElement, DktReproducesEveryConstantCurvature) {
  const auto p = some_triangle();
  const double a = 0.7, b = -0.4, c = 0.25;  // w = (a x² + b y² + c x y) / 2
  Eigen::Matrix<double, 9, 1> u;
  for (int i = 0; i < 3; ++i) {
    const double x = p[i].x(), y = p[i].y();
    u(3 * i) = 0.5 * (a * x * x + b * y * y + c * x * y);
    u(3 * i + 1) = b * y + 0.5 * c * x;     // θx = ∂w/∂y
    u(3 * i + 2) = -(a * x + 0.5 * c * y);  // θy = -∂w/∂x
  }
  // β = -∇w, so κ = (βx,x, βy,y, βx,y + βy,x) = -(a, b, c) everywhere in the facet.
  for (const auto& q : {std::array<double, 2>{0, 0}, {1, 0}, {0, 1}, {0.2, 0.3}, {0.5, 0.5}}) {
    const Eigen::Vector3d kappa = dkt_curvature_matrix(p, q[0], q[1]) * u;
    EXPECT_NEAR(kappa(0), -a, 1e-12);
    EXPECT_NEAR(kappa(1), -b, 1e-12);
    EXPECT_NEAR(kappa(2), -c, 1e-12);
  }
}

TEST(ShellElement, RigidMotionsCostNoEnergyAndStrainDoes) {
  const auto p = some_triangle();
  const Eigen::Matrix<double, 18, 18> k = shell_facet_stiffness(p, 1.5, Material{}, 1e-3);
  EXPECT_LT((k - k.transpose()).norm(), 1e-9 * k.norm());
  // Three translations and three rotations of the facet in its own frame (z = 0 in the plane).
  for (int mode = 0; mode < 6; ++mode) {
    Eigen::Matrix<double, 18, 1> u = Eigen::Matrix<double, 18, 1>::Zero();
    Eigen::Vector3d w = Eigen::Vector3d::Zero();
    if (mode >= 3) w(mode - 3) = 1;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d x(p[i].x(), p[i].y(), 0);
      u.segment<3>(6 * i) = mode < 3 ? Eigen::Vector3d(Eigen::Vector3d::Unit(mode)) : Eigen::Vector3d(w.cross(x));
      u.segment<3>(6 * i + 3) = w;
    }
    EXPECT_LT((k * u).norm(), 1e-9 * k.norm()) << "rigid mode " << mode;
  }
  // A stretch does work.
  Eigen::Matrix<double, 18, 1> stretch = Eigen::Matrix<double, 18, 1>::Zero();
  for (int i = 0; i < 3; ++i) stretch(6 * i) = 0.01 * p[i].x();
  EXPECT_GT(stretch.dot(k * stretch), 0);
  // Eigenvalues: exactly six zero (rigid) modes, the rest positive.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 18, 18>> eig(k);
  int zero = 0;
  for (int i = 0; i < 18; ++i) {
    EXPECT_GT(eig.eigenvalues()(i), -1e-9 * eig.eigenvalues().maxCoeff());
    if (eig.eigenvalues()(i) < 1e-9 * eig.eigenvalues().maxCoeff()) ++zero;
  }
  EXPECT_EQ(zero, 6);
}

// A tube of mid-surface radius r about the z axis, z from 0 to length, `around` x `along` quads split into
// triangles (alternating diagonals), counter-clockwise seen from outside.
struct TubeShell {
  ShellMesh mesh;
  std::vector<int> root;                    // z = 0
  std::vector<std::array<int, 2>> tip;      // z = length
  int point(int i, int k) const { return k * around + i % around; }
  int around = 0;
};
TubeShell tube_shell(double r, double length, double t, int around, int along) {
  TubeShell tube;
  tube.around = around;
  tube.mesh.thickness_mm = t;
  for (int k = 0; k <= along; ++k)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * kPi * i / around;
      tube.mesh.points.emplace_back(r * std::cos(a), r * std::sin(a), length * k / along);
    }
  for (int k = 0; k < along; ++k)
    for (int i = 0; i < around; ++i) {
      const int p00 = tube.point(i, k), p10 = tube.point(i + 1, k), p01 = tube.point(i, k + 1),
                p11 = tube.point(i + 1, k + 1);
      if ((i + k) % 2) {
        tube.mesh.triangles.push_back({p00, p10, p11});
        tube.mesh.triangles.push_back({p00, p11, p01});
      } else {
        tube.mesh.triangles.push_back({p00, p10, p01});
        tube.mesh.triangles.push_back({p10, p11, p01});
      }
    }
  for (int i = 0; i < around; ++i) {
    tube.root.push_back(tube.point(i, 0));
    tube.tip.push_back({tube.point(i, along), tube.point(i + 1, along)});
  }
  return tube;
}

// The tube's root clamped, a resultant on its tip's edges.
ShellLoadCase tube_case(const TubeShell& tube, const std::string& name, const Vec3& force, double torque) {
  ShellLoadCase c;
  c.name = name;
  c.clamped_points = tube.root;
  c.edge_loads.push_back({tube.tip, force, torque, Vec3::UnitZ()});
  return c;
}

Material test_material() {
  Material m;
  m.E_mpa = 1300;
  m.nu = 0.3;
  return m;
}

TEST(ShellAnalysis, ACantileverTubeBendsAsTimoshenkoSays) {
  const double r = 20, length = 200, t = 1, force = 10;
  const TubeShell tube = tube_shell(r, length, t, 48, 80);
  const ShellLoadCase bend = tube_case(tube, "bend", Vec3(force, 0, 0), 0);
  ShellOptions options;
  options.material = test_material();
  options.exclude_near_supports_mm = 30;  // the clamped and the loaded ends' local effects
  const ShellAnalysisResult result = analyze_shell(tube.mesh, {bend}, options);
  const ShellCaseResult& c = result.cases.front();

  const Material m = options.material;
  const double I = kPi * r * r * r * t, G = m.mu_mpa(), shear_area = kPi * r * t;  // thin tube: A / 2
  const double tip = force * std::pow(length, 3) / (3 * m.E_mpa * I) + force * length / (G * shear_area);
  EXPECT_NEAR(c.max_displacement_mm, tip, 0.02 * tip);
  // The axial bending stress M c / I, largest beyond the band at 30 mm from the clamp.
  const double sigma = force * (length - 30) * r / I;
  EXPECT_NEAR(c.max_von_mises_mpa, sigma, 0.03 * sigma);
  EXPECT_GT(c.max_von_mises_near_supports_mpa, c.max_von_mises_mpa);
  EXPECT_NEAR(c.min_safety_factor, m.allowable() / c.max_von_mises_mpa, 1e-12);
  EXPECT_NEAR(c.applied_force.x(), force, 1e-9);
  EXPECT_LT(c.equilibrium_error, 1e-9);
  EXPECT_LT(c.moment_equilibrium_error, 1e-9);
  EXPECT_EQ(result.dofs, 6 * tube.mesh.points.size());
}

TEST(ShellAnalysis, ATwistedTubeTurnsAndShearsAsTorsionTheorySays) {
  const double r = 20, length = 200, t = 1, torque = 1000;
  const TubeShell tube = tube_shell(r, length, t, 48, 80);
  const ShellLoadCase twist = tube_case(tube, "twist", Vec3::Zero(), torque);
  const ShellLoadCase opposite = tube_case(tube, "twist back", Vec3::Zero(), -torque);
  ShellOptions options;
  options.material = test_material();
  options.exclude_near_supports_mm = 10;
  const ShellAnalysisResult result = analyze_shell(tube.mesh, {twist, opposite}, options);
  EXPECT_EQ(result.factorizations, 1);  // the same clamped set
  const ShellCaseResult& c = result.cases.front();
  const double J = 2 * kPi * r * r * r * t, angle = torque * length / (options.material.mu_mpa() * J);
  EXPECT_NEAR(c.max_displacement_mm, r * angle, 0.02 * r * angle);
  // The surface shear of the wall as 3D elasticity gives it, T r_o / J with J = π (r_o⁴ - r_i⁴) / 2: the
  // twist of the wall adds G θ' t / 2 to the mid-surface's T / (2 π r² t) on the outer face (2.5 % here).
  // Flat facets see the twist a little more (their rotation about the axis varies along it): 3 %.
  const double ro = r + t / 2, ri = r - t / 2;
  const double tau = torque * ro / (kPi / 2 * (std::pow(ro, 4) - std::pow(ri, 4)));
  EXPECT_NEAR(c.max_von_mises_mpa, std::sqrt(3.0) * tau, 0.03 * std::sqrt(3.0) * tau);
  EXPECT_LT(c.applied_force.norm(), 1e-9);
  EXPECT_NEAR(c.applied_moment.z(), torque, 1e-6 * torque);
  EXPECT_LT(c.moment_equilibrium_error, 1e-9);
  // A load and its opposite give the same von Mises field.
  EXPECT_NEAR(result.cases[1].max_von_mises_mpa, c.max_von_mises_mpa, 1e-9 * c.max_von_mises_mpa);
}

TEST(ShellAnalysis, ABentPlateStripDeflectsAsABeam) {
  // A flat strip (ν = 0: no anticlastic stiffening), clamped at x = 0, a force along z at x = L: pure
  // plate bending, P L³ / (3 E I) with I = b t³ / 12 (DKT has no transverse shear).
  const double L = 100, b = 10, t = 1, force = 0.05;
  ShellMesh mesh;
  mesh.thickness_mm = t;
  const int nx = 40, ny = 4;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) mesh.points.emplace_back(L * i / nx, b * j / ny, 0);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  ShellLoadCase c;
  for (int j = 0; j <= ny; ++j) c.clamped_points.push_back(id(0, j));
  ShellEdgeLoad tip;
  for (int j = 0; j < ny; ++j) tip.edges.push_back({id(nx, j), id(nx, j + 1)});
  tip.force_n = Vec3(0, 0, force);
  c.edge_loads = {tip};
  ShellOptions options;
  options.material = test_material();
  options.material.nu = 0;
  const ShellAnalysisResult result = analyze_shell(mesh, {c}, options);
  const double I = b * t * t * t / 12, expected = force * L * L * L / (3 * options.material.E_mpa * I);
  EXPECT_NEAR(result.cases.front().max_displacement_mm, expected, 0.01 * expected);
  // Root bending stress 6 M / (b t²) at the clamp (no band here).
  const double sigma = 6 * force * L / (b * t * t);
  EXPECT_NEAR(result.cases.front().max_von_mises_mpa, sigma, 0.05 * sigma);
}

TEST(ShellAnalysis, RefusesWhatItCannotSolve) {
  const TubeShell tube = tube_shell(10, 50, 1, 12, 10);
  ShellLoadCase free;
  free.name = "free";
  free.edge_loads.push_back({tube.tip, Vec3(1, 0, 0), 0, Vec3::UnitZ()});
  test::expect_invalid([&] { analyze_shell(tube.mesh, {free}, {}); }, "clamps no point");
  ShellMesh thin = tube.mesh;
  thin.thickness_mm = 0;
  ShellLoadCase held = free;
  held.clamped_points = tube.root;
  test::expect_invalid([&] { analyze_shell(thin, {held}, {}); }, "thickness");
  ShellMesh bad = tube.mesh;
  bad.triangles.push_back({0, 1, 100000});
  test::expect_invalid([&] { analyze_shell(bad, {held}, {}); }, "out of range");
}

}  // namespace
}  // namespace orthocast::fem
