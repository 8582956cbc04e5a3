#include "geometry/mesh.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>
#include <span>
#include <stdexcept>
#include <unordered_map>

namespace orthocast::geometry {
namespace {

// Directed edges grouped by their start vertex (compressed rows): every edge query the topology checks
// need is a scan of one vertex's few outgoing edges, with no hash map over all edges.
class OutgoingEdges {
 public:
  explicit OutgoingEdges(const SurfaceMesh& mesh) : offset_(mesh.vertices.size() + 1, 0) {
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) ++offset_[t[k] + 1];
    for (std::size_t i = 1; i < offset_.size(); ++i) offset_[i] += offset_[i - 1];
    target_.resize(offset_.back());
    std::vector<std::size_t> fill(offset_.begin(), offset_.end() - 1);
    for (const Triangle& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) target_[fill[t[k]]++] = t[(k + 1) % 3];
  }
  int vertex_count() const { return static_cast<int>(offset_.size()) - 1; }
  std::span<const int> targets(int a) const {
    return {target_.data() + offset_[a], target_.data() + offset_[a + 1]};
  }
  int count(int a, int b) const {
    int n = 0;
    for (int t : targets(a)) n += t == b;
    return n;
  }

 private:
  std::vector<std::size_t> offset_;
  std::vector<int> target_;
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

}  // namespace

BoundingBox bounding_box(const SurfaceMesh& mesh) {
  BoundingBox box;
  if (mesh.vertices.empty()) return box;
  box.min = box.max = mesh.vertices.front();
  for (const Vec3& p : mesh.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

EdgeTopology edge_topology(const SurfaceMesh& mesh) {
  const OutgoingEdges out(mesh);
  EdgeTopology topo;
  for (int a = 0; a < out.vertex_count(); ++a) {
    const std::span<const int> targets = out.targets(a);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const int b = targets[i];
      if (std::find(targets.begin(), targets.begin() + i, b) != targets.begin() + i)
        continue;  // each a->b once
      const int forward = out.count(a, b), backward = out.count(b, a);
      topo.misoriented_edges += forward - 1;
      if (backward == 0) ++topo.boundary_edges;
      if (a < b || backward == 0) {
        ++topo.edges;
        if (forward + backward > 2) ++topo.non_manifold_edges;
      }
    }
  }
  return topo;
}

std::vector<std::vector<int>> boundary_loops(const SurfaceMesh& mesh) {
  const OutgoingEdges out(mesh);
  // A boundary edge a->b of a triangle has no twin b->a; the boundary loop walks a->b, so the
  // next boundary edge starts at b.
  std::unordered_map<int, int> next;
  for (int a = 0; a < out.vertex_count(); ++a)
    for (int b : out.targets(a))
      if (out.count(b, a) == 0 && !next.emplace(a, b).second)
        throw std::runtime_error("boundary_loops: vertex " + std::to_string(a) +
                                 " lies on two boundary loops (pinched boundary); repair the mesh");
  std::vector<std::vector<int>> loops;
  std::unordered_map<int, bool> visited;
  for (const auto& [start, unused] : next) {
    if (visited[start]) continue;
    std::vector<int> loop;
    int v = start;
    while (!visited[v]) {
      visited[v] = true;
      loop.push_back(v);
      auto it = next.find(v);
      if (it == next.end()) throw std::runtime_error("boundary_loops: open boundary chain; repair the mesh");
      v = it->second;
    }
    loops.push_back(std::move(loop));
  }
  // Deterministic order: longest loop first.
  std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  return loops;
}

std::vector<int> triangle_components(const SurfaceMesh& mesh, int* component_count) {
  UnionFind uf(static_cast<int>(mesh.vertices.size()));
  for (const Triangle& t : mesh.triangles) {
    uf.unite(t[0], t[1]);
    uf.unite(t[1], t[2]);
  }
  std::unordered_map<int, int> label_of_root;
  std::vector<int> labels(mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const int root = uf.find(mesh.triangles[f][0]);
    auto [it, inserted] = label_of_root.emplace(root, static_cast<int>(label_of_root.size()));
    labels[f] = it->second;
  }
  if (component_count) *component_count = static_cast<int>(label_of_root.size());
  return labels;
}

SurfaceMesh extract_triangles(const SurfaceMesh& mesh, const std::vector<bool>& keep) {
  SurfaceMesh out;
  std::vector<int> new_index(mesh.vertices.size(), -1);
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!keep[f]) continue;
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      int& idx = new_index[mesh.triangles[f][k]];
      if (idx < 0) {
        idx = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[mesh.triangles[f][k]]);
      }
      t[k] = idx;
    }
    out.triangles.push_back(t);
  }
  return out;
}

