// `orthocast analyze`: a closed solid file and a load case in, the analysis and its result files out.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "fem/analysis.hpp"

namespace orthocast::optimize {

struct SolidAnalysis {
  fem::AnalysisResult fea;
  std::optional<fem::HotSpotCheck> hot_spot;  ///< the safety factor's error bar (spec.hot_spot_check)
  std::string hot_spot_skipped;  ///< why the check was not run although asked for (its mesh cannot fit)
  std::size_t surface_triangles = 0;
  double solid_volume_mm3 = 0;
};

/// Reads a closed solid (STL/OBJ/PLY/OFF), checks it (closed, manifold, no self-intersections) and analyzes
/// it; with spec.hot_spot_check also at the mesh halved at the hot spot, for the safety factor's error.
/// @throws std::invalid_argument for a bad file, an open or self-intersecting solid, or a bad load case;
///         std::runtime_error if TetGen fails.
SolidAnalysis analyze_solid_file(const std::filesystem::path& solid, const fem::AnalysisSpec& spec);

/// fea.json's content.
std::string fea_report_json(const std::filesystem::path& solid, const fem::AnalysisSpec& spec,
                            const SolidAnalysis& a);

/// Writes fea.json and fea.vtu (and model.inp with export_ccx) atomically into outdir.
void write_analysis_outputs(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                            const fem::AnalysisSpec& spec, const SolidAnalysis& a, bool export_ccx);

}  // namespace orthocast::optimize
