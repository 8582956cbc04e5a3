#include "optimize/report/report.hpp"

#include <fmt/format.h>

#include <limits>
#include <stdexcept>

#include "geometry/mesh_io.hpp"
#include "optimize/load_case/analysis_spec.hpp"
#include "optimize/load_case/load_case_kind.hpp"
#include "optimize/pipeline/design_outputs.hpp"
#include "optimize/report/design_record.hpp"
#include "optimize/report/markdown_html.hpp"
#include "optimize/report/stress_pictures.hpp"
#include "optimize/search/evaluator.hpp"
#include "optimize/version.hpp"

namespace orthocast::optimize {
namespace {

std::string f(double v, int digits = 2) { return fmt::format("{:.{}f}", v, digits); }
std::string at(const fem::Vec3& x) {
  return "(" + f(x.x(), 1) + ", " + f(x.y(), 1) + ", " + f(x.z(), 1) + ")";
}

// The pictures of an analysis: the governing case's field its safety factor reads (von Mises, or the layer
// criterion's equivalent stress where that governs; fea.vtu has every case's), the close-up at the stress its
// safety factor divides, the scale's top at the smaller of that field's nodal peak and the allowable.
StressView governing_view(const fem::Material& material, const fem::AnalysisResult& r,
                          fem::SafetyBasis basis) {
  StressView view;
  if (r.cases.empty()) return view;
  const fem::CaseResult& c = r.governing();
  // Where the layer criterion governs, its equivalent stress is the field the safety factor reads.
  const bool layers = c.safety_factor_criterion == "layers" && !c.solution.layer_stress_nodal.empty();
  const std::string prefix = r.cases.size() > 1 ? c.name + "." : "";
  view.field = prefix + (layers ? "layer_stress_mpa" : "von_mises_mpa");
  view.hot_spot = fem::safety_basis_peak(c, basis).at;
  const std::vector<double>& nodal = c.solution.layer_stress_nodal;
  const double peak = layers ? *std::max_element(nodal.begin(), nodal.end()) : c.max_von_mises_nodal_mpa;
  view.scale_top_mpa = std::min(peak, material.allowable());
  return view;
}

// The material's line under a result table: its figures, what the safety factors divide and its source.
std::string material_line(const fem::Material& m) {
  std::string line =
      "- material " + m.name + ": E " + f(m.E_mpa, 0) + " MPa, nu " + f(m.nu) + ", " +
      (m.has_layer_strength() ? "strength " + f(m.yield_mpa, 1) + " MPa along the layers and " +
                                    f(m.cross_layer_strength_mpa, 1) + " MPa across them"
                              : "yield " + f(m.yield_mpa, 1) + " MPa") +
      ", density " + f(m.density_g_cm3) + " g/cm3; the safety factors divide " +
      (m.allowable_mpa > 0 ? "the allowable " + f(m.allowable_mpa, 1) + " MPa (the strengths derated alike)"
                           : std::string("the yield (no material.allowable_mpa)"));
  if (!m.source.empty()) line += "; source: " + m.source;
  return line + "\n";
}
std::string sci(double v) { return fmt::format("{:.1e}", v); }

void write_report(const std::filesystem::path& outdir, const std::string& markdown) {
  geometry::write_file_atomic(outdir / "report.md", [&](std::ostream& o) { o << markdown; });
  const std::string html = markdown_to_html(markdown, outdir);
  geometry::write_file_atomic(outdir / "report.html", [&](std::ostream& o) { o << html; });
}

// What the optimize report says about one run.
// Every load case: what it applies (force and moment about its supports' centroid) and what it gives; the
// governing one (lowest safety factor) marked. The pictures show the envelope.
// `checks`: each case's own hot-spot check (empty: none), which adds its refined safety factor ± change.
std::string load_case_table(fem::SafetyBasis basis, const fem::AnalysisResult& r,
                            const std::vector<fem::HotSpotCheck>& checks = {}) {
  const bool checked = checks.size() == r.cases.size();
  std::string md =
      "## Load cases\n\n| case | kind | loaded area (mm2) | applied force (N) | moment about the "
      "supports (N mm) | equilibrium error | max displacement (mm) | " +
      std::string(fem::safety_basis_name(basis)) + " (MPa) | safety factor | with the band counted |" +
      (checked ? " halved at its hot spot |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
               : "\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    const fem::CaseResult& c = r.cases[k];
    const fem::ElasticSolution& s = c.solution;
    const double peak = fem::safety_basis_peak(c, basis).mpa;
    const double with_band = fem::safety_basis_peak_with_band(c, basis).mpa;
    md += "| " + c.name + (&c == &r.governing() && r.cases.size() > 1 ? " (governing)" : "") + " | " +
          c.kind + " | " + f(c.loaded_area_mm2, 1) + " | " + f(s.applied_force.norm(), 1) + " | " +
          f(s.applied_moment.norm(), 0) + " | " +
          sci(std::max(s.equilibrium_error, s.moment_equilibrium_error)) + " | " +
          f(c.max_displacement_mm, 3) + " | " + f(peak) + " | " + f(c.min_safety_factor) + " | " +
          (with_band > 0 ? f(c.min_safety_factor * peak / with_band) : std::string("-")) + " |" +
          (checked ? " " + f(checks[k].min_safety_factor) + " ± " + f(checks[k].safety_factor_change) + " |"
                   : "") +
          "\n";
  }
  md +=
      "\n- with the band counted: the same safety factor over the whole solid, the band round the supports "
      "and "
      "the loaded rims (fea.exclude_near_supports_mm) included - where a clamp or a rim's traction meets the "
      "wall, which the models of support and load make stiffer or sharper than a patient's arm does; the gap "
      "between the two columns is how much the band decides\n";
  if (checked)
    md +=
        "- each case's safety factor again with the mesh halved round its own peak, on a submodel cut from "
        "the "
        "solid there and driven by this analysis's displacement at its cut; ± the change (the error bar)\n";
  if (r.cases.size() > 1)
    md += "- " + std::to_string(r.cases.size()) + " cases on one mesh, " + std::to_string(r.factorizations) +
          " factorization(s) of the stiffness (cases whose supports nest share one)\n";
  return md;
}

struct OptimizeReport {
  const DesignConfig& config;
  const DesignConfig& best_config;
  const OptimizationResult& r;
  bool have_design;
  std::vector<StressPicture> pictures;

