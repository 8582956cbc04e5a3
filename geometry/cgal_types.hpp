// Private to geometry/*.cpp: the CGAL kernel and mesh type, and conversions to and from the plain
// SurfaceMesh. Never include this from a public header (CGAL headers are slow to compile).
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "geometry/mesh.hpp"

namespace orthocast::geometry {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
using CgalMesh = CGAL::Surface_mesh<Point3>;

/// @pre mesh is an oriented 2-manifold (with or without boundary).
/// @throws std::runtime_error if CGAL rejects the connectivity.
CgalMesh to_cgal(const SurfaceMesh& mesh);
/// Compacts indices (removed elements are skipped).
SurfaceMesh from_cgal(const CgalMesh& mesh);

inline Point3 to_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 to_vec(const Point3& p) { return {p.x(), p.y(), p.z()}; }

}  // namespace orthocast::geometry
