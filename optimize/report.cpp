#include "optimize/report.hpp"

#include "fem/results_io.hpp"
#include "geometry/mesh_io.hpp"
#include "optimize/analysis.hpp"
#include "optimize/config_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

nlohmann::json variables_json(const DesignVariables& v) {
  return {{"hole_diameter_mm", v.hole_diameter_mm}, {"holes_per_row", v.holes_per_row}, {"thickness_mm", v.thickness_mm}};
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
  return j;
}

std::string f(double v, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// Renders dir/fea.vtu coloured by von Mises from two sides (along +side and -side, `up` up) with f3d,
// headless under xvfb-run. Returns the image file names made; empty when f3d or xvfb-run is missing.
std::vector<std::string> render_stress(const std::filesystem::path& dir, const geometry::Vec3& focus,
                                       const geometry::Vec3& up, const geometry::Vec3& side, double distance) {
  if (std::system("command -v f3d >/dev/null 2>&1 && command -v xvfb-run >/dev/null 2>&1") != 0) return {};
  std::vector<std::string> made;
  const std::pair<const char*, double> views[] = {{"stress_side_a.png", 1.0}, {"stress_side_b.png", -1.0}};
  for (const auto& [name, sign] : views) {
    const geometry::Vec3 eye = focus + sign * distance * side;
    std::ostringstream cmd;
    cmd << "xvfb-run -a f3d --output=" << (dir / name).string() << " --resolution=900,560 --scalars=von_mises_mpa --bar"
        << " --camera-position=" << eye.x() << "," << eye.y() << "," << eye.z() << " --camera-focal-point=" << focus.x()
        << "," << focus.y() << "," << focus.z() << " --camera-view-up=" << up.x() << "," << up.y() << "," << up.z()
        << " " << (dir / "fea.vtu").string() << " >/dev/null 2>&1";
    if (std::system(cmd.str().c_str()) == 0 && std::filesystem::exists(dir / name)) made.push_back(name);
  }
  return made;
}

// The cast seen from the gap's side and the opposite one, along the centerline.
std::vector<std::string> render_design_stress(const std::filesystem::path& dir, const DesignResult& design) {
  const auto& cl = design.fine_clip.centerline;
  const geometry::Vec3 focus = cl.points[cl.points.size() / 2];
  const geometry::Vec3 axis = (cl.points.back() - cl.points.front()).normalized();
  geometry::Vec3 side = axis.unitOrthogonal();
  if (design.pattern && !design.pattern->gap.path.empty()) {
    geometry::Vec3 r = design.pattern->gap.path[design.pattern->gap.path.size() / 2] - design.pattern->layout.marker_foot;
    r -= r.dot(axis) * axis;
    if (r.norm() > 0) side = r.normalized();
  }
  return render_stress(dir, focus, axis, side, 2.2 * (cl.points.back() - cl.points.front()).norm());
}

// Any solid: its long principal axis up, looking at the peak stress (first view) and from the opposite side.
std::vector<std::string> render_solid_stress(const std::filesystem::path& dir, const fem::TetMesh& mesh,
                                             const geometry::Vec3& peak) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : mesh.nodes) c += x;
  c /= static_cast<double>(mesh.nodes.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : mesh.nodes) cov += (x - c) * (x - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const double extent = 4.0 * std::sqrt(eig.eigenvalues()(2) / static_cast<double>(mesh.nodes.size()));
  const geometry::Vec3 up = eig.eigenvectors().col(2);
  geometry::Vec3 side = peak - c;
  side -= side.dot(up) * up;
  if (side.norm() < 1e-9) side = eig.eigenvectors().col(1);
  return render_stress(dir, c, up, side.normalized(), 2.2 * std::max(extent, 1.0));
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  int val = 0, bits = -6;
  for (unsigned char c : bytes) {
    val = (val << 8) + c;
    bits += 8;
    while (bits >= 0) {
      out.push_back(table[(val >> bits) & 0x3F]);
      bits -= 6;
    }
  }
  if (bits > -6) out.push_back(table[((val << 8) >> (bits + 8)) & 0x3F]);
  while (out.size() % 4) out.push_back('=');
  return out;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// Minimal Markdown -> HTML for the report's own subset: headings, tables, lists, images, paragraphs.
std::string markdown_to_html(const std::string& md, const std::filesystem::path& dir) {
  std::istringstream in(md);
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>orthocast report</title><style>"
         "body{font-family:sans-serif;max-width:960px;margin:2em auto;line-height:1.4}"
         "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:3px 8px;text-align:left}"
         "img{max-width:100%}</style></head><body>\n";
  std::string line;
  bool in_table = false, in_list = false;
  auto close = [&] {
    if (in_table) out << "</table>\n", in_table = false;
    if (in_list) out << "</ul>\n", in_list = false;
  };
  auto escape = [](std::string s) {
    std::string r;
    for (char c : s) r += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return r;
  };
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) == 0) {
      if (line.find("---") != std::string::npos) continue;
      if (!in_table) close(), out << "<table>\n", in_table = true;
      out << "<tr>";
      std::stringstream cells(line.substr(1));
      std::string cell;
      while (std::getline(cells, cell, '|')) out << "<td>" << escape(cell) << "</td>";
      out << "</tr>\n";
      continue;
    }
    if (line.rfind("- ", 0) == 0) {
      if (!in_list) close(), out << "<ul>\n", in_list = true;
      out << "<li>" << escape(line.substr(2)) << "</li>\n";
      continue;
    }
    close();
    if (line.rfind("![", 0) == 0) {
      const auto a = line.find("](") + 2, b = line.rfind(')');
      const std::string file = line.substr(a, b - a);
      const std::string ext = std::filesystem::path(file).extension().string();
      const std::string bytes = read_bytes(dir / file);
      if (ext == ".svg")
        out << bytes << "\n";
      else
        out << "<img src=\"data:image/png;base64," << base64(bytes) << "\">\n";
    } else if (line.rfind("### ", 0) == 0) {
      out << "<h3>" << escape(line.substr(4)) << "</h3>\n";
    } else if (line.rfind("## ", 0) == 0) {
      out << "<h2>" << escape(line.substr(3)) << "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      out << "<h1>" << escape(line.substr(2)) << "</h1>\n";
    } else if (!line.empty()) {
      out << "<p>" << escape(line) << "</p>\n";
    }
  }
  close();
  out << "</body></html>\n";
  return out.str();
}

}  // namespace