  std::string result() const {
    const DesignEvaluation &s0 = r.start_full, &s1 = r.optimum_full;
    std::string md = "## Result\n\n";
    if (r.found_feasible) {
      md += "The lightest safe design found weighs **" + f(s1.mass_g, 1) + " g** (" +
            best_config.material.name + "), against " + f(s0.mass_g, 1) +
            " g for the start design and about 1000 g for a traditional plaster cast (" +
            f(100.0 * s1.mass_g / 1000.0, 0) + " % of it).\n\n";
      if (!s0.feasible)
        md += "The start design is **not safe** at the full mesh (" + s0.binding + ": safety factor " +
              f(s0.min_safety_factor) + ", displacement " + f(s0.max_displacement_mm, 3) +
              " mm), so the optimum may be heavier than the start.\n\n";
      else if (s1.mass_g >= s0.mass_g - 1e-9)
        md +=
            "No lighter safe design was found: the start design is already the lightest safe one the search "
            "saw.\n\n";
    } else {
      md +=
          "**No design within the variable ranges meets the constraints at the full mesh size.** The closest "
          "design "
          "is reported below; it is not safe to use. Binding constraint: " +
          s1.binding + ".\n\n";
    }
    md += std::string("| | start | ") + (r.found_feasible ? "optimum" : "closest design") +
          " |\n|---|---|---|\n";
    auto row = [&](const std::string& name, const std::string& a, const std::string& b) {
      md += "| " + name + " | " + a + " | " + b + " |\n";
    };
    const DesignSpace space(config.optimize);
    for (std::size_t i = 0; i < space.size(); ++i) {
      const DesignVariable& v = space[i];
      auto value = [&](const DesignEvaluation& e) {
        return v.integer ? std::to_string(std::lround(e.variables[i])) : f(e.variables[i]);
      };
      row(v.label, value(s0), value(s1));
    }
    const FeaMeshSettings& fea = config.fea;
    row("mass (g)", f(s0.mass_g, 1), f(s1.mass_g, 1));
    row("max von Mises, Gauss points (MPa)", f(s0.max_von_mises_mpa), f(s1.max_von_mises_mpa));
    row("max von Mises, " + f(fea.stress_average_radius_mm) + " mm ball average (MPa)",
        f(s0.max_von_mises_averaged_mpa), f(s1.max_von_mises_averaged_mpa));
    row("max displacement (mm)", f(s0.max_displacement_mm, 3), f(s1.max_displacement_mm, 3));
    row("min safety factor (" +
            fem::safety_basis_description(fea.safety_factor_basis, fea.stress_average_radius_mm,
                                          std::max(fea.exclude_near_supports_mm, 0.0)) +
            (fea.exclude_near_supports_mm < 0 ? ", beyond three wall thicknesses of the fixed rims" : "") +
            ")",
        f(s0.min_safety_factor),
        f(s1.min_safety_factor) +
            (!r.best_hot_spot
                 ? std::string()
                 : " ± " + f(r.best_hot_spot->safety_factor_change) + " (with the check mesh halved to " +
                       f(r.best_hot_spot->refined_edge_mm) + " mm at its hot spot" +
                       (r.best_hot_spot->method.empty() ? ""
                        : r.best_hot_spot->method.rfind("on a submodel", 0) == 0
                            ? ", measured on a submodel round each case's hot spot driven by the check "
                              "mesh's "
                              "displacement at its cut"
                            : ", measured on a patch round the loaded holes") +
                       "; " + f(r.best_fea.min_safety_factor) + " at the check mesh)"));
    if (design_load_cases(config).size() > 1) {
      row("governing load case (lowest safety factor)", s0.governing_case, s1.governing_case);
      row("load case nearest its displacement limit", s0.displacement_case, s1.displacement_case);
    }
    row("feasible at the full mesh", s0.feasible ? "yes" : "no", s1.feasible ? "yes" : "no");
    md += "\nConstraints: safety factor >= " + f(config.optimize.min_safety_factor) +
          ", max displacement <= " + f(config.optimize.max_displacement_mm) +
          " mm (the paper's allowable), ligaments >= " + f(config.ventilation.min_ligament_mm) + " mm.\n\n";
    if (s1.cases.size() > 1) md += case_table();
    md += verification_table();
    return md;
  }

