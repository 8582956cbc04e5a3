// FEA result files: a ParaView VTU of the solution, and a CalculiX deck that reproduces the analysis
// independently (same nodes, elements, material, supports and pressure loads).
#pragma once

#include <iosfwd>

#include "fem/elasticity.hpp"
#include "fem/material.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// VTK XML unstructured grid (ASCII): point fields displacement_mm, von_mises_mpa (nodal average),
/// safety_factor (yield / nodal von Mises); cell field von_mises_max_gauss_mpa.
void write_vtu(std::ostream& out, const TetMesh& mesh, const ElasticSolution& solution,
               const Material& material);

/// CalculiX input deck (C3D10 or C3D4; units mm, N, MPa): *BOUNDARY for fixed nodes and axis-aligned
/// rollers, *EQUATION for oblique rollers, *DLOAD face pressures (CalculiX integrates them itself), and
/// *NODE PRINT / *EL PRINT of U and S into the .dat file.
void write_calculix_deck(std::ostream& out, const TetMesh& mesh, const Material& material,
                         const LoadCase& load);

}  // namespace orthocast::fem