std::string optimum_json(const DesignConfig& config, const OptimizationResult& r) {
  auto design = [](const DesignEvaluation& coarse, const DesignEvaluation& full) {
    return nlohmann::json{{"variables", variables_json(full.variables)},
                          {"coarse", evaluation_json(coarse)},
                          {"full", evaluation_json(full)}};
  };
  nlohmann::json j;
  j["orthocast"] = {{"version", "0.1.0"}, {"output", "optimize"}};
  j["units"] = {{"length", "mm"}, {"mass", "g"}, {"stress", "MPa"}, {"time", "s"}};
  j["start"] = design(r.start_coarse, r.start_full);
  j["optimum"] = design(r.optimum_coarse, r.optimum_full);
  j["optimum"]["is_feasible_optimum"] = r.found_feasible;
  if (!r.found_feasible)
    j["optimum"]["note"] = "no design in the ranges met the constraints at the full mesh: this is the closest design, "
                           "not an optimum; binding constraint: " + r.optimum_full.binding;
  j["evaluations"] = r.evaluations;
  j["wall_s"] = r.wall_s;
  j["algorithm"] = r.algorithm;
  j["stop_reason"] = r.stop_reason;
  j["constraints"] = {{"min_safety_factor", config.optimize.min_safety_factor},
                      {"max_displacement_mm", config.optimize.max_displacement_mm}};
  j["config"] = to_json(config);
  return j.dump(2);
}