  // The designs analysed on the whole cast in the search's order, each beside the search models' answer there
  // as the search saw it when it chose the design (the start's uncalibrated); the ratios are measured at
  // each.
  std::string verification_table() const {
    if (r.verifications.empty()) return "";
    std::string md =
        "\n### Designs verified on the whole cast\n\nThe start, then each design the search converges on (or "
        "the "
        "lightest it calls safe when its budget runs out), beside the search models' answer there as the "
        "search "
        "saw it (the start's before any calibration); the models are calibrated at each, and the search goes "
        "on from it with the budget left.\n\n| # | design | mass (g) | search model's safety factor | whole "
        "cast's | ratio | "
        "passed |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < r.verifications.size(); ++i) {
      const Verification& v = r.verifications[i];
      const double ratio = v.search.min_safety_factor > 0
                               ? v.whole_cast.min_safety_factor / v.search.min_safety_factor
                               : std::numeric_limits<double>::quiet_NaN();
      md += "| " + std::to_string(i + 1) + " | " +
            DesignSpace(config.optimize).describe(v.whole_cast.variables) + " | " +
            f(v.whole_cast.mass_g, 1) + " | " + f(v.search.min_safety_factor) + " (" + v.search.model +
            ") | " + f(v.whole_cast.min_safety_factor) + " | " + f(ratio, 3) + " | " +
            (v.whole_cast.feasible ? "yes" : "no") + " |\n";
    }
    return md;
  }

