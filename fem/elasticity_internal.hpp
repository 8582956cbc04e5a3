// What the elastic solve's files share and nobody else needs: the dof numbering, the multigrid's geometry of
// the unknowns and the grouping of cases by their supports (elasticity.cpp, unknown_geometry.cpp,
// support_groups.cpp).
#pragma once

#include <vector>

#include "fem/elasticity.hpp"
#include "fem/linear_solver.hpp"

namespace orthocast::fem::detail {

// Which dofs the supports constrain and how the free ones are numbered in the reduced system.
struct DofMap {
  std::vector<char> constrained;  // per dof (3 per node)
  std::vector<int> free_index;    // per dof: its row in the reduced system, -1 if constrained
  int free_count = 0;
  std::vector<RollerNode> penalty_rollers;  // rollers with oblique normals (a penalty spring each)
};

/// The rigid-body motions u = t + ω × (x - centroid) on the reduced unknowns, orthonormalized, whether the
/// unknowns come in whole nodes and, for quadratic elements, the prolongation from the linear elements'
/// unknowns (the p-multigrid's coarse space).
UnknownGeometry unknown_geometry(const TetMesh& mesh, const DofMap& map);

/// Cases that can share one factorization: the same rollers, fixed node sets ordered by inclusion.
struct SupportGroup {
  std::vector<int> cases;                     ///< indices, fewest fixed nodes first
  std::vector<std::vector<int>> fixed_nodes;  ///< each case's, sorted
};

/// The cases grouped by their supports (a case with prescribed displacements alone in its group).
/// @throws std::invalid_argument for a fixed node index out of range.
std::vector<SupportGroup> group_by_supports(const std::vector<LoadCase>& cases, std::size_t nodes);

/// The group's numbering of map's free dofs: every case's extra fixed dofs a tail of it. Returns per case how
/// many trailing unknowns it holds at zero.
std::vector<int> number_for_group(const SupportGroup& g, DofMap& map);

}  // namespace orthocast::fem::detail
