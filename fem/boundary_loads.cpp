// The boundary loads of the elastic solve: pressure on the faces inside the paper's rings round the holes
// (area-weighted sub-triangle quadrature), tractions from a resultant force and torque, and their nodal
// forces.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "fem/elasticity.hpp"
#include "fem/tet_element.hpp"

namespace orthocast::fem {

namespace {

// Calls visit(barycentric (l0, l1, l2), weight) at the centroids of the n x n sub-triangles of a triangle;
// the weights (each sub-triangle's share of the area) sum to 1.
template <class Visit>
void for_each_subtriangle_centroid(int n, const Visit& visit) {
  const double w = 1.0 / (n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      // upward sub-triangle (i, j), (i+1, j), (i, j+1) and, inside, the downward one
      visit((i + 1.0 / 3) / n, (j + 1.0 / 3) / n, w);
      if (i + j + 1 < n) visit((i + 2.0 / 3) / n, (j + 2.0 / 3) / n, w);
    }
}

// The rings that can hold a point of triangle (a, b, c): its bounding sphere about the centroid meets the
// ring's solid (a cylindrical shell cut to [along_min, along_max]). Candidate faces are tested against a
// load's every ring (all holes of the paper's case), so the quadrature below runs on these few only.
std::vector<const PressureRing*> rings_reaching(const Vec3& a, const Vec3& b, const Vec3& c,
                                                const std::vector<PressureRing>& rings) {
  const Vec3 centroid = (a + b + c) / 3.0;
  const double size = std::max({(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
  std::vector<const PressureRing*> near;
  for (const PressureRing& r : rings) {
    const Vec3 d = centroid - r.centre;
    const double along = d.dot(r.axis);
    if (along < r.along_min_mm - size || along > r.along_max_mm + size) continue;
    const double across = (d - along * r.axis).norm();
    if (across > r.outer_radius_mm + size || across < r.inner_radius_mm - size) continue;
    near.push_back(&r);
  }
  return near;
}

bool inside_any(const std::vector<const PressureRing*>& rings, const Vec3& x) {
  for (const PressureRing* r : rings)
    if (r->contains(x)) return true;
  return false;
}

}  // namespace

double area_inside_rings(const Vec3& a, const Vec3& b, const Vec3& c,
                         const std::vector<PressureRing>& rings) {
  const std::vector<const PressureRing*> near = rings_reaching(a, b, c, rings);
  if (near.empty()) return 0;
  const double area = 0.5 * (b - a).cross(c - a).norm();
  double inside = 0;
  for_each_subtriangle_centroid(kPressureRingSubdivision, [&](double l1, double l2, double w) {
    if (inside_any(near, a + l1 * (b - a) + l2 * (c - a))) inside += w;
  });
  return inside * area;
}

double pressure_face_forces(const TetMesh& mesh, const LoadCase& load, const PressureFace& pf,
                            const std::function<void(int node, const Vec3& force)>& add) {
  const auto& v = pf.face.nodes;
  const Vec3 &x0 = mesh.nodes[v[0]], &x1 = mesh.nodes[v[1]], &x2 = mesh.nodes[v[2]];
  const Vec3 area_normal = 0.5 * (x1 - x0).cross(x2 - x0);  // |.| = area, direction outward
  const Vec3 force = -pf.pressure_mpa * area_normal;        // total force on the whole face, N
  const bool quadratic = mesh.nodes_per_element == 10;
  if (pf.region < 0) {
    // On a flat 6-node triangle ∫ N_corner dA = 0 and ∫ N_mid dA = A/3: the load goes to the mid-sides.
    const int first = quadratic ? 3 : 0;
    for (int k = first; k < first + 3; ++k) add(v[k], force / 3.0);
    return area_normal.norm();
  }
  // Part of the face: ∫ N_a χ dA by the midpoint rule on sub-triangles (χ = 1 inside a ring). Face nodes
  // are corners 0-2 and mid-sides 3 (0-1), 4 (1-2), 5 (2-0), as BoundaryFace orders them.
  const std::vector<const PressureRing*> rings =
      rings_reaching(x0, x1, x2, load.pressure_regions.at(pf.region));
  if (rings.empty()) return 0;
  double share[6] = {0, 0, 0, 0, 0, 0}, inside = 0;
  for_each_subtriangle_centroid(kPressureRingSubdivision, [&](double l1, double l2, double w) {
    if (!inside_any(rings, x0 + l1 * (x1 - x0) + l2 * (x2 - x0))) return;
    const double l0 = 1 - l1 - l2;
    inside += w;
    if (quadratic) {
      share[0] += w * l0 * (2 * l0 - 1), share[1] += w * l1 * (2 * l1 - 1), share[2] += w * l2 * (2 * l2 - 1);
      share[3] += w * 4 * l0 * l1, share[4] += w * 4 * l1 * l2, share[5] += w * 4 * l2 * l0;
    } else {
      share[0] += w * l0, share[1] += w * l1, share[2] += w * l2;
    }
  });
  if (inside == 0) return 0;
  for (int k = 0; k < (quadratic ? 6 : 3); ++k) add(v[k], share[k] * force);
  return inside * area_normal.norm();
}

double traction_face_forces(const TetMesh& mesh, const TractionLoad& t, const BoundaryFace& face,
                            const std::function<void(int node, const Vec3& force)>& add) {
  const auto& v = face.nodes;
  const Vec3 &x0 = mesh.nodes[v[0]], &x1 = mesh.nodes[v[1]], &x2 = mesh.nodes[v[2]];
  const double area = 0.5 * (x1 - x0).cross(x2 - x0).norm();
  // t is affine, so t(x) = Σ_i l_i t(x_i) on the flat face, and f_a = A Σ_i t(x_i) ∫ N_a l_i dA / A with
  // ∫ l_a^p l_b^q l_c^r dA = 2A p! q! r! / (p + q + r + 2)!.
  const Vec3 tc[3] = {t.uniform_mpa + t.gradient * (x0 - t.origin),
                      t.uniform_mpa + t.gradient * (x1 - t.origin),
                      t.uniform_mpa + t.gradient * (x2 - t.origin)};
  const Vec3 sum = tc[0] + tc[1] + tc[2];
  if (mesh.nodes_per_element == 10) {
    // corner a: ∫ l_a (2 l_a - 1) l_i = A/30 (i = a), -A/60 (i ≠ a); mid-side ab: ∫ 4 l_a l_b l_i = 2A/15
    // (i = a, b), A/15 (i = c).
    for (int a = 0; a < 3; ++a) add(v[a], area * (tc[a] / 30.0 - (sum - tc[a]) / 60.0));
    for (int m = 0; m < 3; ++m) {
      const int a = m, b = (m + 1) % 3;  // mid-side nodes 3 (0-1), 4 (1-2), 5 (2-0)
      add(v[3 + m], area * (2.0 * (tc[a] + tc[b]) / 15.0 + (sum - tc[a] - tc[b]) / 15.0));
    }
  } else {
    // ∫ l_a l_i = A/6 (i = a), A/12 (i ≠ a)
    for (int a = 0; a < 3; ++a) add(v[a], area * (tc[a] / 6.0 + (sum - tc[a]) / 12.0));
  }
  return area;
}

TractionLoad resultant_traction(const TetMesh& mesh, std::vector<BoundaryFace> faces, const Vec3& force_n,
                                const Vec3& axis, double torque_nmm) {
  if (faces.empty()) throw std::invalid_argument("a force or torque needs faces to act on");
  double area = 0;
  Vec3 moment = Vec3::Zero();
  for (const BoundaryFace& f : faces) {
    const Vec3 &a = mesh.nodes[f.nodes[0]], &b = mesh.nodes[f.nodes[1]], &c = mesh.nodes[f.nodes[2]];
    const double A = triangle_area(a, b, c);
    area += A;
    moment += A * (a + b + c) / 3.0;
  }
  if (!(area > 0)) throw std::invalid_argument("the faces a force or torque acts on have no area");
  TractionLoad t;
  t.origin = moment / area;
  t.uniform_mpa = force_n / area;
  if (torque_nmm != 0) {
    const Vec3 n = axis.normalized();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - n * n.transpose();
    double polar = 0;  // ∫ |y|² dA with y = P (x - c) linear: (A / 12) (Σ |y_i|² + |Σ y_i|²)
    for (const BoundaryFace& f : faces) {
      const Vec3 &a = mesh.nodes[f.nodes[0]], &b = mesh.nodes[f.nodes[1]], &c = mesh.nodes[f.nodes[2]];
      const Vec3 ya = across * (a - t.origin), yb = across * (b - t.origin), yc = across * (c - t.origin);
      polar += triangle_area(a, b, c) / 12.0 *
               (ya.squaredNorm() + yb.squaredNorm() + yc.squaredNorm() + (ya + yb + yc).squaredNorm());
    }
    if (!(polar > 0)) throw std::invalid_argument("a torque needs faces away from its axis");
    Eigen::Matrix3d cross;  // cross * v = n × v
    cross << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
    t.gradient = torque_nmm / polar * cross;
  }
  t.faces = std::move(faces);
  return t;
}

}  // namespace orthocast::fem