  // The chosen design's cases: the search model's (corrected) answer beside the whole cast's, the governing
  // one named with what makes it govern.
  std::string case_table() const {
    const DesignEvaluation &search = r.optimum_coarse, &full = r.optimum_full;
    std::string md =
        "### Per load case (" + std::string(r.found_feasible ? "optimum" : "closest design") +
        ")\n\n| case | kind | search model (calibrated) | search safety factor | whole-cast safety factor | "
        "max displacement (mm) | its limit (mm) |\n|---|---|---|---|---|---|---|\n";
    for (const CaseEvaluation& c : full.cases) {
      const auto s = std::find_if(search.cases.begin(), search.cases.end(),
                                  [&](const CaseEvaluation& x) { return x.name == c.name; });
      const bool governing = c.name == full.governing_case;
      md += "| " + c.name + (governing ? " (governing)" : "") + " | " + c.kind + " | " +
            (s == search.cases.end() ? std::string("-") : s->model + " (x " + f(s->correction, 3) + ")") +
            " | " + (s == search.cases.end() ? std::string("-") : f(s->min_safety_factor)) + " | " +
            f(c.min_safety_factor) + (c.error ? " ± " + f(*c.error) : std::string()) + " | " +
            f(c.max_displacement_mm, 3) + " | " + f(c.displacement_limit_mm, 2) + " |\n";
    }
    const auto g = std::find_if(full.cases.begin(), full.cases.end(),
                                [&](const CaseEvaluation& c) { return c.name == full.governing_case; });
    if (g != full.cases.end()) {
      md += "\n**" + g->name + " governs**: ";
      // Where the verified peak is along the cast decides why: a rim force's bending moment grows from the
      // loaded (distal) rim to the fixed one, so a peak near the loaded rim is where the load enters the
      // wall.
      const geometry::Vec3 peak = r.best_hot_spot ? r.best_hot_spot->basis_at : g->hot_spot;
      const double from_fixed = std::abs(r.best_design.rims.proximal.signed_distance(peak));
      const double from_loaded = std::abs(r.best_design.rims.distal.signed_distance(peak));
      const PeakPlace place{at(peak), from_fixed, from_loaded};
      const LoadCaseKind* kind = find_load_case_kind(g->kind);
      md += kind ? kind->why_it_governs(place) : "its peak (at " + place.at + ")";
      md +=
          ". Whole-cast figures with the check mesh halved at each case's own hot spot; the error bar is "
          "that "
          "refinement's change (none where a case had no check of its own).\n\n";
    }
    return md;
  }

  std::string load_case() const {
    std::string md = "## Load cases\n\n";
    for (const LoadCaseParams& c : design_load_cases(config)) {
      md += "- **" + c.name + "**: ";
      md += c.kind->describe(c) + "\n";
    }
    if (have_design && !r.best_design.load.pressure_triangles.empty())
      md += "- the chosen design's first case on the holes: loaded area " +
            f(r.best_design.load.loaded_area_mm2, 1) + " mm2, total force (pressure x area) " +
            f(r.best_design.load.total_force_n, 1) + " N, " +
            std::to_string(r.best_design.load.fixed_triangles.size()) + " rim triangles fixed\n";
    if (have_design && r.best_fea.cases.size() > 1)
      md += "\nThe chosen design's load cases (the safety factor is the lowest over them):\n\n" +
            load_case_table(config.fea.safety_factor_basis, r.best_fea);
    md += material_line(config.material) + "\n";
    return md;
  }

