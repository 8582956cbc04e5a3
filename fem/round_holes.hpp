// Round holes in a faceted solid: the FE mesh's hole walls on the round wall through the facets' corners.
//
// A ventilation hole of the fea model is a prism with a few flat sides (as many as the surface remesh gives
// its rim), its corners not quite on the circle; each corner is a re-entrant edge where the elastic stress
// is singular, so the peak stress at a hole diverges under mesh refinement. The designed hole is a cylinder
// of the hole's radius about its axis (square to the skin). When the surface is split for a finer FE mesh
// (mesh.surface "refine"), the points near a listed hole are mapped radially, about the hole's axis, from
// the faceted wall onto that cylinder, and the shells around the hole follow with a smooth fall-off, so the
// FE model's hole converges to the round hole as the mesh is refined.
#pragma once

#include <array>
#include <optional>
#include <set>
#include <vector>

#include "fem/selectors.hpp"
#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

/// A hole through a shell, around an axis.
struct RoundHole {
  Vec3 centre = Vec3::Zero();  ///< a point on the axis (the hole's centre on the inner skin)
  Vec3 axis = Vec3::UnitZ();   ///< the axis direction (across the shell)
  double radius_mm = 0;        ///< the cylinder's radius
  Selector wall;               ///< the hole's wall triangles: quads from one rim loop to the other
};

/// The radial map of every listed hole. Per hole: the wall's corners split into two rim loops (below and
/// above mid-height along the axis), each a polygon in polar coordinates (angle, radius) about the axis.
/// A point at angle φ and height h moves radially by the gap between the cylinder and the polygon's side
/// at φ (interpolated between the two rims by height; off the wall averaged over an arc twice the
/// distance from it), times a weight falling smoothly from 1 on the wall to 0 at a distance L from it (L:
/// the longest side, less where another hole is near). Along every ray
/// the map is one-to-one while an outward gap stays below L / 1.5 (inward ones always are); a hole without
/// that room, or whose wall is not a ring of three or more corners round its axis on each rim, stays
/// faceted (counted in skipped()).
class HoleRounding {
 public:
  /// @throws std::invalid_argument if a hole's axis is zero, its radius not > 0 or its wall selects nothing
  ///         (naming the hole).
  HoleRounding(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
               const std::vector<RoundHole>& holes);

  /// The point moved onto the round holes (unchanged far from every hole).
  Vec3 operator()(const Vec3& p) const;

  /// Moves the points of a triangulated surface (`triangles` index them) onto the round holes. With
  /// `source` (the input triangle each of `triangles` lies in), the points of a hole's wall triangles go
  /// straight onto its cylinder (radially, at their height) rather than by the interpolated map: the map
  /// blends the two rims' polygons by height, which matches the wall's facets only where both rims have
  /// their corners at the same angles, and a facet edge off that blend would stay a groove of the
  /// polygon's corner angle, a few µm deep, that a fine mesh resolves (a notch under the loaded ring). A
  /// hole whose map would turn a triangle by more than 60° is left faceted, and the others are mapped again.
  void apply(std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
             const std::vector<int>& source = {});

  /// Leaves hole k (in the order given) faceted.
  void leave_faceted(int k);

  /// The largest radial move of a rounded hole's wall from its facets onto its cylinder, mm.
  double max_gap_mm() const { return max_gap_mm_; }
  /// Holes left faceted: no ring of corners round the axis, too close to a neighbour for a one-to-one map
  /// (gap >= L / 1.5), or folding.
  int skipped() const { return skipped_; }
  int rounded() const { return static_cast<int>(holes_.size()) - skipped_; }

 private:
  Vec3 map(const Vec3& p, int* mover) const;  ///< mover: the hole that moved p, or -1

  struct Rim {
    std::vector<double> angle, radius;  ///< corners sorted by angle in [-π, π)
    double height = 0;                  ///< mean height of the corners along the axis
    double chord_radius(double phi) const;
    double longest_side() const;
  };
  /// The rim through corners given as (angle, radius) about the axis, one corner an angle; none when they
  /// do not go round the axis (fewer than three, all on one side, or one on it).
  static std::optional<Rim> rim_through(std::vector<std::pair<double, double>> corners, double height);
  struct Hole {
    Vec3 centre, axis, e1, e2;
    double radius = 0;
    std::array<Rim, 2> rims;  ///< lower and upper along the axis
    double max_radius = 0, falloff_mm = 0;
  };
  std::vector<Hole> holes_;
  std::vector<int> hole_of_wall_triangle_;  ///< per input triangle: the hole whose wall it is, or -1
  double max_gap_mm_ = 0;
  int skipped_ = 0;
};

}  // namespace orthocast::fem
