#include "optimize/analysis.hpp"

#include "fem/results_io.hpp"
#include "geometry/mesh_checks.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/scan_import.hpp"
#include "optimize/config_json.hpp"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

fem::Selector parse_selector(const nlohmann::json& j, const std::string& path) {
  const JsonReader r(j, path);
  fem::Selector s;
  s.label = path;
  r.number("tolerance_mm", s.tolerance_mm, 0.0, 1e3);
  if (r.has("plane")) {
    r.allow_only({"plane", "tolerance_mm"});
    const JsonReader p = r.child("plane");
    p.allow_only({"point", "normal"});
    s.kind = fem::Selector::Kind::plane;
    p.vec3("point", s.point);
    p.vec3("normal", s.direction, true);
  } else if (r.has("cylinder")) {
    r.allow_only({"cylinder", "tolerance_mm"});
    const JsonReader c = r.child("cylinder");
    c.allow_only({"point", "axis", "radius_mm"});
    s.kind = fem::Selector::Kind::cylinder;
    c.vec3("point", s.point);
    c.vec3("axis", s.direction, true);
    c.number("radius_mm", s.radius_mm, 0.0, 1e5, true);
  } else if (r.has("sphere")) {
    r.allow_only({"sphere"});
    const JsonReader c = r.child("sphere");
    c.allow_only({"center", "radius_mm"});
    s.kind = fem::Selector::Kind::sphere;
    c.vec3("center", s.point);
    c.number("radius_mm", s.radius_mm, 0.0, 1e5, true);
  } else if (r.has("box")) {
    r.allow_only({"box"});
    const JsonReader b = r.child("box");
    b.allow_only({"min", "max"});
    s.kind = fem::Selector::Kind::box;
    b.vec3("min", s.box_min);
    b.vec3("max", s.box_max);
  } else if (r.has("triangles")) {
    r.allow_only({"triangles"});
    s.kind = fem::Selector::Kind::triangles;
    for (const auto& t : r.at("triangles")) {
      if (!t.is_number_integer()) throw std::invalid_argument("'" + path + ".triangles' must hold triangle indices");
      s.triangles.push_back(t.get<int>());
    }
  } else if (r.has("any")) {
    r.allow_only({"any"});
    s.kind = fem::Selector::Kind::any;
    const auto& list = r.at("any");
    if (!list.is_array()) throw std::invalid_argument("'" + path + ".any' must be an array of selectors");
    for (std::size_t i = 0; i < list.size(); ++i) s.any.push_back(parse_selector(list[i], path + ".any[" + std::to_string(i) + "]"));
  } else {
    throw std::invalid_argument("'" + path + "' must be one of {\"plane\"}, {\"cylinder\"}, {\"sphere\"}, {\"box\"}, "
                                "{\"triangles\"}, {\"any\"}");
  }
  return s;
}