  std::string stress_and_mesh() const {
    const fem::AnalysisResult& fea = r.best_fea;
    const FeaMeshSettings& s = config.fea;
    std::string md = "## Where the stress is highest\n\n";
    auto basis_mark = [&](fem::SafetyBasis b) {
      return s.safety_factor_basis == b ? std::string(" (the safety-factor basis)") : std::string();
    };
    md += "- max von Mises " + f(fea.max_von_mises_gauss_mpa) + " MPa at the Gauss points" +
          basis_mark(fem::SafetyBasis::gauss_peak) + " at " + at(fea.max_von_mises_gauss_at) + "; " +
          f(fea.max_von_mises_nodal_mpa) + " MPa averaged at the nodes" +
          basis_mark(fem::SafetyBasis::nodal_peak) + " at " + at(fea.max_von_mises_nodal_at) + "; " +
          f(fea.max_von_mises_averaged_mpa) + " MPa averaged over a " + f(s.stress_average_radius_mm) +
          " mm ball" + basis_mark(fem::SafetyBasis::ball_average) +
          " (converges under mesh refinement, the pointwise peak does not: validation/README.md)\n";
    md += "- max displacement " + f(fea.max_displacement_mm, 3) + " mm at " + at(fea.max_displacement_at) +
          "\n\n";
    for (const StressPicture& p : pictures) md += "![" + p.alt + "](best/" + p.file + ")\n\n";
    if (pictures.empty())
      md += "(No stress pictures: f3d and xvfb-run are not installed; best/fea.vtu opens in ParaView.)\n\n";
    md += "## Mesh and convergence\n\n";
    md += "- full mesh: " + std::to_string(fea.mesh.nodes.size()) + " nodes, " +
          std::to_string(fea.mesh.element_count()) + " quadratic tetrahedra (C3D10), " +
          std::to_string(fea.solution().dofs) + " dofs; TetGen `" + fea.meshing.switches +
          "`; equilibrium error " + sci(fea.solution().equilibrium_error) + "\n";
    const OptimizeSettings& o = config.optimize;
    const DesignConfig checked = evaluation_config(config, r.optimum_full.variables, true);
    md += "- search model: " + search_model_text(r.optimum_coarse) + ", surface edge " +
          f(o.coarse_max_edge_mm) + " mm; check: the whole cast, surface and FE edge " +
          f(checked.remesh.target_edge_mm) + " mm" +
          (o.check_max_edge_mm < 0
               ? " (optimize.check_max_edge_mm auto: the search's, 0.8 walls or the config's, the largest)"
               : "") +
          (r.printed_design
               ? "; best/cast.stl is built at the config's remesh, " + f(config.remesh.target_edge_mm) +
                     " mm (" + f(r.printed_design->mass_g, 1) + " g)"
               : std::string()) +
          ". Search vs check at the optimum: safety factor " + f(r.optimum_coarse.min_safety_factor) +
          " vs " + f(r.optimum_full.min_safety_factor) + ", displacement " +
          f(r.optimum_coarse.max_displacement_mm, 3) + " vs " + f(r.optimum_full.max_displacement_mm, 3) +
          " mm\n\n";
    return md;
  }

  // What the search's evaluations analysed, and each case's calibration factor at the optimum.
  std::string search_model_text(const DesignEvaluation& e) const {
    if (e.model == "whole cast" || e.model.empty()) return "the whole cast";
    std::string text =
        "per load case, a cheap model calibrated against the whole cast (its safety factor times the whole "
        "cast's ratio at the latest whole-cast analysis: the start's, and any candidate's that failed its "
        "verification):";
    for (const CaseEvaluation& c : e.cases)
      text += " " + c.name + " on the " +
              (c.model == "patch" ? "fea model within " + f(config.optimize.search_patch_radius_mm, 0) +
                                        " mm of the loaded holes, the cut clamped"
               : c.model == "shell" ? std::string("thin-shell mid-surface model")
                                    : c.model) +
              " (x " + f(c.correction, 3) + ");";
    text.pop_back();
    return text;
  }

