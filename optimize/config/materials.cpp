#include "optimize/config/materials.hpp"

#include <stdexcept>

namespace orthocast::optimize {

namespace {

fem::Material material(const char* name, double density, double E, double nu, double in_layer, double across,
                       const char* source) {
  fem::Material m;
  m.name = name;
  m.density_g_cm3 = density;
  m.E_mpa = E;
  m.nu = nu;
  m.yield_mpa = in_layer;
  m.cross_layer_strength_mpa = across;
  m.source = source;
  return m;
}

}  // namespace

const std::vector<fem::Material>& material_library() {
  static const std::vector<fem::Material> library = {
      material("PP", 0.90, 1300, 0.42, 35, 0,
               "the paper's PP/HDPE (E 1300 MPa, nu 0.42, yield about 35 MPa), isotropic in strength"),
      material(
          "PLA-FDM", 1.24, 2400, 0.36, 47, 16,
          "Rev. Mater. Plast. art. 11509 (FDM PLA: tensile strength 47 / 33 / 16 MPa printed on edge / flat "
          "/ "
          "upright, E 2.9 / 2.4 / 2.0 GPa; the flat modulus); density additive.tools/materials/pla "
          "(1.22-1.26 g/cm3); nu 0.36 assumed (not in these sources); strengths are UTS (PLA is brittle)"),
      material(
          "PETG-FDM", 1.27, 2000, 0.38, 44, 25,
          "additive.tools/materials/petg (FDM PETG: UTS 44-56 MPa in-layer, 25-38 MPa across the layers, "
          "E 2-3 GPa, 1.25-1.29 g/cm3; the lower ends); nu 0.38 assumed (not in this source)"),
      material("PA12-MJF", 1.01, 1800, 0.45, 48, 48,
               "HP PA12 technical data sheet (MJF: E 1.8 GPa XY and Z, tensile strength 48 MPa XY and Z, nu "
               "0.47 XY / "
               "0.43 Z (their mean), 1.01 g/cm3; elongation 20 % XY, 15 % Z)"),
  };
  return library;
}

std::string material_library_names() {
  std::string names;
  for (const fem::Material& m : material_library()) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

const fem::Material& library_material(const std::string& name) {
  for (const fem::Material& m : material_library())
    if (m.name == name) return m;
  throw std::invalid_argument("'material' \"" + name + "\" is not in the material library: use one of " +
                              material_library_names() + ", or give the material as an object");
}

}  // namespace orthocast::optimize
