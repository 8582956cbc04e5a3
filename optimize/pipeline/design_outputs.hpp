// What `orthocast design` writes: cast.stl, cast_print.stl, fea_model.stl, loads.json, design.json and,
// on request, every stage's mesh.
#pragma once

#include <filesystem>
#include <string>

#include "optimize/pipeline/design.hpp"

namespace orthocast::optimize {

/// design.json's content: the config as applied, input statistics, every stage's facts, the solids'
/// checks, holes, gap, load case and timings.
std::string design_report_json(const std::filesystem::path& scan, const DesignConfig& config,
                               const DesignResult& result);

/// loads.json's content: the paper's load case on fea_model.stl in `orthocast analyze` format.
std::string paper_loads_json(const DesignConfig& config, const DesignResult& result);

/// The paper's load case of a design as `orthocast analyze` takes it (paper_analysis_spec on its holes).
fem::AnalysisSpec design_analysis_spec(const DesignConfig& config, const DesignResult& result);

/// Slices the design's print pose with PrusaSlicer (`slicer`: find_prusa_slicer) at 0.2 mm layers and 100 %
/// infill, the filament's density the material's, into result.slice.
/// @throws std::runtime_error when the slicer refuses the part.
void slice_design(DesignResult& result, const DesignConfig& config, const std::filesystem::path& slicer);

/// The analysed model to write as fea_model.stl and loads.json instead of the design's own (optimize's best/:
/// the model that was checked, at the check's sizes, and its load case with the checks' refined balls).
struct AnalysedModel {
  const geometry::SurfaceMesh& mesh;
  std::string loads_json;
};

/// Writes cast.stl, cast_print.stl (the cast standing on a rim, design.json "print"), fea_model.stl,
/// loads.json and design.json (and with keep_stages every stage mesh, centerline.vtk and the pattern's points
/// and loops) into `outdir`, creating it; each file is written atomically. Calls require_valid_solid first,
/// so an invalid design writes nothing. `analysed`: fea_model.stl and loads.json from it instead.
void write_design_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                          const DesignConfig& config, const DesignResult& result, bool keep_stages,
                          const AnalysedModel* analysed = nullptr);

}  // namespace orthocast::optimize