std::string history_csv(const OptimizationResult& r) {
  std::ostringstream s;
  s << "evaluation,hole_diameter_mm,holes_per_row,thickness_mm,mass_g,min_safety_factor,max_displacement_mm,"
       "max_von_mises_mpa,max_von_mises_averaged_mpa,feasible,valid_geometry,seconds\n";
  s.precision(8);
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const DesignEvaluation& e = r.history[i];
    s << i + 1 << ',' << e.variables.hole_diameter_mm << ',' << e.variables.holes_per_row << ',' << e.variables.thickness_mm
      << ',' << e.mass_g << ',' << e.min_safety_factor << ',' << e.max_displacement_mm << ',' << e.max_von_mises_mpa << ','
      << e.max_von_mises_averaged_mpa << ',' << (e.feasible ? 1 : 0) << ',' << (e.valid_geometry ? 1 : 0) << ',' << e.seconds << '\n';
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
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L << "\" y2=\"" << H - B << "\" stroke=\"#1f77b4\"/>\n"
    << "<line x1=\"" << W - R << "\" y1=\"" << T << "\" x2=\"" << W - R << "\" y2=\"" << H - B << "\" stroke=\"#d62728\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"" << H - 8 << "\" text-anchor=\"middle\">evaluation</text>\n"
    << "<text x=\"12\" y=\"" << T - 10 << "\" fill=\"#1f77b4\">mass (g), 0-" << f(mmax * 1.1, 0) << "</text>\n"
    << "<text x=\"" << W - 12 << "\" y=\"" << T - 10 << "\" fill=\"#d62728\" text-anchor=\"end\">safety factor, 0-" << f(smax * 1.1, 1)
    << "</text>\n"
    << "<line x1=\"" << L << "\" y1=\"" << ys(min_sf) << "\" x2=\"" << W - R << "\" y2=\"" << ys(min_sf)
    << "\" stroke=\"#d62728\" stroke-dasharray=\"4 4\"/>\n"
    << "<text x=\"" << W - R - 4 << "\" y=\"" << ys(min_sf) - 4 << "\" fill=\"#d62728\" text-anchor=\"end\">required SF " << f(min_sf, 2)
    << "</text>\n";
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const auto& e = r.history[i];
    s << "<text x=\"" << x(i) << "\" y=\"" << H - B + 14 << "\" text-anchor=\"middle\" font-size=\"10\">" << i + 1 << "</text>\n";
    if (!e.valid_geometry) {
      s << "<text x=\"" << x(i) << "\" y=\"" << H - B - 4 << "\" text-anchor=\"middle\" fill=\"gray\">x</text>\n";
      continue;
    }
    s << "<circle cx=\"" << x(i) << "\" cy=\"" << ym(e.mass_g) << "\" r=\"4\" fill=\"" << (e.feasible ? "#1f77b4" : "none")
      << "\" stroke=\"#1f77b4\"/>\n"
      << "<rect x=\"" << x(i) - 3 << "\" y=\"" << ys(e.min_safety_factor) - 3 << "\" width=\"6\" height=\"6\" fill=\"#d62728\"/>\n";
  }
  s << "<text x=\"" << L + 8 << "\" y=\"" << T + 12 << "\">filled circle: feasible, open: infeasible, x: invalid geometry</text>\n</svg>\n";
  return s.str();
}

