#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "optimize/config/json_schema.hpp"
#include "optimize/report/report.hpp"

namespace orthocast::optimize {
namespace {

nlohmann::json variables_json(const DesignSpace& space, const DesignPoint& p) {
  nlohmann::json j;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const DesignVariable& v = space[i];
    j[v.name] = v.integer ? nlohmann::json(std::lround(p[i])) : nlohmann::json(p[i]);
  }
  return j;
}

nlohmann::json evaluation_json(const DesignEvaluation& e) {
  nlohmann::json j = {{"mass_g", e.mass_g},
                      {"min_safety_factor", e.min_safety_factor},
                      {"max_displacement_mm", e.max_displacement_mm},
                      {"max_von_mises_mpa", e.max_von_mises_mpa},
                      {"max_von_mises_averaged_mpa", e.max_von_mises_averaged_mpa},
                      {"feasible", e.feasible},
                      {"valid_geometry", e.valid_geometry},
                      {"binding_constraint", e.binding},
                      {"dofs", e.dofs},
                      {"seconds", e.seconds}};
  if (!e.valid_geometry) j["invalid_reason"] = e.invalid_reason;
  if (!e.governing_case.empty()) j["governing_case"] = e.governing_case;
  if (!e.displacement_case.empty()) j["displacement_case"] = e.displacement_case;
  if (!e.model.empty()) j["model"] = e.model;
  if (!e.cases.empty()) {
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseEvaluation& c : e.cases)
      cases.push_back({{"name", c.name},
                       {"kind", c.kind},
                       {"model", c.model},
                       {"min_safety_factor", c.min_safety_factor},
                       {"max_displacement_mm", c.max_displacement_mm},
                       {"max_displacement_limit_mm", c.displacement_limit_mm},
                       {"safety_factor_correction", c.correction},
                       {"displacement_correction", c.displacement_correction}});
    j["cases"] = cases;
  }
  return j;
}

}  // namespace

std::string optimum_json(const DesignConfig& config, const OptimizationResult& r) {
  const DesignSpace space(config.optimize);
  auto design = [&](const DesignEvaluation& coarse, const DesignEvaluation& full) {
    return nlohmann::json{{"variables", variables_json(space, full.variables)},
                          {"coarse", evaluation_json(coarse)},
                          {"full", evaluation_json(full)}};
  };
  nlohmann::json j;
  j["orthocast"] = output_header("optimize");
  j["units"] = {{"length", "mm"}, {"mass", "g"}, {"stress", "MPa"}, {"time", "s"}};
  j["start"] = design(r.start_coarse, r.start_full);
  j["optimum"] = design(r.optimum_coarse, r.optimum_full);
  j["optimum"]["is_feasible_optimum"] = r.found_feasible;
  if (!r.found_feasible)
    j["optimum"]["note"] =
        "no design in the ranges met the constraints at the full mesh: this is the closest design, "
        "not an optimum; binding constraint: " +
        r.optimum_full.binding;
  if (r.best_hot_spot) {
    const fem::HotSpotCheck& h = *r.best_hot_spot;
    j["optimum"]["verified"] = {{"min_safety_factor", r.optimum_full.min_safety_factor},
                                {"error", h.safety_factor_change},
                                {"hot_spot_min_safety_factor", h.min_safety_factor},
                                {"mesh",
                                 {{"dofs", r.optimum_full.dofs},
                                  {"hot_spot_dofs", h.dofs},
                                  {"hot_spot_at", to_json(h.at)},
                                  {"hot_spot_edge_mm", h.edge_mm},
                                  {"hot_spot_refined_edge_mm", h.refined_edge_mm},
                                  {"hot_spot_radius_mm", h.radius_mm}}}};
    // The verification's answer is the one with the check mesh halved at the hot spot.
    j["optimum"]["verified"]["check_mesh_min_safety_factor"] = r.best_fea.min_safety_factor;
    // Per case: the safety factor with the check mesh halved at that case's own hot spot, and its change (the
    // error bar); null where a case had no check of its own.
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseEvaluation& c : r.optimum_full.cases)
      cases.push_back({{"name", c.name},
                       {"kind", c.kind},
                       {"min_safety_factor", c.min_safety_factor},
                       {"error", c.error ? nlohmann::json(*c.error) : nlohmann::json()},
                       {"max_displacement_mm", c.max_displacement_mm}});
    j["optimum"]["verified"]["cases"] = cases;
    if (!h.method.empty()) j["optimum"]["verified"]["method"] = h.method;
  }
  // The check's model and the printed cast (best/cast.stl) when their surface sizes differ.
  const double check_edge = evaluation_config(config, r.optimum_full.variables, true).remesh.target_edge_mm;
  j["optimum"]["checked_at_edge_mm"] = check_edge;
  if (r.printed_design)
    j["optimum"]["printed"] = {{"remesh_edge_mm", config.remesh.target_edge_mm},
                               {"mass_g", r.printed_design->mass_g},
                               {"note",
                                "best/cast.stl at the config's remesh; the safety factors are the check's "
                                "model's (best/fea_model.stl, checked_at_edge_mm)"}};
  else if (!r.printed_design_error.empty())
    j["optimum"]["printed"] = {{"error", r.printed_design_error}};
  // Each whole-cast analysis beside the search models' answer there: how far the calibrated search was off.
  nlohmann::json verifications = nlohmann::json::array();
  for (const Verification& v : r.verifications)
    verifications.push_back({{"variables", variables_json(space, v.whole_cast.variables)},
                             {"mass_g", v.whole_cast.mass_g},
                             {"search_model", v.search.model},
                             {"search_min_safety_factor", v.search.min_safety_factor},
                             {"min_safety_factor", v.whole_cast.min_safety_factor},
                             {"governing_case", v.whole_cast.governing_case},
                             {"feasible", v.whole_cast.feasible}});
  j["verifications"] = verifications;
  j["evaluations"] = r.evaluations;
  j["wall_s"] = r.wall_s;
  j["algorithm"] = r.algorithm;
  j["stop_reason"] = r.stop_reason;
  j["constraints"] = {{"min_safety_factor", config.optimize.min_safety_factor},
                      {"max_displacement_mm", config.optimize.max_displacement_mm}};
  j["config"] = design_config_to_json(config);
  return j.dump(2);
}

