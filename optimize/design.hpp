// The design pipeline (paper, "Methods"): scan -> raw clip -> centerline -> fine clip -> flare ->
// remesh -> solid. Each stage is a geometry/ function; this file runs them in order and times them.
#pragma once

#include "geometry/centerline.hpp"
#include "geometry/clip.hpp"
#include "geometry/fine_clip.hpp"
#include "geometry/scan_import.hpp"
#include "geometry/solid.hpp"
#include "optimize/config.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace orthocast::optimize {

/// Receives stage names as they start and the completed fraction of long stages.
struct DesignObserver {
  std::function<void(std::string_view stage, int index, int count)> on_stage;
  std::function<void(double fraction)> on_progress;
};

struct StageTiming {
  std::string stage;
  double seconds = 0;
};

struct DesignResult {
  geometry::ImportStats input;
  geometry::TubeClip raw_clip;
  geometry::Centerline centerline;  ///< on the raw clip, end to end
  geometry::FineClip fine_clip;      ///< fine surface, end planes and the centerline trimmed to them
  geometry::SurfaceMesh flared;
  geometry::SurfaceMesh remeshed;
  geometry::CastSolid solid;
  double mass_g = 0;  ///< solid volume x material density
  std::vector<StageTiming> timings;
  double total_seconds = 0;
};

struct DesignOptions {
  bool keep_largest_component = false;  ///< accept a multi-component scan by keeping its largest piece
};

/// Runs every stage on a scan file. The result's solid may still be invalid (see require_valid_solid).
/// @throws std::invalid_argument for bad input (file, config, geometry that the config does not fit).
DesignResult run_design(const std::filesystem::path& scan, const DesignConfig& config, const DesignOptions& options,
                        const DesignObserver& observer = {});

/// Runs the stages after import on an already imported scan (mm). `timings` starts empty.
DesignResult run_design(const geometry::ImportedScan& scan, const DesignConfig& config,
                        const DesignObserver& observer = {});

/// @throws std::runtime_error unless the solid is a closed, outward, self-intersection-free 2-manifold.
void require_valid_solid(const DesignResult& result);

/// Writes cast.stl and design.json (and with keep_stages every stage mesh and centerline.vtk) into
/// `outdir`, creating it; each file is written atomically. Calls require_valid_solid first, so an invalid
/// design writes nothing.
void write_design_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                          const DesignConfig& config, const DesignResult& result, bool keep_stages);

/// design.json's content.
std::string design_report_json(const std::filesystem::path& scan, const DesignConfig& config,
                               const DesignResult& result);

}  // namespace orthocast::optimize
