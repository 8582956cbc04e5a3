// The cast posed for the printer: standing on one of its flat end rims, the rim on the bed (z = 0), the
// cast above it. A cast in the scan's pose touches the bed at a point, which a slicer refuses.
#pragma once

#include <array>

#include "geometry/centerline.hpp"
#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct PrintPoseParams {
  /// A downward-facing surface steeper than this from the vertical needs support (FDM: ~45 degrees).
  double overhang_deg = 45.0;
  int rim = -1;  ///< the rim to stand on: 0 = first, 1 = second, -1 = the one that needs less support
};

struct PrintPose {
  SurfaceMesh mesh;  ///< the cast in the print pose
  int rim = 0;       ///< the rim it stands on (0: the first end plane, 1: the second)
  /// Row-major 4x4 rigid transform from the scan's frame to the print frame (x_print = R x + t).
  std::array<double, 16> transform{};
  /// Downward-facing area steeper than the overhang limit, above the bed, standing on each rim (mm²).
  std::array<double, 2> support_area_mm2{0, 0};
  double height_mm = 0;        ///< the cast's height above the bed
  double bed_contact_mm2 = 0;  ///< area of the triangles lying on the bed (the rim's annulus)
};

/// Stands the closed `cast` on the rim of `ends` (normals into the cast) that needs less support (or on
/// params.rim): rotates that rim's inward normal onto +z, puts the rim plane on z = 0 and the rim's centre
/// on the z axis. Support is the area of the triangles facing down more steeply than the overhang limit,
/// except those on the bed.
/// @throws std::invalid_argument for an overhang outside (0, 90) degrees or a rim other than -1, 0, 1.
PrintPose pose_for_printing(const SurfaceMesh& cast, const EndPlanes& ends, const PrintPoseParams& params);

}  // namespace orthocast::geometry
