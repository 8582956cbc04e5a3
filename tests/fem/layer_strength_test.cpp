// The layer criterion: its index on stresses with closed forms, and a printed bar pulled across and along its
// layers - across, it reaches the cross-layer strength at F = S_across x A; along, von Mises governs.
#include "fem/layer_strength.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fem/analysis.hpp"
#include "fem/fem_meshes.hpp"

namespace orthocast::fem {
namespace {

Vec6 voigt(double xx, double yy, double zz, double xy, double yz, double zx) {
  Vec6 s;
  s << xx, yy, zz, xy, yz, zx;
  return s;
}

TEST(LayerStrength, TheIndexWeighsTensionAcrossAndShearAlongTheLayers) {
  const Vec3 z = Vec3::UnitZ();
  EXPECT_NEAR(layer_index(voigt(0, 0, 8, 0, 0, 0), z, 16, 10), 0.5, 1e-12);  // tension across
  EXPECT_NEAR(layer_index(voigt(0, 0, -30, 0, 0, 0), z, 16, 10), 0.0,
              1e-12);  // compression does not open them
  EXPECT_NEAR(layer_index(voigt(40, 20, 0, 5, 0, 0), z, 16, 10), 0.0, 1e-12);  // stress in the layers' plane
  EXPECT_NEAR(layer_index(voigt(0, 0, 0, 0, 3, 4), z, 16, 10), 0.5,
              1e-12);  // shear |(4, 3)| = 5 on the plane
  // Uniaxial σ at 45° to the build direction: σ_n = τ = σ / 2.
  const double sigma = 20, index = std::hypot(sigma / 2 / 16, sigma / 2 / 10);
  EXPECT_NEAR(layer_index(voigt(sigma, 0, 0, 0, 0, 0), Vec3(1, 0, 1), 16, 10), index, 1e-12);
}

// The bar 10 x 4 x 2 mm on symmetry rollers, pulled along x by `force_n` (a uniform σ_xx = F / 8 mm²).
AnalysisResult pulled_bar(double force_n, const Vec3& build_direction, const Material& material,
                          SafetyBasis basis = SafetyBasis::nodal_peak) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  test::box_surface(10, 4, 2, pts, tris);
  AnalysisSpec spec;
  spec.mesh = test::tetgen_params(1.0, false);
  spec.material = material;
  spec.build_direction = build_direction;
  spec.safety_factor_basis = basis;
  Selector x0, y0, z0, xa;
  x0.kind = y0.kind = z0.kind = xa.kind = Selector::Kind::plane;
  x0.direction = Vec3::UnitX(), y0.direction = Vec3::UnitY(), z0.direction = Vec3::UnitZ();
  xa.point = Vec3(10, 0, 0), xa.direction = Vec3::UnitX();
  spec.cases.emplace_back().roller = {x0, y0, z0};
  spec.cases.back().pressure = {{-force_n / 8.0, xa}};  // negative: pulls
  return analyze_surface(pts, tris, spec);
}

Material printed_pla() {
  Material m;
  m.yield_mpa = 47;  // in-layer
  m.cross_layer_strength_mpa = 16;
  m.interlayer_shear_strength_mpa = 12;
  return m;
}

TEST(LayerStrength, ABarPulledAcrossItsLayersFailsAtTheCrossLayerStrength) {
  const double area = 8, force = 16 * area;  // the closed form: F = S_across x A
  for (const SafetyBasis basis :
       {SafetyBasis::nodal_peak, SafetyBasis::gauss_peak, SafetyBasis::ball_average}) {
    const AnalysisResult r = pulled_bar(force, Vec3::UnitX(), printed_pla(), basis);
    EXPECT_NEAR(r.solution().applied_force.x(), force, 1e-9);
    EXPECT_NEAR(r.min_safety_factor, 1.0, 0.01) << safety_basis_name(basis);
    EXPECT_EQ(r.safety_factor_criterion, "layers");
    EXPECT_NEAR(r.min_safety_factor_von_mises, 47.0 / 16.0, 0.01 * 47 / 16);
    EXPECT_NEAR(r.max_layer_stress_away_mpa, 47.0, 0.47);  // allowable x index 1
  }
}

TEST(LayerStrength, ABarPulledAlongItsLayersIsGovernedByVonMises) {
  const AnalysisResult r = pulled_bar(16 * 8, Vec3::UnitY(), printed_pla());
  EXPECT_EQ(r.safety_factor_criterion, "von_mises");
  EXPECT_NEAR(r.min_safety_factor, 47.0 / 16.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.min_safety_factor, r.min_safety_factor_von_mises);
  EXPECT_LT(r.max_layer_stress_away_mpa, 1e-6);
}

TEST(LayerStrength, ADeratedAllowableDeratesTheLayersAlike) {
  Material aged = printed_pla();
  aged.allowable_mpa = 47 * 0.64;  // an aged print: both strengths x 0.64
  const AnalysisResult r = pulled_bar(16 * 8, Vec3::UnitX(), aged);
  EXPECT_NEAR(r.min_safety_factor, 0.64, 0.0064);
  // Without a cross-layer strength there is no layer criterion, whatever the build direction.
  const AnalysisResult isotropic = pulled_bar(16 * 8, Vec3::UnitX(), Material{});
  EXPECT_EQ(isotropic.safety_factor_criterion, "von_mises");
  EXPECT_EQ(isotropic.max_layer_stress_away_mpa, 0.0);
}

}  // namespace
}  // namespace orthocast::fem
