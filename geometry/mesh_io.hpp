// Reading and writing meshes and auxiliary geometry. Every writer is atomic: it writes a temporary
// file beside the target and renames it into place, so a failed run never leaves a partial file.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

/// A mesh file as read, before any validation: positions (file units) and polygons (vertex indices).
struct PolygonSoup {
  std::string format;  ///< "stl-binary", "stl-ascii", "obj", "ply", "off"
  std::vector<Vec3> points;
  std::vector<std::vector<int>> polygons;
};

/// Reads STL (binary or ASCII), OBJ, PLY or OFF; duplicate STL corner points are merged.
/// @throws std::invalid_argument with a one-line message naming the problem and the fix
///         (missing, empty, truncated or unparsable file; unknown extension).
PolygonSoup read_polygon_soup(const std::filesystem::path& path);

/// Writes `write(stream)` to `path` through a temporary file and a rename.
/// @throws std::runtime_error if the file cannot be written.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                       bool binary = false);

/// Binary STL (lengths in mm; the 80-byte header says so).
void write_stl(const std::filesystem::path& path, const SurfaceMesh& mesh);

/// A polyline with one scalar per point as a legacy VTK PolyData file that ParaView opens.
void write_polyline_vtk(const std::filesystem::path& path, const std::vector<Vec3>& points,
                        const std::string& scalar_name, const std::vector<double>& scalars);

/// Several polylines (closed ones repeat their first point) in one legacy VTK PolyData file.
void write_polylines_vtk(const std::filesystem::path& path, const std::vector<std::vector<Vec3>>& lines);

/// A point cloud (one VTK vertex per point) in a legacy VTK PolyData file.
void write_points_vtk(const std::filesystem::path& path, const std::vector<Vec3>& points);

}  // namespace orthocast::geometry
