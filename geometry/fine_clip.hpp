// Stage 3: the fine clip (paper, "Computing geometric reference" ii-iii): re-clip the unclipped scan with
// two planes perpendicular to the centerline at its ends, so that the cast's ends are square to the limb.
#pragma once

#include "geometry/centerline.hpp"
#include "geometry/clip.hpp"
#include "geometry/mesh.hpp"

namespace orthocast::geometry {

struct FineClipParams {
  int tangent_points = 5;  ///< centerline tangents averaged for each end plane's normal (paper: 5)
};

struct FineClip {
  TubeClip tube;                  ///< the fine cast surface, its two rims on `ends`
  EndPlanes ends;                 ///< the two fine-clip planes, normals into the tube
  Centerline centerline;          ///< the centerline trimmed to the fine ends
  double trimmed_mm[2] = {0, 0};  ///< centerline length removed at the first / second end
};

/// Places each end plane at the centerline point nearest its end whose perpendicular plane (normal: mean
/// of the `tangent_points` tangents from that point inward) lies wholly inside the raw-clipped region:
/// every vertex of the raw rim at that end is on the plane's removed side. At the very centerline end,
/// as the paper places it, the plane of an oblique raw cut would leave the scanned region on one side
/// and the fine rim would follow the raw cut (or the scan's own edge) there instead of the plane.
/// Then clips the unclipped `scan` with the two planes, keeping the piece nearest the centerline's middle.
/// @param raw the raw clip whose two longest boundary loops are the raw rims.
/// @throws std::invalid_argument if no perpendicular plane fits inside the raw region (a raw cut so
///         oblique that the tube is shorter than its own diameter), or if the fine tube has an opening
///         besides its two rims (named with its size and centre).
FineClip fine_clip(const SurfaceMesh& scan, const TubeClip& raw, const Centerline& centerline,
                   const FineClipParams& params);

}  // namespace orthocast::geometry
