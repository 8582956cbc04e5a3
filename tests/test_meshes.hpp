// Synthetic meshes with known geometry for the unit tests (all lengths mm).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "geometry/mesh.hpp"
#include "geometry/remesh.hpp"

namespace orthocast::test {

using geometry::SurfaceMesh;
using geometry::Vec3;

/// Open cylinder around the z axis from z = 0 to z = length, outward-oriented, `jitter_mm` random noise
/// (a perfectly regular cylinder is degenerate for Delaunay).
inline SurfaceMesh open_cylinder(double radius, double length, int around, int along, double jitter_mm = 1e-3,
                                 unsigned seed = 7) {
  SurfaceMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-jitter_mm, jitter_mm);
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * (i + 0.5 * (j % 2)) / around;
      const bool rim = j == 0 || j == along;
      m.vertices.emplace_back(radius * std::cos(a) + noise(rng), radius * std::sin(a) + noise(rng),
                              length * j / along + (rim ? 0.0 : noise(rng)));
    }
  auto id = [&](int i, int j) { return j * around + ((i % around) + around) % around; };
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      if (j % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  return m;
}

/// Axis-aligned closed box [0,a]x[0,b]x[0,c], outward-oriented.
inline SurfaceMesh box(double a, double b, double c) {
  SurfaceMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(a * (k & 1), b * ((k >> 1) & 1), c * ((k >> 2) & 1));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

/// Scaling about the origin.
inline Eigen::Affine3d scaling(double k) { return Eigen::Affine3d(Eigen::Scaling(k)); }

/// A rigid motion used by the pose-invariance tests.
inline Eigen::Isometry3d some_rigid_motion() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  T.pretranslate(Vec3(120.0, -45.0, 310.0));
  return T;
}

template <int Mode>
SurfaceMesh transformed(SurfaceMesh m, const Eigen::Transform<double, 3, Mode>& T) {
  for (Vec3& v : m.vertices) v = T * v;
  return m;
}

// ---- scan defects, as phone and depth-camera scans have them ----

/// Drops the triangles whose centroid lies within `radius` of `centre`: a hole in the scan.
inline SurfaceMesh with_hole(const SurfaceMesh& m, const Vec3& centre, double radius) {
  SurfaceMesh out = m;
  out.triangles.clear();
  for (const geometry::Triangle& t : m.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    if ((c - centre).norm() > radius) out.triangles.push_back(t);
  }
  return out;
}

/// The vertex nearest `near`.
inline int nearest_vertex(const SurfaceMesh& m, const Vec3& near) {
  int best = 0;
  for (int v = 1; v < static_cast<int>(m.vertices.size()); ++v)
    if ((m.vertices[v] - near).squaredNorm() < (m.vertices[best] - near).squaredNorm()) best = v;
  return best;
}

/// A flap of one triangle hung on the vertex nearest `near` by that vertex alone: a pinched
/// (non-manifold) vertex.
inline SurfaceMesh with_pinch(const SurfaceMesh& m, const Vec3& near) {
  SurfaceMesh out = m;
  const int v = nearest_vertex(m, near);
  const Vec3 p = m.vertices[v];
  const Vec3 normal = geometry::vertex_normals(m)[v];
  const Vec3 side = normal.unitOrthogonal();
  out.vertices.push_back(p + 4.0 * normal + 2.0 * side);
  out.vertices.push_back(p + 4.0 * normal - 2.0 * side);
  const int n = static_cast<int>(out.vertices.size());
  out.triangles.push_back({v, n - 1, n - 2});
  return out;
}

/// The triangles whose centroid lies within `radius` of `centre` reversed; `flipped` counts them.
inline SurfaceMesh with_flipped_patch(const SurfaceMesh& m, const Vec3& centre, double radius,
                                      std::size_t* flipped = nullptr) {
  SurfaceMesh out = m;
  std::size_t count = 0;
  for (geometry::Triangle& t : out.triangles) {
    const Vec3 c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
    if ((c - centre).norm() <= radius) std::swap(t[1], t[2]), ++count;
  }
  if (flipped) *flipped = count;
  return out;
}

/// A separate closed 3 mm box at `at`: an island (scanner noise).
inline SurfaceMesh with_island(const SurfaceMesh& m, const Vec3& at) {
  SurfaceMesh out = m;
  const SurfaceMesh chip = box(3, 3, 3);
  const int offset = static_cast<int>(out.vertices.size());
  for (const Vec3& v : chip.vertices) out.vertices.push_back(v + at);
  for (geometry::Triangle t : chip.triangles)
    out.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return out;
}

/// The vertex nearest `near` moved `gap_mm` from one of its neighbours (0: onto it; the triangles of the
/// edge between them become zero-area; small: needles).
inline SurfaceMesh with_degenerate_triangles(const SurfaceMesh& m, const Vec3& near, double gap_mm) {
  SurfaceMesh out = m;
  const int v = nearest_vertex(m, near);
  for (const geometry::Triangle& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] == v) {
        const Vec3 w = m.vertices[t[(k + 1) % 3]];
        out.vertices[v] = w + gap_mm * (m.vertices[v] - w).normalized();
        return out;
      }
  return out;
}

/// Every vertex moved by Gaussian noise of `sigma_mm` per coordinate (a depth camera's jitter).
inline SurfaceMesh with_noise(const SurfaceMesh& m, double sigma_mm, unsigned seed = 11) {
  SurfaceMesh out = m;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_mm);
  for (Vec3& v : out.vertices) v += Vec3(noise(rng), noise(rng), noise(rng));
  return out;
}

/// A depth camera's scan of a limb: remeshed to `edge_mm` facets, `noise_mm` of jitter, and a flap pinched
/// on the vertex nearest `pinch_near` (the defects of the open cast projects' scans).
inline SurfaceMesh depth_camera_scan(const SurfaceMesh& limb, double edge_mm, double noise_mm,
                                     const Vec3& pinch_near) {
  return with_pinch(with_noise(geometry::remesh_isotropic(limb, {edge_mm, 3}), noise_mm), pinch_near);
}

}  // namespace orthocast::test
