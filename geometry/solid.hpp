// Stage 6: the cast solid (paper, "Cast solid model", eq. 3): offset the surface outward in small steps
// and stitch the rims of the inner and outer shells into a closed solid.
#pragma once

#include "geometry/mesh.hpp"
#include "geometry/mesh_checks.hpp"

namespace orthocast::geometry {

struct SolidParams {
  double thickness_mm = 2.0;  ///< total wall thickness t of eq. (3), mm
  double step_mm = 1.0;       ///< offset per step, mm; the paper suggests 1 mm steps to avoid folding
  int smoothing_iterations =
      3;  ///< passes of neighbour averaging of each step's offset directions (before untangling)
};

/// Holes whose walls build_solid splits after the offset so that each rim has at least `segments` corners on
/// its circle (radius about the axis; the outer rim follows the offset): the printable cast's round holes.
struct RoundRims {
  std::vector<Vec3> centres, axes;  ///< per hole: a point on its axis (on the skin) and the axis
  std::vector<double> radii_mm;     ///< per hole: its radius about the axis
  /// Per boundary loop of the surface (boundary_loops' order): the hole it is the rim of, or -1
  /// (geometry::hole_of_boundary_loops): the walls to split are found by what made them, not by position.
  std::vector<int> hole_of_loop;
  int segments = 0;  ///< 0: no splitting
};

/// Which part of the solid a triangle belongs to.
enum class SolidFace : int { inner = 0, outer = 1, wall = 2 };

struct CastSolid {
  SurfaceMesh mesh;  ///< closed, outward-oriented solid: inner shell (reversed), outer shell, walls
  std::vector<SolidFace> face_kind;  ///< per triangle of `mesh`
  std::vector<int> wall_loop;        ///< per triangle: the surface boundary loop a wall face closes, else -1
  std::vector<bool> loop_is_rim;     ///< per boundary loop: lies on one of the flat rim planes
  SolidReport report;
  int steps = 0;  ///< offset steps taken
  /// Triangle pairs of the stitched shells that passed through each other (a crease sharper than the wall
  /// is thick) and were resolved by the union of what they enclose, or by a local repair where the union
  /// is not defined; 0 when nothing overlapped.
  std::size_t overlapping_pairs_resolved = 0;
  double thickness_min_mm = 0;  ///< distance from outer-shell vertices to the inner shell
  double thickness_mean_mm = 0;
  double thickness_max_mm = 0;
};

/// Offsets `surface` (outward-oriented open tube: skin side) along its vertex normals, p' = p + t n (eq. 3),
/// in ceil(thickness/step) equal steps with the directions recomputed each step, averaged
/// `smoothing_iterations` times with their neighbours and then untangled locally wherever the step would fold
/// (ARCHITECTURE.md). Boundary vertices on one of `flat_rims` move within that plane, so the end faces are
/// flat annuli, and no vertex crosses a rim plane; other boundary vertices (hole and gap edges) move square
/// to their edge, so hole and gap walls are square to the skin. Every boundary loop is stitched with a wall
/// of quads (each loop pair a -> b, b' -> a'), which makes holes through-holes and closes the ends. Where
/// the stitched shells still pass through each other (a crease sharper than the wall is thick), the solid
/// is replaced by the union of what they enclose, or locally repaired where that union is not defined
/// (ARCHITECTURE.md); `overlapping_pairs_resolved` says so.
/// @param flat_rims planes of the flat end rims; empty = the best-fit planes of the two longest loops.
/// @param round_rims holes whose walls are split onto their circles before the checks.
/// @pre surface is an oriented 2-manifold with boundary, normals pointing out of the limb.
/// @throws std::invalid_argument for thickness <= 0 or step <= 0; the returned report says whether the
///         solid is closed and free of self-intersections (the caller decides whether that is fatal).
CastSolid build_solid(const SurfaceMesh& surface, const SolidParams& params,
                      const std::vector<Plane>& flat_rims = {}, const RoundRims& round_rims = {});

/// The outer shell build_solid would make at thickness `distance_mm` (the same stepwise, fold-free offset of
/// eq. 3, rim vertices in their rim planes), without the solid: the skin moved outward, e.g. by the clearance
/// a cast leaves for padding and swelling.
/// @throws std::invalid_argument for distance_mm <= 0 or step <= 0.
SurfaceMesh offset_surface(const SurfaceMesh& surface, double distance_mm, const SolidParams& params,
                           const std::vector<Plane>& flat_rims = {});

/// The volume (mm³) of the solid build_solid would make, without measuring or checking it (a reference
/// volume: the cast without its pattern, to report what the holes remove).
double solid_volume(const SurfaceMesh& surface, const SolidParams& params,
                    const std::vector<Plane>& flat_rims = {});

}  // namespace orthocast::geometry
