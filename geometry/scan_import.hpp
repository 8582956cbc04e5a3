// Stage 0: turn a scan file into the part of the limb the cast is made on: validated, repaired, smoothed,
// consistently oriented, in millimetres. Only the region between the clip planes is checked and repaired,
// so defects elsewhere in the scan (a pinched far end, stray islands, the scanner's table) never stop a
// design.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "geometry/mesh.hpp"
#include "geometry/mesh_io.hpp"

namespace orthocast::geometry {

/// The slab between two planes (normals into the slab) and a margin beyond them: the part of the scan that
/// the clip stages can reach. The margin keeps repairs (hole filling, smoothing) next to the planes
/// supported by the surface on both sides.
struct ScanRegion {
  Plane first;
  Plane second;
  double margin_mm = 10.0;
};

struct ScanRepairParams {
  double max_hole_mm =
      25.0;  ///< holes up to this size (the diagonal of the hole rim's bounding box) are filled
  double island_area_fraction = 0.05;  ///< pieces smaller than this fraction of the largest piece are dropped
  double needle_ratio = 20.0;          ///< a triangle whose longest / shortest edge exceeds this is a needle
  double cap_angle_deg = 175.0;        ///< a triangle with an angle above this is a cap
};

/// Taubin's lambda|mu smoother (Taubin 1995): a low-pass filter of the surface that removes noise and facet
/// creases (wavelengths below ~13 edges) without shrinking the limb, unlike plain Laplacian smoothing.
struct ScanSmoothingParams {
  int steps = 10;  ///< lambda|mu pairs (a refined coarse region: times (its edge / refine_edge)², at most
                   ///< 10x); 0: off
  double refine_edge_mm = 3.0;  ///< a region whose mean edge is longer is first remeshed to this length, so
                                ///< that its flat facets get vertices the smoother can move
};

struct ImportParams {
  double unit_scale_to_mm = 1.0;     ///< multiplies file coordinates into mm (1 for "mm", 25.4 for "in", ...)
  std::optional<ScanRegion> region;  ///< in mm; none: the whole scan is the region
  ScanRepairParams repair;
  ScanSmoothingParams smoothing;
  /// false: only the repairs that keep every point where it is (duplicate points merged, orientation): a
  /// solid to be analysed as it is.
  bool repair_geometry = true;
  double min_extent_mm = 20.0;  ///< a limb spans 100-2000 mm; smaller is a unit mistake
  double max_extent_mm = 5000.0;
};

/// What the repair changed in the region, with counts: design.json lists it.
struct ScanRepairs {
  std::size_t points_merged = 0;                 ///< duplicate points (same coordinates) merged into one
  std::size_t triangles_dropped_degenerate = 0;  ///< triangles repeating a vertex, duplicates, zero area
  std::size_t vertices_split_non_manifold =
      0;                              ///< copies made to separate pinched vertices and non-manifold edges
  std::size_t triangles_flipped = 0;  ///< triangles reversed to one consistent orientation
  std::size_t needles_and_caps_removed = 0;  ///< almost degenerate triangles collapsed or flipped away
  int islands_removed = 0;                   ///< small separate pieces dropped
  std::size_t island_triangles_removed = 0;
  int holes_filled = 0;  ///< holes closed and faired (at most max_hole_mm)
  double largest_hole_filled_mm = 0;
  int holes_left_open = 0;  ///< larger openings inside the region (the scan's own ends; the clip decides)
  bool orientation_flipped_outward =
      false;  ///< the whole region was reversed so normals point out of the limb
  std::size_t total() const {
    return points_merged + triangles_dropped_degenerate + vertices_split_non_manifold + triangles_flipped +
           needles_and_caps_removed + island_triangles_removed + std::size_t(holes_filled);
  }
};

struct SmoothingStats {
  int steps = 0;                  ///< lambda|mu pairs applied
  double refined_to_edge_mm = 0;  ///< 0: the scan was smoothed at its own resolution
  double moved_max_mm = 0;        ///< distance of the smoothed skin from the repaired scan surface
  double moved_mean_mm = 0;
};

struct ImportStats {
  std::string format;
  std::size_t file_polygons = 0;
  std::size_t file_triangles = 0;    ///< after fanning polygons, in the whole file
  std::size_t region_triangles = 0;  ///< of the file's triangles, those in the region (before repair)
  std::size_t triangles = 0;         ///< of the imported region
  std::size_t vertices = 0;
  int components_found = 0;  ///< separate pieces in the region before islands were dropped
  ScanRepairs repairs;
  SmoothingStats smoothing;
  int boundary_loops = 0;
  double mean_edge_mm = 0;  ///< of the region before refinement and smoothing
  BoundingBox bbox;         ///< of the whole file, mm
};

struct ImportedScan {
  SurfaceMesh mesh;  ///< the region: outward-oriented, manifold, repaired and smoothed
  ImportStats stats;
};

/// Validates a polygon soup as a limb scan, keeps the region, repairs and smooths it, and returns an
/// outward-oriented manifold triangle mesh in mm. Polygons with more than three corners are fan-triangulated.
/// Repairs (CGAL Polygon Mesh Processing): duplicate points merged, degenerate and duplicate triangles
/// dropped, pinched vertices and non-manifold edges split, orientation made consistent, needles and caps
/// removed, islands dropped, holes up to max_hole_mm filled and faired (Liepa).
/// @throws std::invalid_argument (one line: the problem and the fix) for NaN/inf coordinates, no triangles,
///         nothing in the region, or an extent outside [min_extent_mm, max_extent_mm] (wrong units).
ImportedScan import_scan(const PolygonSoup& soup, const ImportParams& params);

/// read_polygon_soup + import_scan.
ImportedScan import_scan(const std::filesystem::path& path, const ImportParams& params);

/// Taubin lambda|mu smoothing of `mesh` in place (boundary vertices fixed), `steps` pairs, lambda 0.5,
/// mu -0.53 (pass band 0.1: the limb's shape is kept, noise and creases shorter than ~13 edges are removed).
void taubin_smooth(SurfaceMesh& mesh, int steps);

}  // namespace orthocast::geometry
