// TetGen wrapper: a closed triangle surface in, a quality tetrahedral mesh that keeps that surface out.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fem/tet_mesh.hpp"

namespace orthocast::fem {

struct TetgenParams {
  /// Target edge length: the volume bound is that of a regular tet of this edge. With keep_surface (-Y)
  /// TetGen adds no surface points, so the surface triangles' size bounds the tets near the surface: a
  /// surface much coarser than max_edge_mm stays coarse (remesh the surface to refine the mesh).
  double max_edge_mm = 1.5;
  double radius_edge = 1.414;  ///< TetGen -q quality bound (radius-edge ratio)
  /// -Y: no Steiner points on the surface, so the surface triangles are the mesh's boundary faces. Without it
  /// TetGen splits surface triangles in their own plane (the geometry stays exactly the same polyhedron), so
  /// max_edge_mm and point_edge_mm control the FE size at the surface too.
  bool keep_surface = true;
  /// Optional target edge length at each input point (TetGen -m, interpolated in between); empty: none.
  /// Lets the mesh be finer where stresses concentrate (hole edges); needs keep_surface = false to act on
  /// the surface.
  std::vector<double> point_edge_mm;
  int refine_levels = 0;  ///< uniform refinements after TetGen (each: 8x the tets), for convergence studies
};

enum class TetgenStatus { ok, failed, crashed };

struct TetgenResult {
  TetgenStatus status = TetgenStatus::failed;
  std::string message;      ///< why it failed, one line
  std::vector<Vec3> nodes;  ///< the input points first (same indices), then Steiner points
  std::vector<std::array<int, 4>> tets;
  std::vector<std::array<int, 3>> surface;  ///< boundary triangles as TetGen returns them
  std::vector<int> surface_source;          ///< index of the input triangle each boundary triangle lies on
  std::string switches;                     ///< the TetGen command line used
  double seconds = 0;
};

/// A closed surface split in its own planes (the same polyhedron), each triangle knowing its source.
struct SplitSurface {
  std::vector<Vec3> points;  ///< the input points first (same indices), then edge midpoints
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> source;            ///< input triangle each triangle lies in
  std::vector<double> point_edge_mm;  ///< target edge at each point (midpoints: mean of the edge's ends)
};

/// Splits edges at their midpoints until no edge is longer than 1.1 x the smaller target at its ends,
/// splitting each triangle by how many of its edges are split (2, 3 or 4 pieces), so the result stays
/// conforming. Why not leave it to TetGen: its sizing field (-m) refines tets and facets, but does not
/// split the input's segments (here every triangle edge), so the sharp edges of a hole - where the stress
/// peaks - would keep the surface's edge length however small the target.
SplitSurface split_surface_to_size(const std::vector<Vec3>& points,
                                   const std::vector<std::array<int, 3>>& triangles,
                                   const std::vector<double>& point_edge_mm);

/// Tetrahedralizes the closed surface (points, triangles). TetGen runs in a child process: Debian's
/// TetGen keeps its asserts and can abort on a surface with slivers or self-intersections; the child's
/// death is reported as status `crashed`, never taking the caller down.
/// @pre the surface is closed, manifold and free of self-intersections (check it first).
TetgenResult tetrahedralize(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles,
                            const TetgenParams& params);

}  // namespace orthocast::fem
