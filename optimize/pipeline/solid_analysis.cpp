#include "optimize/pipeline/solid_analysis.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "fem/results_io.hpp"
#include "geometry/box_cut.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/analysis_spec.hpp"

namespace orthocast::optimize {
namespace {

double peak_memory_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  return std::max(ru.ru_maxrss, children.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// What the safety factor's criterion is, in a sentence for fea.json.
std::string criterion_description(const fem::AnalysisSpec& spec) {
  if (!spec.build_direction || !spec.material.has_layer_strength())
    return "von Mises against the allowable (an isotropic strength)";
  const fem::Vec3& n = *spec.build_direction;
  return fmt::format(
      "the smaller of von Mises against the in-layer allowable ({:.4g} MPa) and the layer criterion "
      "sqrt((max(sigma_n, 0) / {:.4g} MPa)^2 + (tau / {:.4g} MPa)^2) across the layers normal to the build "
      "direction [{:.4g}, {:.4g}, {:.4g}] (sigma_n the stress across them, tau the shear along them); "
      "max_layer_stress is that criterion's equivalent stress (allowable x its index)",
      spec.material.allowable(), spec.material.cross_layer_allowable(),
      spec.material.interlayer_shear_allowable(), n.x(), n.y(), n.z());
}

// fea.json's "results" block: the maxima and where they are, the safety factor and its basis (from
// `summary`: one case's, or the envelope's), and the loads and their equilibrium (from `forces`' case).
nlohmann::json results_json(const fem::AnalysisSpec& spec, const fem::StressSummary& r,
                            const fem::CaseResult& forces) {
  const fem::ElasticSolution& s = forces.solution;
  return {{"max_displacement_mm", r.max_displacement_mm},
          {"max_displacement_at", to_json(r.max_displacement_at)},
          {"max_von_mises_gauss_mpa", r.max_von_mises_gauss_mpa},
          {"max_von_mises_gauss_at", to_json(r.max_von_mises_gauss_at)},
          {"max_von_mises_nodal_mpa", r.max_von_mises_nodal_mpa},
          {"max_von_mises_nodal_at", to_json(r.max_von_mises_nodal_at)},
          {"max_von_mises_averaged_mpa", r.max_von_mises_averaged_mpa},
          {"max_von_mises_averaged_at", to_json(r.max_von_mises_averaged_at)},
          {"averaged_basis",
           "von Mises volume-averaged over the solid within stress.average_radius_mm of a Gauss point"},
          {"max_von_mises_gauss_away_from_supports_mpa", r.max_von_mises_gauss_away_mpa},
          {"max_von_mises_gauss_away_from_supports_at", to_json(r.max_von_mises_gauss_away_at)},
          {"max_von_mises_averaged_away_from_supports_mpa", r.max_von_mises_averaged_away_mpa},
          {"max_von_mises_nodal_away_from_supports_mpa", r.max_von_mises_nodal_away_mpa},
          {"max_von_mises_nodal_away_from_supports_at", to_json(r.max_von_mises_nodal_away_at)},
          {"max_von_mises_near_supports_mpa", r.max_von_mises_near_supports_mpa},
          {"max_von_mises_near_supports_at", to_json(r.max_von_mises_near_supports_at)},
          {"excluded_near_supports_mm", spec.exclude_near_supports_mm},
          {"min_safety_factor", r.min_safety_factor},
          {"min_safety_factor_von_mises", r.min_safety_factor_von_mises},
          {"safety_factor_criterion", r.safety_factor_criterion},
          {"safety_factor_criterion_description", criterion_description(spec)},
          {"max_layer_stress_away_from_supports_mpa", r.max_layer_stress_away_mpa},
          {"max_layer_stress_away_from_supports_at", to_json(r.max_layer_stress_away_at)},
          {"safety_factor_basis",
           fem::safety_basis_description(spec.safety_factor_basis, spec.stress_average_radius_mm,
                                         spec.exclude_near_supports_mm)},
          {"allowable_mpa", spec.material.allowable()},
          {"compliance_nmm", s.compliance_nmm},
          {"applied_force_n", to_json(s.applied_force)},
          {"applied_force_magnitude_n", s.applied_force.norm()},
          {"reaction_force_n", to_json(s.reaction_force)},
          {"equilibrium_error", s.equilibrium_error},
          {"moments_about", to_json(forces.load.moment_point)},
          {"applied_moment_nmm", to_json(s.applied_moment)},
          {"reaction_moment_nmm", to_json(s.reaction_moment)},
          {"moment_equilibrium_error", s.moment_equilibrium_error},
          {"solver", s.solver},
          {"solver_iterations", s.solver_iterations},
          {"solver_ranks", s.solver_ranks},
          {"solver_relative_residual", s.relative_residual}};
}

nlohmann::json loads_json(const fem::CaseResult& c) {
  return {{"loaded_area_mm2", c.loaded_area_mm2},
          {"fixed_area_mm2", c.fixed_area_mm2},
          {"pressure_faces", c.load.pressure.size()},
          {"traction_faces",
           std::accumulate(c.load.tractions.begin(), c.load.tractions.end(), std::size_t{0},
                           [](std::size_t n, const fem::TractionLoad& t) { return n + t.faces.size(); })},
          {"fixed_nodes", c.load.fixed_nodes.size()},
          {"roller_nodes", c.load.roller_nodes.size()}};
}

nlohmann::json probes_json(const std::vector<fem::ProbeResult>& probes) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : probes)
    j.push_back({{"point", to_json(p.point)},
                 {"inside", p.inside},
                 {"displacement_mm", to_json(p.displacement_mm)},
                 {"von_mises_mpa", p.von_mises_mpa}});
  return j;
}

}  // namespace