std::vector<fem::Selector> parse_selectors(const JsonReader& root, const char* key) {
  std::vector<fem::Selector> out;
  if (!root.has(key)) return out;
  const auto& list = root.at(key);
  if (!list.is_array()) throw std::invalid_argument(std::string("'") + key + "' must be an array of selectors");
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(parse_selector(list[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

nlohmann::json vec(const fem::Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

double peak_memory_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  return std::max(ru.ru_maxrss, children.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace

fem::AnalysisSpec parse_analysis_spec(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(std::string("load case is not valid JSON: ") + e.what());
  }
  const JsonReader root(j, "");
  root.allow_only({"units", "material", "mesh", "stress", "fixed", "roller", "pressure", "probes"});
  std::string units = "mm";
  root.string("units", units);
  if (units != "mm") throw std::invalid_argument("load-case 'units' must be \"mm\" (lengths mm, pressures MPa)");
  fem::AnalysisSpec spec;
  if (root.has("material")) read_material(root.child("material"), spec.material);
  if (root.has("mesh")) {
    const JsonReader r = root.child("mesh");
    r.allow_only({"max_edge_mm", "radius_edge", "element", "refine", "surface", "local"});
    r.integer("refine", spec.mesh.refine_levels, 0, 3);
    r.number("max_edge_mm", spec.mesh.max_edge_mm, 0.01, 100.0);
    r.number("radius_edge", spec.mesh.radius_edge, 1.05, 10.0);
    std::string surface = spec.mesh.keep_surface ? "keep" : "refine";
    r.string("surface", surface);
    spec.mesh.keep_surface = !parse_refine_surface(surface, "mesh.surface");
    if (r.has("local")) {
      const auto& list = r.at("local");
      if (!list.is_array()) throw std::invalid_argument("'mesh.local' must be an array of {\"faces\": SELECTOR, \"max_edge_mm\": h}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string path = "mesh.local[" + std::to_string(i) + "]";
        const JsonReader l(list[i], path);
        l.allow_only({"faces", "max_edge_mm"});
        if (!l.has("faces") || !l.has("max_edge_mm"))
          throw std::invalid_argument("'" + path + "' needs \"faces\" and \"max_edge_mm\"");
        fem::LocalSize local;
        l.number("max_edge_mm", local.max_edge_mm, 0.01, 100.0);
        local.faces = parse_selector(l.at("faces"), path + ".faces");
        spec.local_size.push_back(local);
      }
      if (!spec.local_size.empty() && spec.mesh.keep_surface)
        throw std::invalid_argument("'mesh.local' needs \"surface\": \"refine\" (with \"keep\" the surface triangles "
                                    "cannot get finer)");
    }
    std::string element = "quadratic";
    r.string("element", element);
    if (element != "quadratic" && element != "linear")
      throw std::invalid_argument("'mesh.element' must be \"quadratic\" (10-node tets) or \"linear\" (4-node)");
    spec.element_nodes = element == "quadratic" ? 10 : 4;
  }
  if (root.has("stress")) {
    const JsonReader r = root.child("stress");
    r.allow_only({"average_radius_mm", "safety_factor_basis"});
    r.number("average_radius_mm", spec.stress_average_radius_mm, 0.01, 100.0);
    std::string basis = fem::safety_basis_name(spec.safety_factor_basis);
    r.string("safety_factor_basis", basis);
    spec.safety_factor_basis = parse_safety_basis(basis, "stress.safety_factor_basis");
  }
  spec.fixed = parse_selectors(root, "fixed");
  spec.roller = parse_selectors(root, "roller");
  if (spec.fixed.empty() && spec.roller.empty())
    throw std::invalid_argument("the load case needs at least one \"fixed\" (or \"roller\") selector");
  if (root.has("pressure")) {
    const auto& list = root.at("pressure");
    if (!list.is_array()) throw std::invalid_argument("'pressure' must be an array of {\"mpa\": p, \"faces\": SELECTOR}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = "pressure[" + std::to_string(i) + "]";
      const JsonReader r(list[i], path);
      r.allow_only({"mpa", "faces"});
      fem::PressureLoad load;
      if (!r.has("mpa") || !r.has("faces")) throw std::invalid_argument("'" + path + "' needs \"mpa\" and \"faces\"");
      r.number("mpa", load.mpa, -1e4, 1e4);
      load.faces = parse_selector(r.at("faces"), path + ".faces");
      spec.pressure.push_back(load);
    }
  }
  if (root.has("probes")) {
    const auto& list = root.at("probes");
    if (!list.is_array()) throw std::invalid_argument("'probes' must be an array of points [x, y, z]");
    nlohmann::json holder = {{"p", nullptr}};
    for (std::size_t i = 0; i < list.size(); ++i) {
      holder["p"] = list[i];
      fem::Vec3 p;
      JsonReader(holder, "probes[" + std::to_string(i) + "]").vec3("p", p);
      spec.probes.push_back(p);
    }
  }
  return spec;
}

fem::AnalysisSpec load_analysis_spec(const std::filesystem::path& path) {
  return load_json_file<fem::AnalysisSpec>(path, "load case", parse_analysis_spec);
}

std::string analysis_spec_json(const fem::AnalysisSpec& spec) {
  std::function<nlohmann::json(const fem::Selector&)> sel = [&](const fem::Selector& s) -> nlohmann::json {
    using K = fem::Selector::Kind;
    switch (s.kind) {
      case K::plane: return {{"plane", {{"point", vec(s.point)}, {"normal", vec(s.direction)}}}, {"tolerance_mm", s.tolerance_mm}};
      case K::cylinder:
        return {{"cylinder", {{"point", vec(s.point)}, {"axis", vec(s.direction)}, {"radius_mm", s.radius_mm}}},
                {"tolerance_mm", s.tolerance_mm}};
      case K::sphere: return {{"sphere", {{"center", vec(s.point)}, {"radius_mm", s.radius_mm}}}};
      case K::box: return {{"box", {{"min", vec(s.box_min)}, {"max", vec(s.box_max)}}}};
      case K::triangles: return {{"triangles", s.triangles}};
      case K::any: {
        nlohmann::json list = nlohmann::json::array();
        for (const auto& sub : s.any) list.push_back(sel(sub));
        return {{"any", list}};
      }
    }
    return nullptr;
  };
  nlohmann::json j;
  j["units"] = "mm";
  j["material"] = to_json(spec.material);
  j["mesh"] = {{"max_edge_mm", spec.mesh.max_edge_mm}, {"radius_edge", spec.mesh.radius_edge},
               {"element", spec.element_nodes == 10 ? "quadratic" : "linear"}, {"refine", spec.mesh.refine_levels},
               {"surface", spec.mesh.keep_surface ? "keep" : "refine"}};
  j["mesh"]["local"] = nlohmann::json::array();
  for (const auto& l : spec.local_size) j["mesh"]["local"].push_back({{"faces", sel(l.faces)}, {"max_edge_mm", l.max_edge_mm}});
  j["stress"] = {{"average_radius_mm", spec.stress_average_radius_mm},
                 {"safety_factor_basis", fem::safety_basis_name(spec.safety_factor_basis)}};
  for (const char* key : {"fixed", "roller"}) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : std::string(key) == "fixed" ? spec.fixed : spec.roller) list.push_back(sel(s));
    j[key] = list;
  }
  j["pressure"] = nlohmann::json::array();
  for (const auto& p : spec.pressure) j["pressure"].push_back({{"mpa", p.mpa}, {"faces", sel(p.faces)}});
  j["probes"] = nlohmann::json::array();
  for (const auto& p : spec.probes) j["probes"].push_back(vec(p));
  return j.dump(2);
}

SolidAnalysis analyze_solid_file(const std::filesystem::path& path, const fem::AnalysisSpec& spec) {
  geometry::ImportParams params;
  params.min_extent_mm = 1.0;  // solids may be small test parts; a limb check does not apply
  const geometry::ImportedScan solid = geometry::import_scan(path, params);
  const geometry::SolidReport report = geometry::inspect_solid(solid.mesh);
  if (!report.closed)
    throw std::invalid_argument("'" + path.string() + "' is not a closed solid (it has open edges); pass a closed "
                                "mesh such as a cast's fea_model.stl");
  if (report.self_intersections > 0)
    throw std::invalid_argument("'" + path.string() + "' self-intersects (" + std::to_string(report.self_intersections) +
                                " triangle pairs); TetGen needs a clean surface - repair it first");
  std::vector<std::array<int, 3>> triangles(solid.mesh.triangles.begin(), solid.mesh.triangles.end());
  SolidAnalysis a;
  a.surface_triangles = triangles.size();
  a.solid_volume_mm3 = report.volume_mm3;
  a.fea = fem::analyze_surface(solid.mesh.vertices, triangles, spec);
  return a;
}

std::string fea_report_json(const std::filesystem::path& solid, const fem::AnalysisSpec& spec, const SolidAnalysis& a) {
  const fem::AnalysisResult& r = a.fea;
  const fem::ElasticSolution& s = r.solution;
  nlohmann::json j;
  j["orthocast"] = {{"version", "0.1.0"}, {"output", "analyze"}};
  j["units"] = {{"length", "mm"}, {"stress", "MPa"}, {"force", "N"}, {"area", "mm2"}, {"volume", "mm3"},
                {"time", "s"}, {"memory", "MiB"}};
  j["load_case"] = nlohmann::json::parse(analysis_spec_json(spec));
  j["solid"] = {{"file", solid.string()}, {"triangles", a.surface_triangles}, {"volume_mm3", a.solid_volume_mm3},
                {"tet_volume_mm3", fem::mesh_volume(r.mesh)}};
  j["mesh"] = {{"mesher", "TetGen " + r.meshing.switches}, {"nodes", r.mesh.nodes.size()},
               {"elements", r.mesh.element_count()},
               {"element_type", r.mesh.nodes_per_element == 10 ? "C3D10 (10-node tetrahedron)" : "C3D4 (4-node tetrahedron)"},
               {"gauss_points_per_element", s.gauss_points_per_element}, {"dofs", s.dofs}, {"free_dofs", s.free_dofs}};
  j["loads"] = {{"loaded_area_mm2", r.loaded_area_mm2}, {"fixed_area_mm2", r.fixed_area_mm2},
                {"pressure_faces", r.load.pressure.size()}, {"fixed_nodes", r.load.fixed_nodes.size()},
                {"roller_nodes", r.load.roller_nodes.size()}};
  j["results"] = {
      {"max_displacement_mm", r.max_displacement_mm},
      {"max_displacement_at", vec(r.max_displacement_at)},
      {"max_von_mises_gauss_mpa", r.max_von_mises_gauss_mpa},
      {"max_von_mises_gauss_at", vec(r.max_von_mises_gauss_at)},
      {"max_von_mises_nodal_mpa", r.max_von_mises_nodal_mpa},
      {"max_von_mises_nodal_at", vec(r.max_von_mises_nodal_at)},
      {"max_von_mises_averaged_mpa", r.max_von_mises_averaged_mpa},
      {"max_von_mises_averaged_at", vec(r.max_von_mises_averaged_at)},
      {"averaged_basis", "von Mises volume-averaged over the solid within stress.average_radius_mm of a Gauss point"},
      {"min_safety_factor", r.min_safety_factor},
      {"safety_factor_basis", fem::safety_basis_description(spec.safety_factor_basis, spec.stress_average_radius_mm)},
      {"compliance_nmm", s.compliance_nmm},
      {"applied_force_n", vec(s.applied_force)},
      {"applied_force_magnitude_n", s.applied_force.norm()},
      {"reaction_force_n", vec(s.reaction_force)},
      {"equilibrium_error", s.equilibrium_error},
      {"solver", s.solver},
      {"solver_relative_residual", s.relative_residual}};
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : r.probes)
    probes.push_back({{"point", vec(p.point)}, {"inside", p.inside}, {"displacement_mm", vec(p.displacement_mm)},
                      {"von_mises_mpa", p.von_mises_mpa}});
  j["probes"] = probes;
  j["timings_s"] = {{"mesh", r.mesh_s}, {"assemble", s.assemble_s}, {"solve", s.solve_s}, {"recover", s.recover_s},
                    {"total", r.total_s}};
  j["peak_memory_mib"] = peak_memory_mb();
  return j.dump(2);
}

void write_analysis_outputs(const std::filesystem::path& outdir, const std::filesystem::path& solid,
                            const fem::AnalysisSpec& spec, const SolidAnalysis& a, bool export_ccx) {
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + outdir.string() + "': " + ec.message());
  geometry::write_file_atomic(outdir / "fea.vtu", [&](std::ostream& out) {
    fem::write_vtu(out, a.fea.mesh, a.fea.solution, spec.material);
  });
  if (export_ccx)
    geometry::write_file_atomic(outdir / "model.inp", [&](std::ostream& out) {
      fem::write_calculix_deck(out, a.fea.mesh, spec.material, a.fea.load);
    });
  const std::string report = fea_report_json(solid, spec, a);
  geometry::write_file_atomic(outdir / "fea.json", [&](std::ostream& out) { out << report << '\n'; });
}

}  // namespace orthocast::optimize