  std::string search() const {
    std::string ranges;
    const DesignSpace space(config.optimize);
    for (std::size_t i = 0; i < space.size(); ++i) {
      const DesignVariable& v = space[i];
      const auto& [lo, hi] = space.range(i);
      ranges += std::string(ranges.empty() ? "" : ", ") + v.label + " " +
                (v.integer ? fmt::format("[{}, {}] (rounded)", std::lround(lo), std::lround(hi))
                           : "[" + f(lo) + ", " + f(hi) + "]");
    }
    std::string md = "## Search\n\n- " + r.algorithm + " on " + ranges + "\n";
    md += "- " + std::to_string(r.evaluations) + " evaluations, stop: " + r.stop_reason + ", wall time " +
          f(r.wall_s, 0) + " s\n";
    md +=
        "- Trust-region response surface: the safety factor and displacement fitted as powers of the wall "
        "whose prefactors and exponents vary with hole diameter and count, the mass as the wall times an "
        "area the holes reduce; NLopt's COBYLA finds the lightest design the fits call safe inside the "
        "trust region, the search model evaluates it, the region grows after a lighter feasible design and "
        "shrinks otherwise; once converged, the walls of the lightest designs are thinned a step and the "
        "budget left explores the least-known (d, m). The search asks " +
        f(100 * kSearchSafetyMargin, 0) +
        " % more than the limits of its corrected model. The lightest search-feasible design is verified on "
        "the whole cast (the next is tried if it fails, with the correction re-measured); the answer is the "
        "lightest verified design, the start included.\n\n";
    md += "![mass and safety factor over the evaluations](history.svg)\n";
    return md;
  }

  std::string markdown(const std::filesystem::path& scan) const {
    std::string md = "# orthocast stress and safety report\n\n";
    md += std::string("All lengths mm, stresses MPa, forces N, masses g. Generated by orthocast ") +
          orthocast_version() + " from `" + scan.filename().string() + "`.\n\n";
    md += result() + load_case();
    if (have_design) md += stress_and_mesh();
    return md + search();
  }
};

// best/: the chosen design's files, as `orthocast design` and `orthocast analyze` write them: the cast for
// the printer at the config's own remesh (printed_design, when the check's size differed), the analysed model
// and its load case - every hot-spot check's refined balls in its mesh.local, so that a re-analysis of
// fea_model.stl meshes finer where the checks did - as checked.
void write_best_design(const std::filesystem::path& best, const std::filesystem::path& scan,
                       const DesignConfig& printed_config, const DesignConfig& config,
                       const OptimizationResult& r) {
  std::vector<fem::HotSpotCheck> checks = r.best_case_hot_spots;
  if (checks.empty() && r.best_hot_spot) checks = {*r.best_hot_spot};
  const AnalysedModel checked{
      r.best_design.fea_model.mesh,
      analysis_spec_json(with_refined_balls(design_analysis_spec(config, r.best_design), checks))};
  if (r.printed_design)
    write_design_outputs(best, scan, printed_config, *r.printed_design, false, &checked);
  else
    write_design_outputs(best, scan, config, r.best_design, false, &checked);
  SolidAnalysis a;
  a.fea = r.best_fea;
  a.hot_spot = r.best_hot_spot;
  a.case_hot_spots = r.best_case_hot_spots;
  a.surface_triangles = r.best_design.fea_model.mesh.triangles.size();
  a.solid_volume_mm3 = r.best_design.fea_model.report.volume_mm3;
  write_analysis_outputs(best, best / "fea_model.stl", design_analysis_spec(config, r.best_design), a, false);
  write_design_record(best, scan);  // the chosen design's record, from the outputs just written
}

}  // namespace

