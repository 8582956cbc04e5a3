// Each load case's hot-spot check on a submodel against the same check on the whole model (units: mm, MPa,
// s). Usage:
//   submodel_agreement FEA_MODEL.stl LOADS.json [--whole all|governing|none] [--refined MM]
// Analyses the solid once as LOADS.json says, then per case: the submodel round the case's hot spot
// (optimize::check_cases_on_submodels: the wall's reach and band, the element halved in the ball, or MM
// there) and, for the cases --whole names, the whole solid re-meshed with that same ball (what
// fem::check_hot_spot does for the governing case). Prints one row per case: the coarse safety factor, the
// submodel's and the whole model's with their dofs and times, and the submodel's difference.
#include <fmt/format.h>

#include <cstdio>
#include <string>

#include "geometry/scan_import.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "optimize/pipeline/solid_analysis.hpp"

int main(int argc, char** argv) {
  using namespace orthocast;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s FEA_MODEL.stl LOADS.json [--whole all|governing|none] [--refined MM]\n",
                 argv[0]);
    return 1;
  }
  std::string whole_cases = "governing";
  double refined_mm = 0;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--whole") whole_cases = argv[i + 1];
    if (flag == "--refined") refined_mm = std::stod(argv[i + 1]);
  }
  try {
    geometry::ImportParams params;
    params.min_extent_mm = 1.0;
    params.repair_geometry = false;
    const geometry::ImportedScan solid = geometry::import_scan(argv[1], params);
    const fem::AnalysisSpec spec = optimize::load_analysis_spec(argv[2]);
    const fem::AnalysisResult fea = fem::analyze_surface(solid.mesh.vertices, solid.mesh.triangles, spec);
    const optimize::SubmodelReach reach = optimize::submodel_reach(solid.mesh);
    fmt::print("coarse: {} dofs, {:.1f} s; submodel reach {:.1f} mm past the ball, band {:.1f} mm\n",
               fea.solution().dofs, fea.total_s, reach.reach_mm, reach.band_mm);
    const std::vector<fem::HotSpotCheck> sub =
        optimize::check_cases_on_submodels(solid.mesh, spec, fea, reach, refined_mm);
    fmt::print("\n| case | coarse SF | hot spot (mm) | element there / in the ball (mm) | submodel SF | dofs | s | "
               "whole SF | dofs | s | submodel / whole |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t c = 0; c < fea.cases.size(); ++c) {
      const fem::HotSpotCheck& s = sub[c];
      std::string whole_cells = "| - | - | - | - |";
      const bool wanted = whole_cases == "all" ||
                          (whole_cases == "governing" && static_cast<int>(c) == fea.governing_case);
      if (wanted) {
        fem::AnalysisSpec finer = spec;
        fem::Selector ball;
        ball.kind = fem::Selector::Kind::sphere;
        ball.point = s.at;
        ball.radius_mm = s.radius_mm;
        ball.label = "hot spot";
        finer.local_size.push_back({ball, s.refined_edge_mm});
        const fem::AnalysisResult w = fem::analyze_surface(solid.mesh.vertices, solid.mesh.triangles, finer);
        const double sf = w.cases[c].min_safety_factor;
        whole_cells = fmt::format("| {:.4g} | {} | {:.0f} | {:+.1f} % |", sf, w.solution().dofs, w.total_s,
                                  100 * (s.min_safety_factor / sf - 1));
      }
      fmt::print("| {} | {:.4g} | ({:.1f}, {:.1f}, {:.1f}) | {:.2f} / {:.2f} | {:.4g} | {} | {:.1f} {}\n",
                 fea.cases[c].name, fea.cases[c].min_safety_factor, s.at.x(), s.at.y(), s.at.z(), s.edge_mm,
                 s.refined_edge_mm, s.min_safety_factor, s.dofs, s.seconds, whole_cells);
      if (s.method != "on a submodel round the hot spot") fmt::print("  ({})\n", s.method);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "submodel_agreement: %s\n", e.what());
    return 1;
  }
}
