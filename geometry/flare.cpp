#include "geometry/flare.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace orthocast::geometry {
namespace {

void check(const FlareParams& p) {
  if (!(p.band_mm > 0) || !std::isfinite(p.band_mm))
    throw std::invalid_argument("flare.band_mm must be > 0 (the paper uses 3-5 mm)");
  if (!(p.max_coefficient >= 1.0) || !(p.max_coefficient <= 2.0))
    throw std::invalid_argument(
        "flare.max_coefficient must be in [1, 2] (1 = no flare; the paper uses 1.15)");
}

}  // namespace

double flare_coefficient(double distance_mm, const FlareParams& params) {
  if (distance_mm >= params.band_mm) return 1.0;
  const double d = std::max(distance_mm, 0.0);
  return 1.0 + (params.max_coefficient - 1.0) * (1.0 - d / params.band_mm);
}

SurfaceMesh flare_ends(const SurfaceMesh& tube, const Centerline& centerline, const EndPlanes& ends,
                       const FlareParams& params) {
  check(params);
  if (centerline.points.size() < 2)
    throw std::invalid_argument("flare_ends needs a centerline of two or more points");
  SurfaceMesh out = tube;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(out.vertices.size()); ++i) {
    Vec3& a = out.vertices[i];
    const double d_first = ends.first.signed_distance(a), d_second = ends.second.signed_distance(a);
    const double b = flare_coefficient(std::min(d_first, d_second), params);
    if (b == 1.0) continue;
    // Within a few mm of an end the centerline is straight along the end plane's normal: scaling only
    // the part of A - C across that normal keeps rim vertices exactly on their plane.
    const Vec3& axis = d_first < d_second ? ends.first.normal : ends.second.normal;
    Vec3 radial = a - centerline.closest_point(a);
    radial -= radial.dot(axis) * axis;
    a += (b - 1.0) * radial;  // eq. (1): A' - C = b (A - C)
  }
  return out;
}

}  // namespace orthocast::geometry
