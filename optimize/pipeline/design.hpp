// The design pipeline (paper, "Methods"): scan -> raw clip -> centerline -> fine clip -> flare -> remesh
// -> surface pattern -> solids -> the paper's load case. Each stage is a geometry/ function; this file
// runs them in order and times them.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/centerline.hpp"
#include "geometry/clip.hpp"
#include "geometry/fine_clip.hpp"
#include "geometry/scan_import.hpp"
#include "geometry/solid.hpp"
#include "geometry/surface_pattern.hpp"
#include "optimize/config/config.hpp"
#include "optimize/load_case/paper_load_case.hpp"
#include "optimize/pipeline/slicer.hpp"

namespace orthocast::optimize {

/// Receives stage names as they start and the completed fraction of long stages.
struct DesignObserver {
  std::function<void(std::string_view stage, int index, int count)> on_stage;
  std::function<void(double fraction)> on_progress;
};

struct StageTiming {
  std::string stage;
  double seconds = 0;
  bool concurrent_part = false;  ///< a part of the stage before it, run at once with its other parts
};

struct DesignResult {
  geometry::ImportStats input;
  geometry::TubeClip raw_clip;
  geometry::Centerline centerline;  ///< on the raw clip, end to end
  geometry::FineClip fine_clip;     ///< fine surface, end planes and the centerline trimmed to them
  geometry::SurfaceMesh flared;
  geometry::SurfaceMesh
      remeshed;  ///< the evenly meshed skin, offset outward by clearance_mm: the cast's inner surface
  std::optional<geometry::SurfacePattern> pattern;  ///< holes and gap (absent without a marker)
  geometry::CastSolid fea_model;  ///< the closed structure the paper analyses: holes cut, gap bonded
  geometry::CastSolid solid;      ///< the printable cast: holes and gap cut
  double mass_g = 0;              ///< cast volume x material density
  double solid_mass_g = 0;        ///< mass of the same cast without holes or gap (for the removed volume)
  double unpatterned_volume_mm3 = 0;
  PaperLoadCase load;  ///< the first case on the holes (else config.load's) on fea_model: rings, hole walls
  std::vector<DesignLoadCase> cases;  ///< every load case (design_load_cases) on fea_model (loads.json)
  RimLoads rims;                      ///< the rims' walls and the frame the rim cases use
  geometry::PrintPose print;          ///< the cast standing on a rim for the printer (cast_print.stl)
  std::optional<SliceReport> slice;   ///< PrusaSlicer's figures for cast_print.stl (design --slice)
  std::vector<StageTiming> timings;
  double total_seconds = 0;
};

/// Runs every stage on a scan file. The result's solid may still be invalid (see require_valid_solid).
/// @throws std::invalid_argument for bad input (file, config, geometry that the config does not fit).
DesignResult run_design(const std::filesystem::path& scan, const DesignConfig& config,
                        const DesignObserver& observer = {});

/// The config values prepare_design reads, as one string: two configs with the same key prepare the same
/// design from the same scan (the key of a cache of prepared designs).
std::string prepared_stage_key(const DesignConfig& config);

/// The stages that do not depend on the surface pattern, thickness or load (raw clip ... remesh): what an
/// optimizer computes once. complete_design adds the pattern, the solids and the load case.
DesignResult prepare_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                            const DesignObserver& observer = {});
DesignResult complete_design(DesignResult prepared, const DesignConfig& config,
                             const DesignObserver& observer = {});

/// The surface pattern stage alone on a prepared design (what an optimizer's search varies first).
/// @throws std::invalid_argument without a marker.
geometry::SurfacePattern design_pattern(const DesignResult& prepared, const DesignConfig& config);

/// Runs the stages after import on an already imported scan (mm). `timings` starts empty.
DesignResult run_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                        const DesignObserver& observer = {});

/// @throws std::runtime_error unless the cast solid and the fea model are closed, outward, self-intersection-
/// free 2-manifolds of one piece with the pattern's topology (genus: one per hole, plus the tube's own where
/// no opening gap cuts it), the message naming the config keys to change.
void require_valid_solid(const DesignResult& result);

}  // namespace orthocast::optimize
