// The cast surface pattern (paper, "Cast surface pattern", eq. 2, Figs. 3-5): ventilation holes on slice
// loops, placed around a blank strip that a user marker defines, and the opening gap along that strip.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "geometry/centerline.hpp"
#include "geometry/mesh.hpp"
#include "geometry/remesh.hpp"

namespace orthocast::geometry {

struct VentilationParams {
  bool enabled = true;
  double hole_diameter_mm = 3.0;  ///< paper: 2-3 mm for upper or lower limbs
  int holes_per_row = 10;         ///< m of eq. (2)
  double row_spacing_mm = 8.0;    ///< distance between the cutting planes along the centerline
  double blank_angle_deg = 25.0;  ///< θ of eq. (2): half-width of the blank strip around the marker
  double min_ligament_mm = 1.5;   ///< least material between a hole and a rim, the gap or another hole
  /// A hole whose rim would span fewer than `min_rim_edges` of the surface's edges (a triangle or a square,
  /// whose walls cross when offset) gets a finer surface round it before the cut: about `rim_segments` edges
  /// round its rim, growing outward in graded rings. Holes the surface already resolves are left alone (a
  /// finer rim everywhere would cost the optimizer's coarse model twice its unknowns).
  int min_rim_edges = 4;
  int rim_segments = 8;
  /// The printable cast's hole walls are split after the offset so that each hole's rim has at least this
  /// many corners, on its circle (the fea model keeps the surface's: the FE mesh rounds its holes itself).
  int cast_rim_segments = 32;
};

struct GapParams {
  bool enabled = true;
  double width_mm = 2.0;  ///< diameter of the swept tube (paper: about 2 mm)
};

struct PatternParams {
  Vec3 marker = Vec3::Zero();               ///< user-specified point: the blank strip's centre line
  std::array<double, 2> margin_mm{15, 15};  ///< centerline length without holes at the first / second end
  /// Band next to each rim (the flare's) that no hole may reach into: its funnel is curved the other way,
  /// and a hole's wall there converges with the crease.
  double rim_band_mm = 0;
  /// Edge length of the short remesh that evens out the slivers the cut leaves (hole and gap edges stay on
  /// their cut curves, so the offset does not fold there); 0 = the surface's mean edge length.
  double remesh_edge_mm = 0;
  VentilationParams ventilation;
  GapParams gap;
};

/// One cutting plane and what it gives (Fig. 3).
struct HoleRow {
  double arc_mm = 0;                    ///< position of C_ai along the centerline from its first point
  Plane plane;                          ///< through C_ai, normal = mean centerline tangent
  std::vector<Vec3> loop;               ///< the polyline loop the plane cuts from the surface
  Vec3 alpha = Vec3::Zero();            ///< alpha point: where the reference direction meets the loop
  std::vector<Vec3> hole_centres;       ///< one per vector line of the bundle (before ligament checks)
  std::vector<double> hole_angles_deg;  ///< angle of each vector line from the reference direction
};

struct HoleLayout {
  Vec3 axis = Vec3::UnitZ();        ///< mean centerline tangent: the cutting planes' normal
  Vec3 marker_foot = Vec3::Zero();  ///< C_u: the centerline point nearest the marker
  double effective_length_mm = 0;   ///< centerline length minus the two margins
  double beta_deg = 0;              ///< eq. (2): (360 - 2θ) / (m - 1)
  std::vector<HoleRow> rows;
};

/// Places the rows and hole centres (eq. 2) on the flared surface.
/// @throws std::invalid_argument for m < 2, θ outside [0, 180), a marker more than 10 mm off the surface,
///         margins that leave no effective length, or a diameter that leaves no ligament between
///         neighbouring holes of a row or between rows.
HoleLayout plan_ventilation(const SurfaceMesh& surface, const Centerline& centerline,
                            const PatternParams& params);

struct GapPath {
  std::vector<Vec3> control_points;  ///< alpha points, densified, plus the two end points on the rims
  std::vector<Vec3> path;            ///< smoothed, on the surface, rim to rim, mm
  double length_mm = 0;
};

/// The opening gap's centre curve: Dijkstra geodesics on the mesh graph between consecutive control
/// points, smoothed (Laplacian, projected back onto the surface) and resampled at 0.5 mm.
/// The two end control points lie on the rims in the reference direction (the marker's side) from each
/// rim's centre, so that the gap leaves each rim square to it rather than at the slant towards the rim
/// point nearest the last alpha point (a slanted exit leaves an acute sliver of wall at the rim).
/// @param alpha_points the rows' alpha points in order along the centerline (at least one).
/// @param reference unit direction from the centerline towards the marker.
GapPath plan_gap(const SurfaceMesh& surface, const std::vector<Vec3>& alpha_points,
                 const Centerline& centerline, const Vec3& reference);

struct Hole {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  ///< outward surface normal at the centre: the hole's axis
  int row = 0;
  double radius_mm = 0;  ///< its ball's radius (the sphere boolean's, Fig. 4): the hole's radius on the skin
  int feature = -1;      ///< its PatternFeature's id (SurfacePattern::features): what its rings and rows carry
};

class CutFeature;  // geometry/cut_feature.hpp

/// One feature the pattern cuts, with the id the stages after the cut name it by (a loop, a ring, an output row).
struct PatternFeature {
  enum class Kind { gap, hole };
  Kind kind = Kind::hole;
  int id = 0;    ///< its index in SurfacePattern::features
  int hole = -1;  ///< Kind::hole: its index in SurfacePattern::holes
  std::shared_ptr<const CutFeature> shape;  ///< what it removes: a signed distance (cut_feature.hpp)
};

struct SurfacePattern {
  HoleLayout layout;
  GapPath gap;
  /// Everything the pattern cuts, in one list (the gap first when there is one, then the holes in order): both
  /// cuts take their features from here, and the topology follows from it (pattern_genus).
  std::vector<PatternFeature> features;
  std::vector<Hole> holes;         ///< kept holes
  int holes_dropped = 0;           ///< too close to a rim, the gap or another hole (min_ligament_mm)
  SurfaceMesh with_holes;          ///< the surface with the holes cut (the FEA model, gap bonded)
  SurfaceMesh with_holes_and_gap;  ///< ... and the gap cut (the printable cast)
  /// Where the surface was refined for round hole rims (no levels: nowhere); the remesh after the cut keeps
  /// these edge lengths there.
  LocalEdgeLength hole_rims;
  /// The surface the cuts are made in when hole_rims has levels (the input refined there); else empty and
  /// the cuts are made in the input itself.
  SurfaceMesh refined;
};

/// The hole each loop is the rim of, by what made it: the hole on whose ball's sphere (the cut's zero set,
/// Fig. 4) the loop's points lie nearest, on average within half its radius - the cut puts its crossings there;
/// the remesh after it keeps rim vertices on their cut curves but can collapse a short rim edge to a point up to
/// a third of the radius inside; the rims' rounding moves them by the skin's sag only. -1 for a loop on no
/// hole's sphere (an end rim, the gap).
std::vector<int> hole_of_loops(const std::vector<std::vector<Vec3>>& loops, const std::vector<Hole>& holes);

/// hole_of_loops for the boundary loops of `mesh`, in boundary_loops' order (CastSolid::wall_loop's indices).
std::vector<int> hole_of_boundary_loops(const SurfaceMesh& mesh, const std::vector<Hole>& holes);

/// Which of the pattern's two cut surfaces.
enum class PatternCut { holes, holes_and_gap };

/// Whether a feature is cut into `which` surface (the fea model's bonds the gap).
bool cuts(const PatternFeature& feature, PatternCut which);

/// The genus of a solid made from the tube with `which` of the pattern's cuts: the tube's own handle, one more
/// for each opening inside the wall (a hole), one less where the gap opens it from rim to rim.
int pattern_genus(const SurfacePattern& pattern, PatternCut which);

/// The pattern without its cut surfaces: plans holes and gap, drops holes that violate the ligament, and
/// refines the surface round the holes (see VentilationParams::min_rim_edges). with_holes and
/// with_holes_and_gap stay empty (cut_surface_pattern makes them).
/// @param ends the two end planes (rims), for the rim ligament check.
SurfacePattern plan_surface_pattern(const SurfaceMesh& surface, const Centerline& centerline,
                                    const std::array<Plane, 2>& ends, const PatternParams& params);

/// One of a planned pattern's cut surfaces: the holes (and the gap, when enabled) cut from the surface
/// (level-set booleans), evened out by a short remesh, the hole rims put back on their circles. The two cuts
/// are independent and may run at once.
SurfaceMesh cut_surface_pattern(const SurfaceMesh& surface, const SurfacePattern& plan,
                                const PatternParams& params, PatternCut which);

/// plan_surface_pattern and both cuts (made at once).
SurfacePattern make_surface_pattern(const SurfaceMesh& surface, const Centerline& centerline,
                                    const std::array<Plane, 2>& ends, const PatternParams& params);

}  // namespace orthocast::geometry