std::string history_csv(const DesignConfig& config, const OptimizationResult& r) {
  const DesignSpace space(config.optimize);
  std::ostringstream s;
  s << "evaluation";
  for (std::size_t i = 0; i < space.size(); ++i) s << ',' << space[i].name;
  s << ",mass_g,min_safety_factor,max_displacement_mm,max_von_mises_mpa,max_von_mises_averaged_mpa,feasible,"
       "valid_geometry,seconds\n";
  s.precision(8);
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const DesignEvaluation& e = r.history[i];
    s << i + 1;
    for (double v : e.variables) s << ',' << v;
    s << ',' << e.mass_g << ',' << e.min_safety_factor << ',' << e.max_displacement_mm << ','
      << e.max_von_mises_mpa << ',' << e.max_von_mises_averaged_mpa << ',' << (e.feasible ? 1 : 0) << ','
      << (e.valid_geometry ? 1 : 0) << ',' << e.seconds << '\n';
  }
  return s.str();
}

std::string history_svg(const OptimizationResult& r, double min_sf) {
  const double W = 760, H = 300, L = 60, R = 60, T = 30, B = 40;
  double mmax = 1, smax = min_sf * 1.5;
  for (const auto& e : r.history)
    if (e.valid_geometry) mmax = std::max(mmax, e.mass_g), smax = std::max(smax, e.min_safety_factor);
  const std::size_t n = std::max<std::size_t>(2, r.history.size());
  auto x = [&](std::size_t i) { return L + (W - L - R) * i / double(n - 1); };
  auto ym = [&](double m) { return H - B - (H - T - B) * m / (mmax * 1.1); };
  auto ys = [&](double s) { return H - B - (H - T - B) * s / (smax * 1.1); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B
    << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B
    << "\" stroke=\"#1f77b4\"/>\n"
    << "<line x1=\"" << W - R << "\" y1=\"" << T << "\" x2=\"" << W - R << "\" y2=\"" << H - B
    << "\" stroke=\"#d62728\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">evaluation</text>\n"
    << "<text x=\"12\" y=\"" << T - 10 << "\" fill=\"#1f77b4\">mass (g), 0-"
    << fmt::format("{:.0f}", mmax * 1.1) << "</text>\n"
    << "<text x=\"" << W - 12 << "\" y=\"" << T - 10
    << "\" fill=\"#d62728\" text-anchor=\"end\">safety factor, 0-" << fmt::format("{:.1f}", smax * 1.1)
    << "</text>\n"
    << "<line x1=\"" << L << "\" y1=\"" << ys(min_sf) << "\" x2=\"" << W - R << "\" y2=\"" << ys(min_sf)
    << "\" stroke=\"#d62728\" stroke-dasharray=\"4 4\"/>\n"
    << "<text x=\"" << W - R - 4 << "\" y=\"" << ys(min_sf) - 4
    << "\" fill=\"#d62728\" text-anchor=\"end\">required SF " << fmt::format("{:.2f}", min_sf) << "</text>\n";
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const auto& e = r.history[i];
    s << "<text x=\"" << x(i) << "\" y=\"" << H - B + 14 << "\" text-anchor=\"middle\" font-size=\"10\">"
      << i + 1 << "</text>\n";
    if (!e.valid_geometry) {
      s << "<text x=\"" << x(i) << "\" y=\"" << H - B - 4
        << "\" text-anchor=\"middle\" fill=\"gray\">x</text>\n";
      continue;
    }
    s << "<circle cx=\"" << x(i) << "\" cy=\"" << ym(e.mass_g) << "\" r=\"4\" fill=\""
      << (e.feasible ? "#1f77b4" : "none") << "\" stroke=\"#1f77b4\"/>\n"
      << "<rect x=\"" << x(i) - 3 << "\" y=\"" << ys(e.min_safety_factor) - 3
      << "\" width=\"6\" height=\"6\" fill=\"#d62728\"/>\n";
  }
  s << "<text x=\"" << L + 8 << "\" y=\"" << T + 12
    << "\">filled circle: feasible, open: infeasible, x: invalid geometry</text>\n</svg>\n";
  return s.str();
}

}  // namespace orthocast::optimize