void write_optimization_outputs(const std::filesystem::path& outdir, const std::filesystem::path& scan,
                                const DesignConfig& config, const OptimizationResult& r) {
  namespace fs = std::filesystem;
  const fs::path best = outdir / "best";
  std::error_code ec;
  fs::create_directories(best, ec);
  if (ec) throw std::runtime_error("cannot create '" + best.string() + "': " + ec.message());
  const DesignConfig best_config = [&] {
    DesignConfig c = config;
    c.ventilation.hole_diameter_mm = r.optimum_full.variables.hole_diameter_mm;
    c.ventilation.holes_per_row = r.optimum_full.variables.holes_per_row;
    c.solid.thickness_mm = r.optimum_full.variables.thickness_mm;
    return c;
  }();
  const bool have_design = r.optimum_full.valid_geometry;
  if (have_design) {
    write_design_outputs(best, scan, best_config, r.best_design, false);
    SolidAnalysis a;
    a.fea = r.best_fea;
    a.surface_triangles = r.best_design.fea_model.mesh.triangles.size();
    a.solid_volume_mm3 = r.best_design.fea_model.report.volume_mm3;
    write_analysis_outputs(best, best / "fea_model.stl", paper_analysis_spec(best_config, r.best_design),
                           a, false);
  }
  const std::string opt = optimum_json(config, r), csv = history_csv(r),
                    svg = history_svg(r, config.optimize.min_safety_factor);
  geometry::write_file_atomic(outdir / "optimum.json", [&](std::ostream& o) { o << opt << '\n'; });
  geometry::write_file_atomic(outdir / "history.csv", [&](std::ostream& o) { o << csv; });
  geometry::write_file_atomic(outdir / "history.svg", [&](std::ostream& o) { o << svg; });
  const std::vector<std::string> pictures = have_design ? render_design_stress(best, r.best_design) : std::vector<std::string>{};

  // ---- the report ----
  const DesignEvaluation& s0 = r.start_full;
  const DesignEvaluation& s1 = r.optimum_full;
  const fem::AnalysisResult& fea = r.best_fea;
  std::ostringstream md;
  md << "# orthocast stress and safety report\n\n";
  md << "All lengths mm, stresses MPa, forces N, masses g. Generated by orthocast 0.1.0 from `" << scan.filename().string()
     << "`.\n\n";
  md << "## Result\n\n";
  if (r.found_feasible) {
    md << "The lightest safe design found weighs **" << f(s1.mass_g, 1) << " g** (" << best_config.material.name
       << "), against " << f(s0.mass_g, 1) << " g for the start design and about 1000 g for a traditional plaster cast ("
       << f(100.0 * s1.mass_g / 1000.0, 0) << " % of it).\n\n";
    if (!s0.feasible)
      md << "The start design is **not safe** at the full mesh (" << s0.binding << ": safety factor " << f(s0.min_safety_factor)
         << ", displacement " << f(s0.max_displacement_mm, 3) << " mm), so the optimum may be heavier than the start.\n\n";
    else if (s1.mass_g >= s0.mass_g - 1e-9)
      md << "No lighter safe design was found: the start design is already the lightest safe one the search saw.\n\n";
  }
  else
    md << "**No design within the variable ranges meets the constraints at the full mesh size.** The closest design "
       << "is reported below; it is not safe to use. Binding constraint: " << s1.binding << ".\n\n";
  md << "| | start | " << (r.found_feasible ? "optimum" : "closest design") << " |\n|---|---|---|\n";
  auto row = [&](const std::string& name, const std::string& a, const std::string& b) { md << "| " << name << " | " << a << " | " << b << " |\n"; };
  row("hole diameter (mm)", f(s0.variables.hole_diameter_mm), f(s1.variables.hole_diameter_mm));
  row("holes per row", std::to_string(s0.variables.holes_per_row), std::to_string(s1.variables.holes_per_row));
  row("wall thickness (mm)", f(s0.variables.thickness_mm), f(s1.variables.thickness_mm));
  row("mass (g)", f(s0.mass_g, 1), f(s1.mass_g, 1));
  row("max von Mises, Gauss points (MPa)", f(s0.max_von_mises_mpa), f(s1.max_von_mises_mpa));
  row("max von Mises, " + f(config.fea.stress_average_radius_mm) + " mm ball average (MPa)", f(s0.max_von_mises_averaged_mpa),
      f(s1.max_von_mises_averaged_mpa));
  row("max displacement (mm)", f(s0.max_displacement_mm, 3), f(s1.max_displacement_mm, 3));
  row("min safety factor (" + fem::safety_basis_description(config.fea.safety_factor_basis, config.fea.stress_average_radius_mm) + ")",
      f(s0.min_safety_factor), f(s1.min_safety_factor));
  row("feasible at the full mesh", s0.feasible ? "yes" : "no", s1.feasible ? "yes" : "no");
  md << "\nConstraints: safety factor >= " << f(config.optimize.min_safety_factor) << ", max displacement <= "
     << f(config.optimize.max_displacement_mm) << " mm (the paper's allowable), ligaments >= "
     << f(config.ventilation.min_ligament_mm) << " mm.\n\n";
  md << "## Load case\n\n";
  md << "- " << f(config.load.pressure_mpa) << " MPa on the outer surface in rings " << f(config.load.ring_mm)
     << " mm wide around the edges of " << (config.load.holes < 0 ? std::string("all") : std::to_string(config.load.holes))
     << " hole(s) (the paper: \"a 3 MPa pressure applied on areas near ventilated holes\"; it does not give the area)\n";
  if (have_design)
    md << "- loaded area " << f(r.best_design.load.loaded_area_mm2, 1) << " mm2, total force (pressure x area) "
       << f(r.best_design.load.total_force_n, 1) << " N; the two end rims fixed (" << r.best_design.load.fixed_triangles.size()
       << " triangles, the paper's Velcro-strapped opening edges)\n";
  md << "- material " << config.material.name << ": E " << f(config.material.E_mpa, 0) << " MPa, nu " << f(config.material.nu)
     << ", yield " << f(config.material.yield_mpa, 1) << " MPa, density " << f(config.material.density_g_cm3) << " g/cm3\n\n";
  if (have_design) {
    md << "## Where the stress is highest\n\n";
    md << "- max von Mises " << f(fea.max_von_mises_gauss_mpa) << " MPa at the Gauss points"
       << (config.fea.safety_factor_basis == fem::SafetyBasis::gauss_peak ? " (the safety-factor basis)" : "") << " at ("
       << f(fea.max_von_mises_gauss_at.x(), 1) << ", " << f(fea.max_von_mises_gauss_at.y(), 1) << ", "
       << f(fea.max_von_mises_gauss_at.z(), 1) << "); " << f(fea.max_von_mises_nodal_mpa) << " MPa averaged at the nodes; "
       << f(fea.max_von_mises_averaged_mpa) << " MPa averaged over a " << f(config.fea.stress_average_radius_mm) << " mm ball"
       << (config.fea.safety_factor_basis == fem::SafetyBasis::ball_average ? " (the safety-factor basis)" : "")
       << " (converges under mesh refinement, the "
       << "pointwise peak does not: validation/README.md)\n";
    md << "- max displacement " << f(fea.max_displacement_mm, 3) << " mm at (" << f(fea.max_displacement_at.x(), 1) << ", "
       << f(fea.max_displacement_at.y(), 1) << ", " << f(fea.max_displacement_at.z(), 1) << ")\n\n";
    for (const std::string& p : pictures) md << "![von Mises stress](best/" << p << ")\n\n";
    if (pictures.empty()) md << "(No stress pictures: f3d and xvfb-run are not installed; best/fea.vtu opens in ParaView.)\n\n";
    md << "## Mesh and convergence\n\n";
    md << "- full mesh: " << fea.mesh.nodes.size() << " nodes, " << fea.mesh.element_count()
       << " quadratic tetrahedra (C3D10), " << fea.solution.dofs << " dofs; TetGen `" << fea.meshing.switches
       << "`; equilibrium error " << std::scientific << std::setprecision(1) << fea.solution.equilibrium_error
       << std::defaultfloat << "\n";
    md << "- search mesh: surface edge " << f(config.optimize.coarse_max_edge_mm) << " mm; full mesh: "
       << f(config.remesh.target_edge_mm) << " mm. Coarse vs full at the optimum: safety factor "
       << f(r.optimum_coarse.min_safety_factor) << " vs " << f(s1.min_safety_factor) << ", displacement "
       << f(r.optimum_coarse.max_displacement_mm, 3) << " vs " << f(s1.max_displacement_mm, 3) << " mm\n\n";
  }
  md << "## Search\n\n";
  md << "- " << r.algorithm << " on hole diameter [" << f(config.optimize.hole_diameter_mm[0]) << ", "
     << f(config.optimize.hole_diameter_mm[1]) << "] mm, holes per row [" << config.optimize.holes_per_row[0] << ", "
     << config.optimize.holes_per_row[1] << "] (rounded), thickness [" << f(config.optimize.thickness_mm[0]) << ", "
     << f(config.optimize.thickness_mm[1]) << "] mm\n";
  md << "- " << r.evaluations << " evaluations, stop: " << r.stop_reason << ", wall time " << f(r.wall_s, 0) << " s\n";
  md << "- the coarse search mesh resolves the stress at the hole edges less sharply than the full mesh (start: "
     << f(r.start_coarse.max_von_mises_mpa) << " MPa coarse vs " << f(s0.max_von_mises_mpa)
     << " MPa full); coarse-feasible designs are therefore re-checked at the full mesh, lightest first\n\n";
  md << "![mass and safety factor over the evaluations](history.svg)\n";
  const std::string report = md.str();
  geometry::write_file_atomic(outdir / "report.md", [&](std::ostream& o) { o << report; });
  const std::string html = markdown_to_html(report, outdir);
  geometry::write_file_atomic(outdir / "report.html", [&](std::ostream& o) { o << html; });
}

