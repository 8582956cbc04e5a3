// Tetrahedral meshes on plain arrays: linear (4-node) and quadratic (10-node) tetrahedra.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace orthocast::fem {

using Vec3 = Eigen::Vector3d;

/// A tetrahedral mesh. Lengths in mm.
/// Node order per element follows CalculiX/Abaqus C3D4 / C3D10: corners 1-4 with positive volume
/// (det[x2-x1, x3-x1, x4-x1] > 0), then the mid-edge nodes of edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4.
struct TetMesh {
  std::vector<Vec3> nodes;        ///< #N positions, mm
  int nodes_per_element = 10;     ///< 4 (linear) or 10 (quadratic)
  std::vector<int> connectivity;  ///< #E x nodes_per_element node indices, row-major

  std::size_t element_count() const { return connectivity.size() / nodes_per_element; }
  const int* element(std::size_t e) const { return connectivity.data() + e * nodes_per_element; }
};

/// A boundary face of the mesh: its corner nodes (3) and, for quadratic meshes, mid-edge nodes of edges
/// a-b, b-c, c-a; ordered so that the right-hand normal points out of the solid.
struct BoundaryFace {
  std::array<int, 6> nodes{-1, -1, -1, -1, -1, -1};
  int element = -1;     ///< the element the face belongs to
  int local_face = -1;  ///< CalculiX face number 1..4 (S1: 1-2-3, S2: 1-4-2, S3: 2-4-3, S4: 3-4-1)
};

/// Mid-edge mid-points turn a linear mesh into a quadratic one (straight edges: exact for a mesh of a
/// polyhedral surface). Elements are re-oriented to positive volume.
TetMesh make_quadratic(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets);

/// The linear mesh itself (re-oriented to positive volume), for comparisons with linear elements.
TetMesh make_linear(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets);

/// Uniform ("red") refinement of a linear tet mesh: every tet into eight (four corner tets and the inner
/// octahedron split along one diagonal), new nodes at edge midpoints. The geometry is unchanged, so a
/// sequence of refinements is a clean convergence study. `midpoint(a, b)` of the result gives the node
/// created on edge a-b (for splitting surface triangles alike).
struct RefinedTets {
  std::vector<Vec3> nodes;
  std::vector<std::array<int, 4>> tets;
  std::unordered_map<std::uint64_t, int> edge_midpoint;
  int midpoint(int a, int b) const;
};
RefinedTets refine_uniformly(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets);

/// Faces that belong to exactly one element, outward-oriented.
std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh);

/// Area of the triangle (a, b, c), mm².
inline double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

/// Key of the undirected edge {a, b}: the same for (a, b) and (b, a).
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// Sum of element volumes, mm³.
double mesh_volume(const TetMesh& mesh);

/// The corner tetrahedra's shapes: their dihedral angles (between the two faces at each edge). TetGen's -q
/// bounds the radius-edge ratio, which does not exclude slivers (four corners near one plane: dihedral
/// angles near 0° and 180°), so the mesh's report gives them.
struct ElementShapes {
  double min_dihedral_deg = 180, max_dihedral_deg = 0;
  std::size_t below_5_deg = 0;  ///< elements with a dihedral angle below 5° (slivers and caps)
  int worst_element = -1;       ///< the element with the smallest dihedral angle
};
ElementShapes element_shapes(const TetMesh& mesh);

}  // namespace orthocast::fem
