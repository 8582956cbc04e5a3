// Isotropic linear-elastic material of the cast (paper, "Engineering analysis": PP/HDPE), with the strength a
// printed part has across its layers where that is lower than along them.
#pragma once

#include <string>

namespace orthocast::fem {

struct Material {
  std::string name = "PP";
  double density_g_cm3 = 0.90;  ///< g/cm³ (polypropylene 0.90, HDPE 0.95)
  double E_mpa = 1300.0;        ///< Young's modulus, MPa (paper: 1300)
  double nu = 0.42;             ///< Poisson ratio (paper: 0.42)
  double yield_mpa = 35.0;      ///< yield strength, MPa (paper: about 35)
  /// The design stress every safety factor divides, MPa; 0: the yield. Printed parts are weaker than the
  /// resin's datasheet (layer adhesion, infill, ageing), so a design can ask for less than yield.
  double allowable_mpa = 0;
  /// The tensile strength across the printed layers (normal to them), MPa; 0: as strong across the layers as
  /// along them (no layer criterion). yield_mpa is then the in-layer strength.
  double cross_layer_strength_mpa = 0;
  /// The shear strength of the layers' interfaces, MPa; 0: the cross-layer strength.
  double interlayer_shear_strength_mpa = 0;
  std::string source;  ///< where the figures come from (a datasheet, a paper), for the outputs

  double allowable() const { return allowable_mpa > 0 ? allowable_mpa : yield_mpa; }
  /// Whether the layer criterion applies (a cross-layer strength is given).
  bool has_layer_strength() const { return cross_layer_strength_mpa > 0; }
  /// The cross-layer and interlayer-shear strengths derated as the allowable derates the yield (an aged or
  /// weaker print is weaker across its layers by as much), MPa.
  double cross_layer_allowable() const { return cross_layer_strength_mpa * allowable() / yield_mpa; }
  double interlayer_shear_allowable() const {
    return (interlayer_shear_strength_mpa > 0 ? interlayer_shear_strength_mpa : cross_layer_strength_mpa) *
           allowable() / yield_mpa;
  }

  /// Lamé parameters, MPa.
  double lambda_mpa() const { return E_mpa * nu / ((1 + nu) * (1 - 2 * nu)); }
  double mu_mpa() const { return E_mpa / (2 * (1 + nu)); }
};

/// @throws std::invalid_argument naming the out-of-range field (E > 0, -1 < nu < 0.5, yield > 0, density >
/// 0, 0 <= allowable <= yield).
void validate(const Material& material);

}  // namespace orthocast::fem