void write_analysis_report(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                           const fem::AnalysisSpec& spec, const SolidAnalysis& a) {
  const fem::AnalysisResult& r = a.fea;
  const fem::ElasticSolution& sol = r.solution;
  const std::vector<std::string> pictures = render_solid_stress(outdir, r.mesh, r.max_von_mises_gauss_at);
  double total_force = 0;
  for (const fem::PressureFace& pf : r.load.pressure) {
    const auto& x = r.mesh.nodes;
    const auto& v = pf.face.nodes;
    total_force += std::abs(pf.pressure_mpa) * 0.5 * (x[v[1]] - x[v[0]]).cross(x[v[2]] - x[v[0]]).norm();
  }
  std::ostringstream md;
  md << "# orthocast stress and safety report\n\n";
  md << "All lengths mm, stresses MPa, forces N, masses g. Analysis of `" << solid.filename().string()
     << "` by orthocast 0.1.0.\n\n";
  md << "## Result\n\n";
  md << "| quantity | value |\n|---|---|\n";
  md << "| max von Mises, Gauss points (MPa) | " << f(r.max_von_mises_gauss_mpa) << " at (" << f(r.max_von_mises_gauss_at.x(), 1)
     << ", " << f(r.max_von_mises_gauss_at.y(), 1) << ", " << f(r.max_von_mises_gauss_at.z(), 1) << ") |\n";
  md << "| max von Mises, nodal average (MPa) | " << f(r.max_von_mises_nodal_mpa) << " |\n";
  md << "| max von Mises, averaged over a " << f(spec.stress_average_radius_mm) << " mm ball (MPa) | "
     << f(r.max_von_mises_averaged_mpa) << " at (" << f(r.max_von_mises_averaged_at.x(), 1) << ", "
     << f(r.max_von_mises_averaged_at.y(), 1) << ", " << f(r.max_von_mises_averaged_at.z(), 1)
     << ") (mesh-independent; the pointwise peak grows as the mesh is refined at a sharp edge) |\n";
  md << "| max displacement (mm) | " << f(r.max_displacement_mm, 3) << " at (" << f(r.max_displacement_at.x(), 1) << ", "
     << f(r.max_displacement_at.y(), 1) << ", " << f(r.max_displacement_at.z(), 1) << ") |\n";
  md << "| min safety factor (" << fem::safety_basis_description(spec.safety_factor_basis, spec.stress_average_radius_mm)
     << ") | " << f(r.min_safety_factor) << " |\n";
  md << "| mass (g) | " << f(a.solid_volume_mm3 * spec.material.density_g_cm3 / 1000.0, 1) << " (about 1000 g for a plaster cast) |\n\n";
  md << "## Load case\n\n";
  md << "- loaded area " << f(r.loaded_area_mm2, 1) << " mm2, total force (pressure x area) " << f(total_force, 1)
     << " N, net applied force " << f(sol.applied_force.norm(), 1) << " N; fixed area " << f(r.fixed_area_mm2, 1) << " mm2\n";
  md << "- material " << spec.material.name << ": E " << f(spec.material.E_mpa, 0) << " MPa, nu " << f(spec.material.nu)
     << ", yield " << f(spec.material.yield_mpa, 1) << " MPa\n\n";
  for (const std::string& p : pictures) md << "![von Mises stress](" << p << ")\n\n";
  if (pictures.empty()) md << "(No stress pictures: f3d and xvfb-run are not installed; fea.vtu opens in ParaView.)\n\n";
  md << "## Mesh\n\n";
  md << "- " << r.mesh.nodes.size() << " nodes, " << r.mesh.element_count() << " "
     << (r.mesh.nodes_per_element == 10 ? "quadratic (C3D10)" : "linear (C3D4)") << " tetrahedra, " << sol.dofs
     << " dofs; TetGen `" << r.meshing.switches << "`, refine " << spec.mesh.refine_levels << "\n";
  md << "- solver " << sol.solver << ", relative residual " << std::scientific << std::setprecision(1) << sol.relative_residual
     << ", equilibrium error " << sol.equilibrium_error << std::defaultfloat << "\n";
  const std::string report = md.str();
  geometry::write_file_atomic(outdir / "report.md", [&](std::ostream& o) { o << report; });
  const std::string html = markdown_to_html(report, outdir);
  geometry::write_file_atomic(outdir / "report.html", [&](std::ostream& o) { o << html; });
}

}  // namespace orthocast::optimize
