// Synthetic meshes with known geometry for the unit tests (all lengths mm).
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "geometry/mesh.hpp"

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

}  // namespace orthocast::test
