// Output files of `orthocast optimize` (optimum.json, history.csv/svg, best/) and the stress/safety
// report (report.md and a self-contained report.html) an engineer hands on, for `optimize` and `analyze`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "optimize/config/config.hpp"
#include "optimize/pipeline/slicer.hpp"
#include "optimize/pipeline/solid_analysis.hpp"
#include "optimize/search/optimizer.hpp"

namespace orthocast::optimize {

/// optimum.json's content.
std::string optimum_json(const DesignConfig& config, const OptimizationResult& result);
/// history.csv's content: one row per coarse evaluation, a column per variable of the config's DesignSpace.
std::string history_csv(const DesignConfig& config, const OptimizationResult& result);
/// An SVG plot of mass and safety factor over the evaluations.
std::string history_svg(const OptimizationResult& result, double min_safety_factor);

/// Writes optimum.json, history.csv, history.svg, best/ (cast.stl, fea_model.stl, loads.json, design.json,
/// fea.json, fea.vtu, stress pictures when f3d and xvfb-run are installed) and report.md / report.html.
void write_optimization_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                                const DesignConfig& config, const OptimizationResult& result);

/// report.md / report.html for a single `orthocast analyze` run (stress pictures when f3d is installed); with
/// `print` (design --analyze --slice) also a section on printing the cast.
void write_analysis_report(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                           const fem::AnalysisSpec& spec, const SolidAnalysis& analysis,
                           const std::optional<SliceReport>& print = std::nullopt);

}  // namespace orthocast::optimize
