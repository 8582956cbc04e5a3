// The geometry of the reduced unknowns the iterative solver's multigrid needs (fem/petsc_solver.cpp):
// rigid-body modes, block sizes and the P2 -> P1 prolongation.
#include <array>
#include <vector>

#include "fem/elasticity_internal.hpp"

namespace orthocast::fem::detail {

// The rigid-body motions u = t + ω × (x - centroid) on the reduced unknowns, orthonormalized (modified
// Gram-Schmidt: the multigrid's aggregates are built from these columns, best conditioned when orthogonal),
// and whether the unknowns come in whole nodes.
UnknownGeometry unknown_geometry(const TetMesh& mesh, const DofMap& map) {
  std::vector<int> dof_of(map.free_count, -1);
  for (std::size_t i = 0; i < map.free_index.size(); ++i)
    if (map.free_index[i] >= 0) dof_of[map.free_index[i]] = static_cast<int>(i);
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : mesh.nodes) centre += p;
  centre /= static_cast<double>(std::max<std::size_t>(1, mesh.nodes.size()));
  UnknownGeometry g;
  g.rigid_body_modes.resize(map.free_count, 6);
  for (int j = 0; j < map.free_count; ++j) {
    const int node = dof_of[j] / 3, k = dof_of[j] % 3;
    const Vec3 x = mesh.nodes[node] - centre;
    for (int t = 0; t < 3; ++t) g.rigid_body_modes(j, t) = t == k ? 1.0 : 0.0;
    const Vec3 e = Vec3::Unit(k);  // the k component of ω × x for ω = e_x, e_y, e_z: (e_axis × x)_k
    for (int axis = 0; axis < 3; ++axis) g.rigid_body_modes(j, 3 + axis) = Vec3::Unit(axis).cross(x).dot(e);
  }
  orthonormalize_columns(g.rigid_body_modes);
  bool whole_nodes = map.free_count % 3 == 0;
  for (int j = 0; whole_nodes && j < map.free_count; j += 3)
    whole_nodes = dof_of[j] % 3 == 0 && dof_of[j + 1] == dof_of[j] + 1 && dof_of[j + 2] == dof_of[j] + 2;
  g.block_size = whole_nodes ? 3 : 1;
  if (mesh.nodes_per_element == 10) {
    // The linear elements' unknowns: every free dof of a vertex node, in dof order.
    std::vector<char> vertex(mesh.nodes.size(), 0);
    std::vector<std::array<int, 2>> edge_of(mesh.nodes.size(), {-1, -1});
    static constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};  // C3D10's order
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      const int* t = &mesh.connectivity[10 * e];
      for (int k = 0; k < 4; ++k) vertex[t[k]] = 1;
      for (int k = 0; k < 6; ++k) edge_of[t[4 + k]] = {t[kEdges[k][0]], t[kEdges[k][1]]};
    }
    std::vector<int> coarse(map.free_index.size(), -1);
    int coarse_count = 0;
    for (std::size_t i = 0; i < map.free_index.size(); ++i)
      if (map.free_index[i] >= 0 && vertex[i / 3]) coarse[i] = coarse_count++;
    std::vector<Eigen::Triplet<double, int>> entries;
    entries.reserve(static_cast<std::size_t>(map.free_count) * 2);
    for (int j = 0; j < map.free_count; ++j) {
      const int node = dof_of[j] / 3, k = dof_of[j] % 3;
      if (vertex[node]) {
        entries.emplace_back(j, coarse[dof_of[j]], 1.0);
        continue;
      }
      for (int end : edge_of[node])
        if (end >= 0 && coarse[3 * end + k] >= 0) entries.emplace_back(j, coarse[3 * end + k], 0.5);
    }
    g.coarse_prolongation.resize(map.free_count, coarse_count);
    g.coarse_prolongation.setFromTriplets(entries.begin(), entries.end());
    bool whole = coarse_count % 3 == 0;
    for (std::size_t i = 0; whole && i < coarse.size(); i += 3)
      whole = (coarse[i] < 0) == (coarse[i + 1] < 0) && (coarse[i] < 0) == (coarse[i + 2] < 0);
    g.coarse_block_size = whole ? 3 : 1;
  }
  return g;
}

}  // namespace orthocast::fem::detail
