#include "fem/tet_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace orthocast::fem {
namespace {

// Corner indices (0-based) of CalculiX faces S1..S4, each ordered with its normal pointing outward for a
// positively oriented tetrahedron, and the local mid-edge node of each face edge (a-b, b-c, c-a).
constexpr int kFaceCorners[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
// Local mid-edge node index for edge (i, j) of corners: 4:(0,1) 5:(1,2) 6:(2,0) 7:(0,3) 8:(1,3) 9:(2,3).
int mid_node(int i, int j) {
  if (i > j) std::swap(i, j);
  if (i == 0 && j == 1) return 4;
  if (i == 1 && j == 2) return 5;
  if (i == 0 && j == 2) return 6;
  if (i == 0 && j == 3) return 7;
  if (i == 1 && j == 3) return 8;
  return 9;  // (2, 3)
}

std::array<int, 4> oriented(const std::vector<Vec3>& x, std::array<int, 4> t) {
  const double det = (x[t[1]] - x[t[0]]).dot((x[t[2]] - x[t[0]]).cross(x[t[3]] - x[t[0]]));
  if (det < 0) std::swap(t[1], t[2]);
  return t;
}

}  // namespace

TetMesh make_linear(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets) {
  TetMesh m;
  m.nodes = nodes;
  m.nodes_per_element = 4;
  m.connectivity.reserve(tets.size() * 4);
  for (const auto& t : tets)
    for (int v : oriented(nodes, t)) m.connectivity.push_back(v);
  return m;
}

TetMesh make_quadratic(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets) {
  TetMesh m;
  m.nodes = nodes;
  m.nodes_per_element = 10;
  m.connectivity.reserve(tets.size() * 10);
  std::unordered_map<std::uint64_t, int> mid;
  mid.reserve(tets.size() * 2);
  static constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (const auto& t_in : tets) {
    const std::array<int, 4> t = oriented(nodes, t_in);
    for (int v : t) m.connectivity.push_back(v);
    for (const auto& e : kEdges) {
      const int a = t[e[0]], b = t[e[1]];
      auto [it, inserted] = mid.emplace(edge_key(a, b), static_cast<int>(m.nodes.size()));
      if (inserted) m.nodes.push_back(0.5 * (nodes[a] + nodes[b]));
      m.connectivity.push_back(it->second);
    }
  }
  return m;
}

int RefinedTets::midpoint(int a, int b) const { return edge_midpoint.at(edge_key(a, b)); }

RefinedTets refine_uniformly(const std::vector<Vec3>& nodes, const std::vector<std::array<int, 4>>& tets) {
  RefinedTets r;
  r.nodes = nodes;
  r.tets.reserve(tets.size() * 8);
  auto mid = [&](int a, int b) {
    auto [it, inserted] = r.edge_midpoint.emplace(edge_key(a, b), static_cast<int>(r.nodes.size()));
    if (inserted) r.nodes.push_back(0.5 * (r.nodes[a] + r.nodes[b]));
    return it->second;
  };
  for (const auto& t : tets) {
    const int a = t[0], b = t[1], c = t[2], d = t[3];
    const int ab = mid(a, b), ac = mid(a, c), ad = mid(a, d), bc = mid(b, c), bd = mid(b, d), cd = mid(c, d);
    r.tets.push_back({a, ab, ac, ad});
    r.tets.push_back({ab, b, bc, bd});
    r.tets.push_back({ac, bc, c, cd});
    r.tets.push_back({ad, bd, cd, d});
    // The octahedron around the diagonal ac-bd: one tet per edge of the cycle ab-ad-cd-bc.
    r.tets.push_back({ac, bd, ab, ad});
    r.tets.push_back({ac, bd, ad, cd});
    r.tets.push_back({ac, bd, cd, bc});
    r.tets.push_back({ac, bd, bc, ab});
  }
  return r;
}

std::vector<BoundaryFace> boundary_faces(const TetMesh& mesh) {
  std::map<std::array<int, 3>, std::pair<int, int>>
      seen;  // sorted corners -> (element, local face), count via erase
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> key{el[kFaceCorners[f][0]], el[kFaceCorners[f][1]], el[kFaceCorners[f][2]]};
      std::sort(key.begin(), key.end());
      auto it = seen.find(key);
      if (it == seen.end())
        seen.emplace(key, std::make_pair(static_cast<int>(e), f));
      else
        seen.erase(it);  // interior face: shared by two elements
    }
  }
  std::vector<BoundaryFace> faces;
  faces.reserve(seen.size());
  for (const auto& [key, ef] : seen) {
    const auto [e, f] = ef;
    const int* el = mesh.element(e);
    BoundaryFace face;
    face.element = e;
    face.local_face = f + 1;
    for (int k = 0; k < 3; ++k) face.nodes[k] = el[kFaceCorners[f][k]];
    if (mesh.nodes_per_element == 10)
      for (int k = 0; k < 3; ++k)
        face.nodes[3 + k] = el[mid_node(kFaceCorners[f][k], kFaceCorners[f][(k + 1) % 3])];
    faces.push_back(face);
  }
  std::sort(faces.begin(), faces.end(), [](const BoundaryFace& a, const BoundaryFace& b) {
    return a.element != b.element ? a.element < b.element : a.local_face < b.local_face;
  });
  return faces;
}

double mesh_volume(const TetMesh& mesh) {
  double v = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    const Vec3& a = mesh.nodes[el[0]];
    v += (mesh.nodes[el[1]] - a).dot((mesh.nodes[el[2]] - a).cross(mesh.nodes[el[3]] - a)) / 6.0;
  }
  return v;
}

ElementShapes element_shapes(const TetMesh& mesh) {
  ElementShapes shapes;
  static constexpr int kOpposite[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const int* el = mesh.element(e);
    // Unit outward normal of the face opposite each corner.
    std::array<Vec3, 4> n;
    for (int v = 0; v < 4; ++v) {
      const Vec3& a = mesh.nodes[el[kOpposite[v][0]]];
      Vec3 normal = (mesh.nodes[el[kOpposite[v][1]]] - a).cross(mesh.nodes[el[kOpposite[v][2]]] - a);
      if (normal.dot(mesh.nodes[el[v]] - a) > 0) normal = -normal;
      const double length = normal.norm();
      n[v] = length > 0 ? Vec3(normal / length) : Vec3::Zero();
    }
    // The edge shared by the faces opposite k and l: dihedral angle π - angle(n_k, n_l).
    double lo = 180, hi = 0;
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l) {
        const double angle = 180.0 - std::acos(std::clamp(n[k].dot(n[l]), -1.0, 1.0)) * 180.0 / M_PI;
        lo = std::min(lo, angle);
        hi = std::max(hi, angle);
      }
    if (lo < shapes.min_dihedral_deg)
      shapes.min_dihedral_deg = lo, shapes.worst_element = static_cast<int>(e);
    shapes.max_dihedral_deg = std::max(shapes.max_dihedral_deg, hi);
    shapes.below_5_deg += lo < 5.0;
  }
  return shapes;
}

}  // namespace orthocast::fem
