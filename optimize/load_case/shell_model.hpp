// The search's model of the whole-cast load cases (rim forces and torques): the fea surface (the pattern's
// skin side with the holes cut, the gap bonded) moved out by half the wall onto the wall's mid-surface and
// analysed with thin-shell elements (fem/shell.hpp) - the proximal rim's loop clamped, the distal rim's loop
// carrying the case's resultant, as the solid model's rim walls do. A shell needs no tetrahedra and has six
// unknowns per surface vertex: on the bundled cast at the search's 2.5 mm surface a fiftieth of the solid
// model's unknowns (validation/README.md, "The shell search model").
#pragma once

#include <array>
#include <vector>

#include "fem/shell.hpp"
#include "geometry/centerline.hpp"
#include "geometry/fine_clip.hpp"
#include "geometry/mesh.hpp"
#include "optimize/config/config.hpp"

namespace orthocast::optimize {

struct ShellSearchModel {
  fem::ShellMesh mesh;
  std::vector<fem::ShellLoadCase> cases;  ///< the config's rim cases, in order, under their names
  fem::ShellOptions options;              ///< material, the support band of the solid model (fea)
  std::vector<int> proximal_loop;         ///< mid-surface points of the clamped rim
  std::vector<std::array<int, 2>> distal_edges;  ///< the loaded rim's edges
  /// How far the surface was moved out (t / 2 unless a crease sharper than that forced less).
  double offset_mm = 0;
};

/// Whether a load case is one the shell model holds (a case on the rims).
bool shell_holds(const LoadCaseParams& c);

/// The shell model of `fea_surface` (pattern.with_holes: holes open, the two rims its only other boundary
/// loops) for every rim case of the config.
/// @throws std::invalid_argument when the config has no rim case or a rim force's direction needs a marker;
///         std::runtime_error when the surface has no loop on each end plane.
ShellSearchModel shell_search_model(const geometry::SurfaceMesh& fea_surface, const geometry::Centerline& centerline,
                                    const geometry::EndPlanes& ends, const DesignConfig& config);

}  // namespace orthocast::optimize
