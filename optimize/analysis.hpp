// `orthocast analyze`: load-case file, the analysis of a closed solid, and its result files.
#pragma once

#include "fem/analysis.hpp"

#include <filesystem>
#include <string>

namespace orthocast::optimize {

/// Parses a load-case JSON ({material, mesh, fixed, roller, pressure, probes}); unknown keys are rejected.
/// @throws std::invalid_argument naming the key and the problem.
fem::AnalysisSpec parse_analysis_spec(const std::string& json_text);
fem::AnalysisSpec load_analysis_spec(const std::filesystem::path& path);
/// The spec as applied (defaults filled in), as JSON text.
std::string analysis_spec_json(const fem::AnalysisSpec& spec);

struct SolidAnalysis {
  fem::AnalysisResult fea;
  std::size_t surface_triangles = 0;
  double solid_volume_mm3 = 0;
};

/// Reads a closed solid (STL/OBJ/PLY), checks it (closed, manifold, no self-intersections) and analyzes it.
/// @throws std::invalid_argument for a bad file, an open or self-intersecting solid, or a bad load case;
///         std::runtime_error if TetGen fails.
SolidAnalysis analyze_solid_file(const std::filesystem::path& solid, const fem::AnalysisSpec& spec);

/// fea.json's content.
std::string fea_report_json(const std::filesystem::path& solid, const fem::AnalysisSpec& spec, const SolidAnalysis& a);

/// Writes fea.json and fea.vtu (and model.inp with export_ccx) atomically into outdir.
void write_analysis_outputs(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                            const fem::AnalysisSpec& spec, const SolidAnalysis& a, bool export_ccx);

}  // namespace orthocast::optimize