std::vector<Vec3> vertex_normals(const SurfaceMesh& mesh) {
  std::vector<Vec3> normals(mesh.vertices.size(), Vec3::Zero());
  for (const Triangle& t : mesh.triangles) {
    // The cross product's length is twice the area: area weighting comes for free.
    const Vec3 n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (Vec3& n : normals) {
    const double len = n.norm();
    if (len > 0) n /= len;
  }
  return normals;
}

std::vector<std::vector<int>> vertex_neighbours(const SurfaceMesh& mesh) {
  std::vector<std::vector<int>> adj(mesh.vertices.size());
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      adj[t[k]].push_back(t[(k + 1) % 3]);
      adj[t[k]].push_back(t[(k + 2) % 3]);
    }
  for (auto& list : adj) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return adj;
}

double surface_area(const SurfaceMesh& mesh) {
  double area = 0;
  for (const Triangle& t : mesh.triangles) area += triangle_area(mesh, t);
  return area;
}

double signed_volume(const SurfaceMesh& mesh) {
  double six_volume = 0;
  for (const Triangle& t : mesh.triangles)
    six_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six_volume / 6.0;
}

double mean_edge_length(const SurfaceMesh& mesh) {
  if (mesh.triangles.empty()) return 0;
  double sum = 0;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) sum += (mesh.vertices[t[k]] - mesh.vertices[t[(k + 1) % 3]]).norm();
  return sum / (3.0 * mesh.triangles.size());
}

Plane fit_plane(const std::vector<Vec3>& points) {
  Plane plane;
  if (points.empty()) return plane;
  Vec3 centroid = Vec3::Zero();
  for (const Vec3& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  plane.point = centroid;
  plane.normal = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal direction
  return plane;
}

void reverse_orientation(SurfaceMesh& mesh) {
  for (Triangle& t : mesh.triangles) std::swap(t[1], t[2]);
}

std::vector<Vec3> cap_boundary_loops(SurfaceMesh& mesh) {
  std::vector<Vec3> centroids;
  for (const std::vector<int>& loop : boundary_loops(mesh)) {
    // The area centroid of the loop's fan, not the mean of its vertices: it does not move when a rim is
    // subdivided differently (a clip's rim vertices depend on where the scan's edges cross the plane).
    Vec3 apex = Vec3::Zero();
    for (int v : loop) apex += mesh.vertices[v];
    apex /= static_cast<double>(loop.size());
    Vec3 c = Vec3::Zero();
    double area = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vec3& p = mesh.vertices[loop[i]];
      const Vec3& q = mesh.vertices[loop[(i + 1) % loop.size()]];
      const double a = triangle_area(apex, p, q);
      c += a * (apex + p + q) / 3.0;
      area += a;
    }
    c = area > 0 ? Vec3(c / area) : apex;
    const int ci = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(c);
    // The loop runs along its triangles' edges; the cap uses each edge reversed.
    for (std::size_t i = 0; i < loop.size(); ++i)
      mesh.triangles.push_back({loop[(i + 1) % loop.size()], loop[i], ci});
    centroids.push_back(c);
  }
  return centroids;
}

}  // namespace orthocast::geometry