SolidAnalysis analyze_solid_file(const std::filesystem::path& path, const fem::AnalysisSpec& spec) {
  geometry::ImportParams params;
  params.min_extent_mm = 1.0;      // solids may be small test parts; a limb check does not apply
  params.repair_geometry = false;  // the solid is analysed as it is
  const geometry::ImportedScan solid = geometry::import_scan(path, params);
  const geometry::SolidReport report = geometry::inspect_solid(solid.mesh);
  if (!report.closed)
    throw std::invalid_argument("'" + path.string() +
                                "' is not a closed solid (it has open edges); pass a closed "
                                "mesh such as a cast's fea_model.stl");
  if (report.self_intersections > 0)
    throw std::invalid_argument("'" + path.string() + "' self-intersects (" +
                                std::to_string(report.self_intersections) +
                                " triangle pairs); TetGen needs a clean surface - repair it first");
  const std::vector<std::array<int, 3>>& triangles =
      solid.mesh.triangles;  // geometry::Triangle = std::array<int, 3>
  SolidAnalysis a;
  a.surface_triangles = triangles.size();
  a.solid_volume_mm3 = report.volume_mm3;
  a.fea = fem::analyze_surface(solid.mesh.vertices, triangles, spec);
  if (spec.hot_spot_check) {
    try {
      if (a.fea.cases.size() > 1) {
        a.case_hot_spots = check_cases_on_submodels(solid.mesh, spec, a.fea, submodel_reach(solid.mesh));
        a.hot_spot = a.case_hot_spots.at(static_cast<std::size_t>(a.fea.governing_case));
      } else {
        a.hot_spot = fem::check_hot_spot(solid.mesh.vertices, triangles, spec, a.fea);
      }
    } catch (const fem::ProblemTooLarge& e) {
      a.hot_spot_skipped = e.what();  // the analysis stands; its error bar is missing, and fea.json says why
    }
  }
  return a;
}

SubmodelReach submodel_reach(const geometry::SurfaceMesh& solid) {
  double area = 0;
  for (const geometry::Triangle& t : solid.triangles)
    area += geometry::triangle_area(solid.vertices[t[0]], solid.vertices[t[1]], solid.vertices[t[2]]);
  const double wall = area > 0 ? 2 * std::abs(geometry::signed_volume(solid)) / area : 0;
  if (!(wall > 0)) throw std::invalid_argument("the solid has no volume: nothing to cut a submodel from");
  return {4 * wall, 1.5 * wall};
}

