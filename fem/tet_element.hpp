// The reference tetrahedron: quadrature rules, shape functions, the strain-displacement matrix B and the
// isotropic elasticity matrix D, and the element matrices built from them (the weak form of elasticity.hpp).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "fem/material.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;  ///< stress or strain, Voigt order xx, yy, zz, xy, yz, zx

struct QuadraturePoint {
  Vec3 natural;   ///< (xi, eta, zeta) on the reference tetrahedron
  double weight;  ///< on the reference tetrahedron (volume 1/6)
};

/// Degree-2 rule (4 points, exact for the quadratic BᵀDB of 10-node tets) or the 1-point rule for 4-node
/// tets.
const std::vector<QuadraturePoint>& quadrature(int nodes_per_element);

/// Natural coordinates of the 10 nodes (corners, then mid-edges in C3D10 order).
const std::array<Vec3, 10>& node_naturals();

/// Shape-function values N_a at a natural point (4 or 10 of them).
Eigen::VectorXd shape_values(int nodes_per_element, const Vec3& natural);

/// Shape-function gradients in physical space (row a = ∇N_a) at a natural point, and det J.
/// @throws std::invalid_argument for an inverted or degenerate element (det J <= 0).
Eigen::MatrixXd shape_gradients(const TetMesh& mesh, const int* element_nodes, const Vec3& natural,
                                double* det_j);

/// Strain-displacement matrix B (6 x 3n), engineering shear strains.
Eigen::MatrixXd strain_displacement(const Eigen::MatrixXd& gradients);

/// Isotropic elasticity matrix D: σ = D ε.
Mat6 elasticity_matrix(const Material& material);

/// Physical position of a natural point (straight-edged elements: the corners' barycentric combination).
Vec3 natural_to_physical(const TetMesh& mesh, const int* element_nodes, const Vec3& natural);

/// Von Mises equivalent stress of a stress vector (Voigt order), MPa.
double von_mises(const Vec6& stress);

/// Element stiffness matrix K_e = Σ_q Bᵀ D B JxW: 3n x 3n, n = nodes_per_element.
Eigen::MatrixXd element_stiffness(const TetMesh& mesh, std::size_t element, const Material& material);

/// Stress (Voigt, MPa) at natural coordinates of an element for a displacement field (3 x #N, mm).
Vec6 element_stress(const TetMesh& mesh, std::size_t element, const Material& material,
                    const Eigen::VectorXd& displacement, const Vec3& natural);

}  // namespace orthocast::fem
