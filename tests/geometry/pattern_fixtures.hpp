// A straight tube (radius kR, length kL, ~1 mm edges) along +z with its axis as the centerline, a marker on
// +x and the two end planes: the surface-pattern tests' cast.
#pragma once

#include <array>

#include "geometry/centerline.hpp"
#include "geometry/surface_pattern.hpp"
#include "test_meshes.hpp"

namespace orthocast::test {

using geometry::Centerline, geometry::PatternParams, geometry::Plane, geometry::SurfaceMesh, geometry::Vec3;

inline constexpr double kR = 20, kL = 120;

inline const SurfaceMesh& tube() {
  static const SurfaceMesh t = test::open_cylinder(kR, kL, 126, 120, 1e-4);  // ~1 mm edges
  return t;
}

inline Centerline axis() {
  Centerline c;
  for (int i = 0; i <= static_cast<int>(kL); ++i) {
    c.points.emplace_back(0, 0, i);
    c.radius_mm.push_back(kR);
  }
  c.length_mm = kL;
  return c;
}

inline PatternParams params() {
  PatternParams p;
  p.marker = Vec3(kR, 0, 60);  // reference direction +x
  return p;
}

inline const std::array<geometry::Plane, 2> kEnds{Plane{Vec3(0, 0, 0), Vec3::UnitZ()},
                                                  Plane{Vec3(0, 0, kL), -Vec3::UnitZ()}};

}  // namespace orthocast::test
