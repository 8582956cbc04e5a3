// Pictures of a result's von Mises field, rendered headless by f3d (under xvfb-run) from fea.vtu, for a
// person to read: a light background, a perceptually uniform colour map (viridis) whose labelled MPa scale
// tops out at the smaller of the peak and the allowable (a yellow region is at or past the allowable), two
// views of the whole part and a close-up of the hot spot with the mesh's edges.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "fem/tet_mesh.hpp"
#include "optimize/pipeline/design.hpp"

namespace orthocast::optimize {

/// What to colour and where to look closer.
struct StressView {
  std::string field = "von_mises_mpa";     ///< fea.vtu's point field (e.g. one case's "<name>.von_mises_mpa")
  fem::Vec3 hot_spot = fem::Vec3::Zero();  ///< the close-up's focus: the stress the safety factor divides
  double scale_top_mpa = 0;                ///< the colour scale's top, MPa (> 0)
};

/// One picture and the text that says what it shows (its alt text).
struct StressPicture {
  std::string file, alt;
};

/// A cast seen from the gap's side and the opposite one, across the centerline, the axis up, and the hot spot
/// close up: dir/fea.vtu into dir/stress_side_a.png, stress_side_b.png and stress_close_up.png. Returns the
/// pictures made; empty when f3d or xvfb-run is not installed or fails.
std::vector<StressPicture> render_design_stress(const std::filesystem::path& dir, const DesignResult& design,
                                                const StressView& view);

/// Any solid: its long principal axis up, looking at the hot spot (first view) and from the opposite side,
/// then the hot spot close up.
std::vector<StressPicture> render_solid_stress(const std::filesystem::path& dir, const fem::TetMesh& mesh,
                                               const StressView& view);

}  // namespace orthocast::optimize
