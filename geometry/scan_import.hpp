// Stage 0: turn a scan file into a validated, consistently oriented triangle mesh in millimetres.
#pragma once

#include <filesystem>
#include <string>

#include "geometry/mesh.hpp"
#include "geometry/mesh_io.hpp"

namespace orthocast::geometry {

struct ImportParams {
  double unit_scale_to_mm = 1.0;  ///< multiplies file coordinates into mm (1 for "mm", 25.4 for "in", ...)
  bool keep_largest_component = false;  ///< otherwise a multi-component scan is an error
  double min_extent_mm = 20.0;          ///< a limb spans 100-2000 mm; smaller is a unit mistake
  double max_extent_mm = 5000.0;
};

struct ImportStats {
  std::string format;
  std::size_t file_polygons = 0;
  std::size_t triangles = 0;
  std::size_t vertices = 0;
  int components_found = 0;
  std::size_t triangles_dropped_degenerate = 0;  ///< triangles that repeat a vertex index
  std::size_t triangles_dropped_components = 0;  ///< triangles of smaller components (keep_largest_component)
  bool orientation_repaired = false;             ///< triangles were flipped to a consistent orientation
  bool orientation_flipped_outward = false;  ///< the whole mesh was reversed so normals point out of the limb
  int boundary_loops = 0;
  double mean_edge_mm = 0;
  BoundingBox bbox;
};

struct ImportedScan {
  SurfaceMesh mesh;
  ImportStats stats;
};

/// Validates a polygon soup as a limb scan and returns an outward-oriented manifold triangle mesh in mm.
/// Polygons with more than three corners are fan-triangulated; triangles repeating a vertex are dropped.
/// @throws std::invalid_argument (one line: the problem and the fix) for NaN/inf coordinates, no triangles,
///         non-manifold edges, several components (unless keep_largest_component), a non-orientable
///         surface, or an extent outside [min_extent_mm, max_extent_mm] (wrong units).
ImportedScan import_scan(const PolygonSoup& soup, const ImportParams& params);

/// read_polygon_soup + import_scan.
ImportedScan import_scan(const std::filesystem::path& path, const ImportParams& params);

}  // namespace orthocast::geometry
