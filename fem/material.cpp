#include "fem/material.hpp"

#include <cmath>
#include <stdexcept>

namespace orthocast::fem {

void validate(const Material& m) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(m.E_mpa)) throw std::invalid_argument("material.E_mpa must be > 0 (PP: 1300 MPa)");
  if (!(m.nu > -1.0 && m.nu < 0.5))
    throw std::invalid_argument("material.nu must lie in (-1, 0.5) (PP: 0.42)");
  if (!positive(m.yield_mpa))
    throw std::invalid_argument("material.yield_mpa must be > 0 (PP: about 35 MPa)");
  if (!(m.allowable_mpa >= 0 && m.allowable_mpa <= m.yield_mpa))
    throw std::invalid_argument(
        "material.allowable_mpa must be between 0 (= the yield) and material.yield_mpa (a design stress "
        "below yield, e.g. yield x 0.64 for an aged print)");
  if (!(m.cross_layer_strength_mpa >= 0 && m.cross_layer_strength_mpa <= m.yield_mpa))
    throw std::invalid_argument(
        "material.cross_layer_strength_mpa must be between 0 (as strong across the layers as along them) and "
        "material.yield_mpa (the in-layer strength; PLA-FDM: about 0.35 of it)");
  if (!(m.interlayer_shear_strength_mpa >= 0))
    throw std::invalid_argument(
        "material.interlayer_shear_strength_mpa must be >= 0 (0: the cross-layer strength)");
  if (!positive(m.density_g_cm3))
    throw std::invalid_argument("material.density_g_cm3 must be > 0 (PP: 0.90 g/cm3)");
}

}  // namespace orthocast::fem