void write_optimization_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                                const DesignConfig& config, const OptimizationResult& r) {
  const std::filesystem::path best = outdir / "best";
  std::error_code ec;
  std::filesystem::create_directories(best, ec);
  if (ec) throw std::runtime_error("cannot create '" + best.string() + "': " + ec.message());
  const DesignConfig best_config = evaluation_config(config, r.optimum_full.variables, true);
  const bool have_design = r.optimum_full.valid_geometry;
  if (have_design)
    write_best_design(best, scan, DesignSpace(config.optimize).with_point(config, r.optimum_full.variables),
                      best_config, r);
  const std::string opt = optimum_json(config, r), csv = history_csv(config, r),
                    svg = history_svg(r, config.optimize.min_safety_factor);
  geometry::write_file_atomic(outdir / "optimum.json", [&](std::ostream& o) { o << opt << '\n'; });
  geometry::write_file_atomic(outdir / "history.csv", [&](std::ostream& o) { o << csv; });
  geometry::write_file_atomic(outdir / "history.svg", [&](std::ostream& o) { o << svg; });
  const OptimizeReport report{
      config, best_config, r, have_design,
      have_design ? render_design_stress(
                        best, r.best_design,
                        governing_view(best_config.material, r.best_fea, best_config.fea.safety_factor_basis))
                  : std::vector<StressPicture>{}};
  write_report(outdir, report.markdown(scan));
}

