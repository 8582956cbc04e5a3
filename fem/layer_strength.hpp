// A printed part is weakest across its layers: the layer criterion beside von Mises. With the build direction
// n (the printer's z axis in the part's frame) the stress vector on the layer plane, σ n, splits into the
// normal stress across the layers σ_n = n·σ·n and the shear along them τ = |σ n - σ_n n|; the interfaces open
// under tension across them (compression does not separate layers) and slide under shear. The index
//   I = sqrt((max(σ_n, 0) / S_across)² + (τ / S_shear)²)
// (a quadratic interaction of the two interface modes, as the matrix-mode criteria of laminates weigh normal
// and shear tractions on a ply's plane) is 1 where the layers fail; S are the material's derated cross-layer
// and interlayer-shear strengths (fem::Material). Its equivalent stress, allowable x I, is the von Mises
// stress that would give the same safety factor, so the safety factor divides the larger of the two.
#pragma once

#include "fem/elasticity.hpp"
#include "fem/material.hpp"
#include "fem/tet_element.hpp"

namespace orthocast::fem {

/// The layer criterion's index at `stress` (Voigt, MPa) for the unit `build_direction`.
double layer_index(const Vec6& stress, const Vec3& build_direction, double across_mpa, double shear_mpa);

/// Fills solution.layer_stress_gauss and layer_stress_nodal with the layer criterion's equivalent stress
/// (material.allowable() x the index; nodal: each element's value at the node averaged over the elements
/// sharing it, as von_mises_nodal). @pre material.has_layer_strength(); build_direction non-zero.
void add_layer_stress(const TetMesh& mesh, const Material& material, const Vec3& build_direction,
                      ElasticSolution& solution);

}  // namespace orthocast::fem
