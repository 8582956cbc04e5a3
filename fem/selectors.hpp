// Picking triangles of a solid's surface for supports, loads and local mesh sizes: by plane, cylinder,
// sphere, box, explicit indices, or a union of those.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// Picks triangles of the input surface. Geometric selectors test vertices (plane, cylinder: all three
/// within tolerance) or centroids (sphere, box).
struct Selector {
  enum class Kind { plane, cylinder, sphere, box, triangles, any };
  Kind kind = Kind::plane;
  Vec3 point = Vec3::Zero();       ///< plane point, cylinder axis point, sphere centre
  Vec3 direction = Vec3::UnitZ();  ///< plane normal, cylinder axis
  double radius_mm = 0;            ///< cylinder / sphere radius
  double tolerance_mm = 0.01;      ///< plane / cylinder distance tolerance
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();
  std::vector<int> triangles;  ///< explicit triangle indices
  std::vector<Selector> any;   ///< union of these
  std::string label;           ///< how the config names it, for error messages
};

/// The selector of these triangles, by index, named `label` in messages.
Selector triangle_selector(std::vector<int> triangles, std::string label);

/// Indices of the triangles a selector picks (sorted, unique).
/// @throws std::invalid_argument for an explicit index out of range.
std::vector<int> select_triangles(const std::vector<Vec3>& points,
                                  const std::vector<std::array<int, 3>>& triangles, const Selector& selector);

/// select_triangles, refusing an empty selection.
/// @throws std::invalid_argument naming the selector's `role` ("fixed", "pressure", ...) and label.
std::vector<int> select_required(const std::vector<Vec3>& points,
                                 const std::vector<std::array<int, 3>>& triangles, const Selector& selector,
                                 const char* role);

}  // namespace orthocast::fem