void write_analysis_report(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                           const fem::AnalysisSpec& spec, const SolidAnalysis& a,
                           const std::optional<SliceReport>& print) {
  const fem::AnalysisResult& r = a.fea;
  const fem::ElasticSolution& sol = r.solution();
  const std::vector<StressPicture> pictures =
      render_solid_stress(outdir, r.mesh, governing_view(spec.material, r, spec.safety_factor_basis));
  std::string md = "# orthocast stress and safety report\n\n";
  md += "All lengths mm, stresses MPa, forces N, masses g. Analysis of `" + solid.filename().string() +
        "` by orthocast " + orthocast_version() + ".\n\n";
  md += "## Result\n\n| quantity | value |\n|---|---|\n";
  md += "| max von Mises, Gauss points (MPa) | " + f(r.max_von_mises_gauss_mpa) + " at " +
        at(r.max_von_mises_gauss_at) + " |\n";
  md += "| max von Mises, nodal average (MPa) | " + f(r.max_von_mises_nodal_mpa) + " at " +
        at(r.max_von_mises_nodal_at) + " |\n";
  md += "| max von Mises, averaged over a " + f(spec.stress_average_radius_mm) + " mm ball (MPa) | " +
        f(r.max_von_mises_averaged_mpa) + " at " + at(r.max_von_mises_averaged_at) +
        " (mesh-independent; the pointwise peak grows as the mesh is refined at a sharp edge) |\n";
  md += "| max displacement (mm) | " + f(r.max_displacement_mm, 3) + " at " + at(r.max_displacement_at) +
        " |\n";
  if (spec.build_direction && spec.material.has_layer_strength()) {
    const fem::Vec3& n = *spec.build_direction;
    md += "| layer criterion: equivalent stress across the layers (MPa) | " + f(r.max_layer_stress_away_mpa) +
          " at " + at(r.max_layer_stress_away_at) + " (allowable x sqrt((max(σ_n, 0) / " +
          f(spec.material.cross_layer_allowable(), 1) + ")² + (τ / " +
          f(spec.material.interlayer_shear_allowable(), 1) +
          ")²) on the layers normal to the build direction (" + f(n.x(), 3) + ", " + f(n.y(), 3) + ", " +
          f(n.z(), 3) + ")) |\n";
    md += "| min safety factor, von Mises alone | " + f(r.min_safety_factor_von_mises) + " |\n";
  }
  md += "| min safety factor (" +
        std::string(r.safety_factor_criterion == "layers" ? "the layer criterion governs; " : "") +
        fem::safety_basis_description(spec.safety_factor_basis, spec.stress_average_radius_mm,
                                      spec.exclude_near_supports_mm) +
        ") | " + f(r.min_safety_factor) +
        (a.hot_spot ? " ± " + f(a.hot_spot->safety_factor_change) + " (" + f(a.hot_spot->min_safety_factor) +
                          " with the mesh halved to " + f(a.hot_spot->refined_edge_mm) + " mm within " +
                          f(a.hot_spot->radius_mm, 1) + " mm of the hot spot, " +
                          std::to_string(a.hot_spot->dofs) + " dofs)"
         : a.hot_spot_skipped.empty()
             ? std::string(" (no mesh check: stress.hot_spot_check is off)")
             : " (no mesh check: its finer mesh cannot fit - " + a.hot_spot_skipped + ")") +
        " |\n";
  if (r.round_holes > 0 || r.round_holes_skipped > 0)
    md += "| holes rounded in the FE mesh | " + std::to_string(r.round_holes) + " (" +
          std::to_string(r.round_holes_skipped) + " left faceted), walls moved up to " +
          f(r.round_hole_max_gap_mm, 3) + " mm onto their circles |\n";
  if (spec.exclude_near_supports_mm > 0)
    md += "| max von Mises within " + f(spec.exclude_near_supports_mm) +
          " mm of the supports, Gauss points (MPa) | " + f(r.max_von_mises_near_supports_mpa) + " at " +
          at(r.max_von_mises_near_supports_at) +
          " (singular where a fixed face meets a free one; left out of the safety factor, Saint-Venant) |\n";
  md += "| mass (g) | " + f(a.solid_volume_mm3 * spec.material.density_g_cm3 / 1000.0, 1) +
        " (about 1000 g for a plaster cast) |\n\n";
  md += load_case_table(spec.safety_factor_basis, r, a.case_hot_spots);
  md += material_line(spec.material) + "\n";
  if (!pictures.empty() && r.cases.size() > 1) md += "The governing case, " + r.governing().name + ":\n\n";
  for (const StressPicture& p : pictures) md += "![" + p.alt + "](" + p.file + ")\n\n";
  if (pictures.empty())
    md += "(No stress pictures: f3d and xvfb-run are not installed; fea.vtu opens in ParaView.)\n\n";
  md += "## Mesh\n\n";
  md += "- " + std::to_string(r.mesh.nodes.size()) + " nodes, " + std::to_string(r.mesh.element_count()) +
        " " + (r.mesh.nodes_per_element == 10 ? "quadratic (C3D10)" : "linear (C3D4)") + " tetrahedra, " +
        std::to_string(sol.dofs) + " dofs; TetGen `" + r.meshing.switches + "`, refine " +
        std::to_string(spec.mesh.refine_levels) + "\n";
  md += "- element shapes: dihedral angles " + f(r.shapes.min_dihedral_deg, 3) + "-" +
        f(r.shapes.max_dihedral_deg, 3) + " deg, " + std::to_string(r.shapes.below_5_deg) +
        " elements with one below 5 deg (slivers; TetGen bounds the radius-edge ratio, not the angles)\n";
  md += "- solver " + sol.solver + ", relative residual " + sci(sol.relative_residual) +
        ", equilibrium error " + sci(sol.equilibrium_error) + "\n";
  if (print) {
    md += "\n## Printing (" + print->program + ", cast_print.stl)\n\n";
    md += "- " + f(print->layer_height_mm, 2) + " mm layers, " + f(print->infill_percent, 0) +
          " % rectilinear infill: " + f(print->filament_mass_g, 1) + " g of filament (" +
          f(print->filament_volume_mm3, 0) + " mm³), estimated print time " + print->print_time_text +
          " (PrusaSlicer's default printer profile)\n";
  }
  write_report(outdir, md);
}

}  // namespace orthocast::optimize