namespace {

// One submodel round `hot` (re-cut 1.25 and 1.5 times as far when TetGen cannot mesh the part); none when
// every cut fails (`why` says why).
std::optional<fem::HotSpotCheck> submodel_check(const geometry::SurfaceMesh& solid,
                                                const fem::AnalysisSpec& spec, const fem::AnalysisResult& fea,
                                                int c, const fem::HotSpot& hot,
                                                const std::vector<Eigen::AlignedBox3d>& covered,
                                                const SubmodelReach& reach, double refined_edge_mm,
                                                std::string& why) {
  for (double scale : {1.0, 1.25, 1.5}) {
    const fem::Vec3 half = fem::Vec3::Constant(hot.radius_mm + scale * reach.reach_mm);
    try {
      const geometry::BoxCut cut = geometry::cut_to_box(solid, hot.at - half, hot.at + half, hot.at);
      fem::Submodel part;
      part.points = cut.mesh.vertices;
      part.triangles = cut.mesh.triangles;  // geometry::Triangle is fem's std::array<int, 3>
      part.source = cut.source;
      part.box = Eigen::AlignedBox3d(cut.box_min, cut.box_max);
      fem::HotSpotCheck check = fem::check_hot_spot_on_submodel(
          solid.vertices, solid.triangles, part, spec, fea, c, reach.band_mm, refined_edge_mm, &hot, covered);
      if (scale > 1) check.method += fmt::format(" (cut {:g} x as far: a nearer cut failed: {})", scale, why);
      return check;
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  return std::nullopt;
}

bool same_selector(const fem::Selector& a, const fem::Selector& b) {
  if (a.kind != b.kind || a.point != b.point || a.direction != b.direction || a.radius_mm != b.radius_mm ||
      a.tolerance_mm != b.tolerance_mm || a.box_min != b.box_min || a.box_max != b.box_max ||
      a.triangles != b.triangles || a.any.size() != b.any.size())
    return false;
  for (std::size_t i = 0; i < a.any.size(); ++i)
    if (!same_selector(a.any[i], b.any[i])) return false;
  return true;
}

bool same_selectors(const std::vector<fem::Selector>& a, const std::vector<fem::Selector>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same_selector);
}

bool same_rings(const std::vector<fem::PressureRing>& a, const std::vector<fem::PressureRing>& b) {
  return a.size() == b.size() &&
         std::equal(
             a.begin(), a.end(), b.begin(), [](const fem::PressureRing& p, const fem::PressureRing& q) {
               return p.centre == q.centre && p.axis == q.axis && p.inner_radius_mm == q.inner_radius_mm &&
                      p.outer_radius_mm == q.outer_radius_mm && p.along_min_mm == q.along_min_mm &&
                      p.along_max_mm == q.along_max_mm;
             });
}

// Whether case b is case a with every load negated and the same supports: its stress is a's negated, so its
// von Mises field, peaks and hot-spot check are a's (the clinical set's +-force and +-torque pairs).
bool negated_case(const fem::LoadCaseSpec& a, const fem::LoadCaseSpec& b) {
  if (!same_selectors(a.fixed, b.fixed) || !same_selectors(a.roller, b.roller) || !a.prescribed.empty() ||
      !b.prescribed.empty() || !a.tractions.empty() || !b.tractions.empty() ||
      a.pressure.size() != b.pressure.size() || a.resultants.size() != b.resultants.size())
    return false;
  for (std::size_t i = 0; i < a.pressure.size(); ++i)
    if (a.pressure[i].mpa != -b.pressure[i].mpa || !same_rings(a.pressure[i].rings, b.pressure[i].rings) ||
        !same_selector(a.pressure[i].faces, b.pressure[i].faces))
      return false;
  for (std::size_t i = 0; i < a.resultants.size(); ++i) {
    const fem::ResultantLoad &p = a.resultants[i], &q = b.resultants[i];
    if (p.force_n != -q.force_n || p.torque_nmm != -q.torque_nmm || p.axis != q.axis ||
        !same_selector(p.faces, q.faces))
      return false;
  }
  return !a.pressure.empty() || !a.resultants.empty();
}

}  // namespace

std::vector<fem::HotSpotCheck> check_cases_on_submodels(const geometry::SurfaceMesh& solid,
                                                        const fem::AnalysisSpec& spec,
                                                        const fem::AnalysisResult& fea,
                                                        const SubmodelReach& reach, double refined_edge_mm) {
  constexpr int kMaxSpots = 3;
  std::vector<fem::HotSpotCheck> checks(fea.cases.size());
  std::optional<fem::HotSpotCheck> whole;  // the fallback, made once
  for (std::size_t c = 0; c < fea.cases.size(); ++c) {
    const int k = static_cast<int>(c);
    const auto mirror =
        std::find_if(spec.cases.begin(), spec.cases.begin() + k,
                     [&](const fem::LoadCaseSpec& a) { return negated_case(a, spec.cases[c]); });
    if (mirror != spec.cases.begin() + k) {
      fem::HotSpotCheck& out = checks[c] = checks[static_cast<std::size_t>(mirror - spec.cases.begin())];
      out.safety_factor_change = std::abs(out.min_safety_factor - fea.cases[c].min_safety_factor);
      out.seconds = 0;
      out.method += "; case '" + mirror->name + "' negated (the same supports): its check";
      continue;
    }
    fem::HotSpot hot = fem::find_hot_spot(fea, spec.safety_factor_basis, k);
    // The refined peak can fall below the case's peak elsewhere, which then decides: that spot is refined in
    // turn (up to three), each submodel's region left out of the next one's outside peak.
    std::vector<Eigen::AlignedBox3d> covered;
    std::optional<fem::HotSpotCheck> first;
    fem::BasisPeak inside;
    std::size_t dofs = 0;
    double seconds = 0;
    std::vector<fem::RefinedBall> refined;
    std::string why;
    bool failed = false;
    for (int spot = 0; spot < kMaxSpots; ++spot) {
      const std::optional<fem::HotSpotCheck> check =
          submodel_check(solid, spec, fea, k, hot, covered, reach, refined_edge_mm, why);
      if (!check) {
        failed = true;
        break;
      }
      if (!first) first = check;
      covered.push_back(check->refined_region);
      if (check->inside.mpa > inside.mpa) inside = check->inside;
      dofs = std::max(dofs, check->dofs);
      seconds += check->seconds;
      refined.insert(refined.end(), check->refined.begin(), check->refined.end());
      const fem::BasisPeak& outside = check->outside;
      const bool elsewhere = outside.mpa > inside.mpa;
      fem::HotSpotCheck& out = checks[c] = *first;
      out.inside = inside;
      out.outside = outside;
      out.basis_mpa = std::max(inside.mpa, outside.mpa);
      out.basis_at = elsewhere ? outside.at : inside.at;
      out.min_safety_factor = out.basis_mpa > 0 ? spec.material.allowable() / out.basis_mpa
                                                : std::numeric_limits<double>::infinity();
      out.case_safety_factors = {out.min_safety_factor};
      out.safety_factor_change = std::abs(out.min_safety_factor - fea.cases[c].min_safety_factor);
      out.dofs = dofs;
      out.seconds = seconds;
      out.refined = refined;
      if (spot > 0)
        out.method += fmt::format("; {} hot spots refined (the peak moved when refined)", spot + 1);
      if (!elsewhere) break;
      if (spot + 1 == kMaxSpots)
        out.method += "; the unrefined peak outside them decides";
      else
        hot = fem::hot_spot_at(fea, k, outside.at);
    }
    if (!failed || first) {
      if (failed) checks[c].method += " (a further submodel failed: " + why + ")";
      continue;
    }
    if (!whole) whole = fem::check_hot_spot(solid.vertices, solid.triangles, spec, fea);
    checks[c] = *whole;
    checks[c].min_safety_factor = whole->case_safety_factors.at(c);
    checks[c].case_safety_factors = {checks[c].min_safety_factor};
    checks[c].safety_factor_change = std::abs(checks[c].min_safety_factor - fea.cases[c].min_safety_factor);
    checks[c].method = "the whole model halved at the governing hot spot (no submodel: " + why + ")";
  }
  return checks;
}

fem::AnalysisSpec with_refined_balls(fem::AnalysisSpec spec, const std::vector<fem::HotSpotCheck>& checks) {
  std::vector<fem::RefinedBall> added;
  for (const fem::HotSpotCheck& check : checks)
    for (const fem::RefinedBall& b : check.refined) {
      // A negated case's check is its mirror's: one ball for both.
      if (std::any_of(added.begin(), added.end(), [&](const fem::RefinedBall& a) {
            return a.centre == b.centre && a.radius_mm == b.radius_mm && a.edge_mm == b.edge_mm;
          }))
        continue;
      added.push_back(b);
      fem::Selector ball;
      ball.kind = fem::Selector::Kind::sphere;
      ball.point = b.centre;
      ball.radius_mm = b.radius_mm;
      ball.label = "hot spot";
      spec.local_size.push_back({std::move(ball), b.edge_mm});
    }
  return spec;
}

namespace {

nlohmann::json refined_json(const std::vector<fem::RefinedBall>& balls) {
  nlohmann::json j = nlohmann::json::array();
  for (const fem::RefinedBall& b : balls)
    j.push_back({{"center", to_json(b.centre)}, {"radius_mm", b.radius_mm}, {"max_edge_mm", b.edge_mm}});
  return j;
}

// fea.json's block of one hot-spot check.
nlohmann::json hot_spot_json(const fem::HotSpotCheck& h, const std::string& method) {
  return {{"method", method},         {"at", to_json(h.at)},
          {"edge_mm", h.edge_mm},     {"refined_edge_mm", h.refined_edge_mm},
          {"radius_mm", h.radius_mm}, {"refined", refined_json(h.refined)},
          {"dofs", h.dofs},           {"min_safety_factor", h.min_safety_factor},
          {"basis_mpa", h.basis_mpa}, {"basis_at", to_json(h.basis_at)},
          {"seconds", h.seconds}};
}

}  // namespace

std::string fea_report_json(const std::filesystem::path& solid, const fem::AnalysisSpec& spec,
                            const SolidAnalysis& a) {
  const fem::AnalysisResult& r = a.fea;
  const fem::ElasticSolution& s = r.solution();
  nlohmann::json j;
  j["orthocast"] = output_header("analyze");
  j["units"] = {{"length", "mm"},  {"stress", "MPa"}, {"force", "N"},   {"area", "mm2"},
                {"volume", "mm3"}, {"time", "s"},     {"memory", "MiB"}};
  j["load_case"] = nlohmann::json::parse(analysis_spec_json(spec));
  j["solid"] = {{"file", solid.string()},
                {"triangles", a.surface_triangles},
                {"volume_mm3", a.solid_volume_mm3},
                {"tet_volume_mm3", fem::mesh_volume(r.mesh)}};
  j["mesh"] = {{"mesher", "TetGen " + r.meshing.switches},
               {"nodes", r.mesh.nodes.size()},
               {"elements", r.mesh.element_count()},
               {"min_dihedral_deg", r.shapes.min_dihedral_deg},
               {"max_dihedral_deg", r.shapes.max_dihedral_deg},
               {"elements_with_a_dihedral_below_5_deg", r.shapes.below_5_deg},
               {"element_type",
                r.mesh.nodes_per_element == 10 ? "C3D10 (10-node tetrahedron)" : "C3D4 (4-node tetrahedron)"},
               {"gauss_points_per_element", s.gauss_points_per_element},
               {"dofs", s.dofs},
               {"free_dofs", s.free_dofs},
               {"estimated_dofs", std::round(r.estimate.dofs)},
               {"estimated_peak_memory_gib", r.estimate.peak_memory_gib},
               {"estimated_iterative_peak_memory_gib", r.estimate.iterative_peak_memory_gib},
               {"estimate_note", "fem::estimate_fe_size, before meshing: what decides whether it is solved"}};
  // "results" (and "loads", "probes"): the governing case's loads, the envelope's maxima - for one case
  // simply that case; "cases" each case alone, "envelope" the worst of each measure over them.
  const fem::CaseResult& governing = r.governing();
  j["loads"] = loads_json(governing);
  j["results"] = results_json(spec, r, governing);
  j["results"]["governing_case"] = governing.name;
  j["results"]["round_holes"] = {{"rounded", r.round_holes},
                                 {"left_faceted", r.round_holes_skipped},
                                 {"max_move_mm", r.round_hole_max_gap_mm}};
  j["envelope"] = results_json(spec, r, governing);
  j["envelope"]["governing_case"] = governing.name;
  j["cases"] = nlohmann::json::array();
  for (std::size_t k = 0; k < r.cases.size(); ++k) {
    const fem::CaseResult& c = r.cases[k];
    nlohmann::json one = {{"name", c.name},
                          {"kind", c.kind},
                          {"factorization", c.solution.factorization},
                          {"loads", loads_json(c)},
                          {"results", results_json(spec, c, c)},
                          {"probes", probes_json(c.probes)}};
    if (k < a.case_hot_spots.size()) {
      const fem::HotSpotCheck& h = a.case_hot_spots[k];
      one["results"]["min_safety_factor_error"] = h.safety_factor_change;
      one["hot_spot_check"] = hot_spot_json(h, h.method);
    }
    j["cases"].push_back(std::move(one));
  }
  if (!a.hot_spot_skipped.empty()) j["hot_spot_check"] = {{"skipped", a.hot_spot_skipped}};
  if (a.hot_spot) {
    const fem::HotSpotCheck& h = *a.hot_spot;
    j["results"]["min_safety_factor_error"] = j["envelope"]["min_safety_factor_error"] =
        h.safety_factor_change;
    j["hot_spot_check"] = hot_spot_json(
        h, (h.method.empty() ? std::string("the same analysis with the element size halved within radius_mm "
                                           "of the hot spot")
                             : h.method) +
               "; min_safety_factor_error = |its safety factor - this one's|");
  }
  j["probes"] = probes_json(governing.probes);
  double solve_s = 0, recover_s = 0;
  for (const fem::CaseResult& c : r.cases) solve_s += c.solution.solve_s, recover_s += c.solution.recover_s;
  double assemble_s = 0, factorize_s = 0;  // once per factorization
  std::vector<int> counted;
  for (const fem::CaseResult& c : r.cases)
    if (std::find(counted.begin(), counted.end(), c.solution.factorization) == counted.end()) {
      counted.push_back(c.solution.factorization);
      assemble_s += c.solution.assemble_s, factorize_s += c.solution.factorize_s;
    }
  j["timings_s"] = {{"mesh", r.mesh_s},
                    {"assemble", assemble_s},
                    {"factorize", factorize_s},
                    {"solve", solve_s},
                    {"recover", recover_s},
                    {"total", r.total_s},
                    {"factorizations", r.factorizations},
                    {"cases", r.cases.size()}};
  j["peak_memory_mib"] = peak_memory_mb();
  return j.dump(2);
}

void write_analysis_outputs(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                            const fem::AnalysisSpec& spec, const SolidAnalysis& a, bool export_ccx) {
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + outdir.string() + "': " + ec.message());
  geometry::write_file_atomic(outdir / "fea.vtu", [&](std::ostream& out) {
    std::vector<fem::NamedSolution> cases = {{a.fea.governing().name, &a.fea.governing().solution}};
    for (const fem::CaseResult& c : a.fea.cases)
      if (&c != &a.fea.governing()) cases.push_back({c.name, &c.solution});
    fem::write_vtu(out, a.fea.mesh, cases, spec.material);
  });
  if (export_ccx)
    geometry::write_file_atomic(outdir / "model.inp", [&](std::ostream& out) {
      fem::write_calculix_deck(out, a.fea.mesh, spec.material, a.fea.governing().load);
    });
  const std::string report = fea_report_json(solid, spec, a);
  geometry::write_file_atomic(outdir / "fea.json", [&](std::ostream& out) { out << report << '\n'; });
}

}  // namespace orthocast::optimize
