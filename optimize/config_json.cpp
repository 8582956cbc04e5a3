#include "optimize/config_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace orthocast::optimize {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

JsonReader::JsonReader(const nlohmann::json& object, std::string path) : object_(object), path_(std::move(path)) {
  if (!object_.is_object())
    throw std::invalid_argument((path_.empty() ? std::string("the config") : "'" + path_ + "'") +
                                " must be a JSON object {...}");
}

void JsonReader::allow_only(std::initializer_list<const char*> allowed) const {
  for (const auto& [key, unused] : object_.items()) {
    bool ok = false;
    for (const char* a : allowed) ok |= key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw std::invalid_argument("unknown key '" + key_path(key.c_str()) + "'; allowed here: " + list);
    }
  }
}

const nlohmann::json& JsonReader::at(const char* key) const { return object_.at(key); }

void JsonReader::number(const char* key, double& value, double lo, double hi, bool open_lo) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_number()) throw std::invalid_argument("'" + key_path(key) + "' must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || (open_lo ? x <= lo : x < lo) || x > hi)
    throw std::invalid_argument("'" + key_path(key) + "' = " + num(x) + " is out of range; it must be " +
                                (open_lo ? "> " : ">= ") + num(lo) + " and <= " + num(hi));
  value = x;
}

void JsonReader::integer(const char* key, int& value, int lo, int hi) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_number_integer()) throw std::invalid_argument("'" + key_path(key) + "' must be a whole number");
  const long long x = v.get<long long>();
  if (x < lo || x > hi)
    throw std::invalid_argument("'" + key_path(key) + "' = " + std::to_string(x) + " is out of range [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  value = static_cast<int>(x);
}

void JsonReader::boolean(const char* key, bool& value) const {
  if (!has(key)) return;
  if (!object_.at(key).is_boolean()) throw std::invalid_argument("'" + key_path(key) + "' must be true or false");
  value = object_.at(key).get<bool>();
}

void JsonReader::string(const char* key, std::string& value) const {
  if (!has(key)) return;
  if (!object_.at(key).is_string()) throw std::invalid_argument("'" + key_path(key) + "' must be a string");
  value = object_.at(key).get<std::string>();
}

void JsonReader::vec3(const char* key, geometry::Vec3& value, bool nonzero) const {
  if (!has(key)) return;
  const auto& v = object_.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw std::invalid_argument("'" + key_path(key) + "' must be an array of three numbers [x, y, z]");
  geometry::Vec3 x(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!x.allFinite()) throw std::invalid_argument("'" + key_path(key) + "' has a non-finite component");
  if (nonzero && x.norm() < 1e-12) throw std::invalid_argument("'" + key_path(key) + "' must not be the zero vector");
  value = x;
}

JsonReader JsonReader::child(const char* key) const { return JsonReader(object_.at(key), key_path(key)); }

DesignConfig design_config_from_json(const nlohmann::json& j) {
  DesignConfig c;
  const JsonReader root(j, "");
  root.allow_only({"units", "clip", "centerline", "fine_clip", "flare", "remesh", "marker", "margin_mm", "ventilation",
                   "gap", "solid", "material", "load", "fea", "optimize"});
  root.string("units", c.units);
  c.unit_scale_to_mm();  // validates the unit name

  if (!root.has("clip"))
    throw std::invalid_argument("'clip' is required: two planes [{\"point\": [x,y,z], \"normal\": [x,y,z]}, {...}] "
                                "with normals pointing into the part to keep");
  const auto& clip = root.at("clip");
  if (!clip.is_array() || clip.size() != 2)
    throw std::invalid_argument("'clip' must be an array of exactly two planes {\"point\": [...], \"normal\": [...]}");
  for (std::size_t i = 0; i < 2; ++i) {
    const JsonReader plane(clip[i], "clip[" + std::to_string(i) + "]");
    plane.allow_only({"point", "normal"});
    if (!plane.has("point") || !plane.has("normal"))
      throw std::invalid_argument("'clip[" + std::to_string(i) + "]' needs both \"point\" and \"normal\"");
    plane.vec3("point", c.clip[i].point);
    plane.vec3("normal", c.clip[i].normal, true);
    c.clip[i].normal.normalize();
  }
  if (c.clip[0].normal.dot(c.clip[1].normal) > -0.2 || c.clip[0].signed_distance(c.clip[1].point) <= 0 ||
      c.clip[1].signed_distance(c.clip[0].point) <= 0)
    throw std::invalid_argument("the two clip planes must face each other: each normal points from its plane "
                                "towards the other plane's point");

  if (root.has("centerline")) {
    const JsonReader r = root.child("centerline");
    r.allow_only({"max_surface_points", "spacing_mm", "smoothing_iterations", "smoothing_factor"});
    r.integer("max_surface_points", c.centerline.max_surface_points, 1000, 2000000);
    r.number("spacing_mm", c.centerline.spacing_mm, 0.05, 20.0);
    r.integer("smoothing_iterations", c.centerline.smoothing_iterations, 0, 100000);
    r.number("smoothing_factor", c.centerline.smoothing_factor, 0.0, 1.0, true);
  }
  if (root.has("fine_clip")) {
    const JsonReader r = root.child("fine_clip");
    r.allow_only({"tangent_points"});
    r.integer("tangent_points", c.fine_clip.tangent_points, 1, 100);
  }
  if (root.has("flare")) {
    const JsonReader r = root.child("flare");
    r.allow_only({"band_mm", "max_coefficient"});
    r.number("band_mm", c.flare.band_mm, 0.0, 100.0, true);
    r.number("max_coefficient", c.flare.max_coefficient, 1.0, 2.0);
  }
  if (root.has("remesh")) {
    const JsonReader r = root.child("remesh");
    r.allow_only({"target_edge_mm", "iterations"});
    r.number("target_edge_mm", c.remesh.target_edge_mm, 0.05, 20.0);
    r.integer("iterations", c.remesh.iterations, 1, 50);
  }
  if (root.has("marker")) {
    geometry::Vec3 m;
    root.vec3("marker", m);
    c.marker = m;
  }
  if (root.has("margin_mm")) {
    const auto& m = root.at("margin_mm");
    if (!m.is_array() || m.size() != 2 || !m[0].is_number() || !m[1].is_number() || m[0].get<double>() < 0 ||
        m[1].get<double>() < 0)
      throw std::invalid_argument("'margin_mm' must be two lengths >= 0 [first end, second end], mm");
    c.margin_mm = {m[0].get<double>(), m[1].get<double>()};
  }
  if (root.has("ventilation")) {
    const JsonReader r = root.child("ventilation");
    r.allow_only({"enabled", "hole_diameter_mm", "holes_per_row", "row_spacing_mm", "blank_angle_deg", "min_ligament_mm"});
    auto& v = c.ventilation;
    r.boolean("enabled", v.enabled);
    r.number("hole_diameter_mm", v.hole_diameter_mm, 0.0, 50.0, true);
    r.integer("holes_per_row", v.holes_per_row, 2, 200);
    r.number("row_spacing_mm", v.row_spacing_mm, 0.0, 500.0, true);
    r.number("blank_angle_deg", v.blank_angle_deg, 0.0, 179.999);
    r.number("min_ligament_mm", v.min_ligament_mm, 0.0, 50.0);
  }
  if (root.has("gap")) {
    const JsonReader r = root.child("gap");
    r.allow_only({"enabled", "width_mm"});
    r.boolean("enabled", c.gap.enabled);
    r.number("width_mm", c.gap.width_mm, 0.0, 50.0, true);
  }
  if (root.has("load")) {
    const JsonReader r = root.child("load");
    r.allow_only({"pressure_mpa", "ring_mm", "holes", "center"});
    r.number("pressure_mpa", c.load.pressure_mpa, -1e4, 1e4);
    r.number("ring_mm", c.load.ring_mm, 0.0, 100.0, true);
    if (r.has("holes")) {
      const auto& h = r.at("holes");
      if (h.is_string() && h.get<std::string>() == "all")
        c.load.holes = -1;
      else if (h.is_number_integer() && h.get<int>() >= 1)
        c.load.holes = h.get<int>();
      else
        throw std::invalid_argument("'load.holes' must be \"all\" or a whole number >= 1");
    }
    if (r.has("center")) {
      geometry::Vec3 p;
      r.vec3("center", p);
      c.load.center = p;
    }
  }
  if (root.has("fea")) {
    const JsonReader r = root.child("fea");
    r.allow_only({"max_edge_mm", "surface", "hole_edge_mm", "safety_factor_basis", "stress_average_radius_mm"});
    std::string basis = fem::safety_basis_name(c.fea.safety_factor_basis);
    r.string("safety_factor_basis", basis);
    c.fea.safety_factor_basis = parse_safety_basis(basis, "fea.safety_factor_basis");
    r.number("stress_average_radius_mm", c.fea.stress_average_radius_mm, 0.01, 100.0);
    r.number("max_edge_mm", c.fea.max_edge_mm, 0.05, 50.0);
    std::string surface = c.fea.refine_surface ? "refine" : "keep";
    r.string("surface", surface);
    c.fea.refine_surface = parse_refine_surface(surface, "fea.surface");
    r.number("hole_edge_mm", c.fea.hole_edge_mm, 0.0, 50.0);
    if (c.fea.hole_edge_mm > 0 && !c.fea.refine_surface)
      throw std::invalid_argument("'fea.hole_edge_mm' needs \"surface\": \"refine\" (kept surface triangles cannot get "
                                  "finer at the holes)");
  }
  if (root.has("optimize")) {
    const JsonReader r = root.child("optimize");
    r.allow_only({"variables", "min_safety_factor", "max_displacement_mm", "max_evaluations", "time_limit_s",
                  "coarse_max_edge_mm"});
    auto& o = c.optimize;
    if (r.has("variables")) {
      const JsonReader v = r.child("variables");
      v.allow_only({"hole_diameter_mm", "holes_per_row", "thickness_mm"});
      auto range = [&](const char* key, double lo_limit, double hi_limit, double& lo, double& hi, bool integer) {
        if (!v.has(key)) return;
        const auto& a = v.at(key);
        if (!a.is_array() || a.size() != 2 || !a[0].is_number() || !a[1].is_number() ||
            (integer && (!a[0].is_number_integer() || !a[1].is_number_integer())))
          throw std::invalid_argument("'optimize.variables." + std::string(key) + "' must be a range [min, max]" +
                                      (integer ? " of whole numbers" : ""));
        lo = a[0].get<double>(), hi = a[1].get<double>();
        if (!(lo < hi))
          throw std::invalid_argument("'optimize.variables." + std::string(key) + "' is an empty range: min must be below max");
        if (lo < lo_limit || hi > hi_limit)
          throw std::invalid_argument("'optimize.variables." + std::string(key) + "' must lie within [" + num(lo_limit) +
                                      ", " + num(hi_limit) + "]");
      };
      range("hole_diameter_mm", 0.1, 50, o.hole_diameter_mm[0], o.hole_diameter_mm[1], false);
      double mlo = o.holes_per_row[0], mhi = o.holes_per_row[1];
      range("holes_per_row", 2, 200, mlo, mhi, true);
      o.holes_per_row = {static_cast<int>(mlo), static_cast<int>(mhi)};
      range("thickness_mm", 0.1, 30, o.thickness_mm[0], o.thickness_mm[1], false);
    }
    r.number("min_safety_factor", o.min_safety_factor, 0.0, 1e3, true);
    r.number("max_displacement_mm", o.max_displacement_mm, 0.0, 1e3, true);
    r.integer("max_evaluations", o.max_evaluations, 1, 100000);
    r.number("time_limit_s", o.time_limit_s, 0.0, 1e7, true);
    r.number("coarse_max_edge_mm", o.coarse_max_edge_mm, 0.1, 20.0);
  }
  if (root.has("solid")) {
    const JsonReader r = root.child("solid");
    r.allow_only({"thickness_mm", "step_mm", "smoothing_iterations"});
    r.number("thickness_mm", c.solid.thickness_mm, 0.0, 30.0, true);
    r.number("step_mm", c.solid.step_mm, 0.0, 30.0, true);
    r.integer("smoothing_iterations", c.solid.smoothing_iterations, 0, 100);
  }
  if (root.has("material")) read_material(root.child("material"), c.material);
  fem::validate(c.material);
  return c;
}

void read_material(const JsonReader& r, fem::Material& m) {
  r.allow_only({"name", "density_g_cm3", "E_mpa", "nu", "yield_mpa"});
  r.string("name", m.name);
  r.number("density_g_cm3", m.density_g_cm3, 0.0, 30.0, true);
  r.number("E_mpa", m.E_mpa, 0.0, 1e6, true);
  r.number("nu", m.nu, -0.999, 0.499);
  r.number("yield_mpa", m.yield_mpa, 0.0, 1e5, true);
  fem::validate(m);
}

bool parse_refine_surface(const std::string& name, const std::string& key) {
  if (name == "keep") return false;
  if (name == "refine") return true;
  throw std::invalid_argument("'" + key + "' must be \"keep\" (the solid's triangles are the FE boundary faces) or "
                              "\"refine\" (TetGen splits them in their planes to reach max_edge_mm)");
}

fem::SafetyBasis parse_safety_basis(const std::string& name, const std::string& key) {
  if (name == "gauss_peak") return fem::SafetyBasis::gauss_peak;
  if (name == "ball_average") return fem::SafetyBasis::ball_average;
  throw std::invalid_argument("'" + key + "' must be \"gauss_peak\" (max von Mises at the Gauss points, the paper's) or "
                              "\"ball_average\" (von Mises averaged over a small ball: mesh-independent)");
}

nlohmann::json to_json(const fem::Material& m) {
  return {{"name", m.name}, {"density_g_cm3", m.density_g_cm3}, {"E_mpa", m.E_mpa}, {"nu", m.nu}, {"yield_mpa", m.yield_mpa}};
}

std::string read_text_file(const std::filesystem::path& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(std::string(what) + " file '" + path.string() + "' cannot be read; check the path");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json to_json(const geometry::Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json to_json(const geometry::Plane& p) {
  return {{"point", to_json(p.point)}, {"normal", to_json(p.normal)}};
}

nlohmann::json to_json(const DesignConfig& c) {
  nlohmann::json j;
  j["units"] = c.units;
  j["clip"] = nlohmann::json::array({to_json(c.clip[0]), to_json(c.clip[1])});
  j["centerline"] = {{"max_surface_points", c.centerline.max_surface_points},
                     {"spacing_mm", c.centerline.spacing_mm},
                     {"smoothing_iterations", c.centerline.smoothing_iterations},
                     {"smoothing_factor", c.centerline.smoothing_factor}};
  j["fine_clip"] = {{"tangent_points", c.fine_clip.tangent_points}};
  j["flare"] = {{"band_mm", c.flare.band_mm}, {"max_coefficient", c.flare.max_coefficient}};
  j["remesh"] = {{"target_edge_mm", c.remesh.target_edge_mm}, {"iterations", c.remesh.iterations}};
  if (c.marker) j["marker"] = to_json(*c.marker);
  j["margin_mm"] = {c.margin_mm[0], c.margin_mm[1]};
  j["ventilation"] = {{"enabled", c.ventilation.enabled},
                      {"hole_diameter_mm", c.ventilation.hole_diameter_mm},
                      {"holes_per_row", c.ventilation.holes_per_row},
                      {"row_spacing_mm", c.ventilation.row_spacing_mm},
                      {"blank_angle_deg", c.ventilation.blank_angle_deg},
                      {"min_ligament_mm", c.ventilation.min_ligament_mm}};
  j["gap"] = {{"enabled", c.gap.enabled}, {"width_mm", c.gap.width_mm}};
  j["load"] = {{"pressure_mpa", c.load.pressure_mpa}, {"ring_mm", c.load.ring_mm}};
  if (c.load.holes < 0)
    j["load"]["holes"] = "all";
  else
    j["load"]["holes"] = c.load.holes;
  if (c.load.center) j["load"]["center"] = to_json(*c.load.center);
  j["fea"] = {{"max_edge_mm", c.fea.max_edge_mm}, {"surface", c.fea.refine_surface ? "refine" : "keep"},
              {"hole_edge_mm", c.fea.hole_edge_mm}, {"safety_factor_basis", fem::safety_basis_name(c.fea.safety_factor_basis)},
              {"stress_average_radius_mm", c.fea.stress_average_radius_mm}};
  const auto& o = c.optimize;
  j["optimize"] = {{"variables",
                    {{"hole_diameter_mm", {o.hole_diameter_mm[0], o.hole_diameter_mm[1]}},
                     {"holes_per_row", {o.holes_per_row[0], o.holes_per_row[1]}},
                     {"thickness_mm", {o.thickness_mm[0], o.thickness_mm[1]}}}},
                   {"min_safety_factor", o.min_safety_factor},
                   {"max_displacement_mm", o.max_displacement_mm},
                   {"max_evaluations", o.max_evaluations},
                   {"time_limit_s", o.time_limit_s},
                   {"coarse_max_edge_mm", o.coarse_max_edge_mm}};
  j["solid"] = {{"thickness_mm", c.solid.thickness_mm},
                {"step_mm", c.solid.step_mm},
                {"smoothing_iterations", c.solid.smoothing_iterations}};
  j["material"] = to_json(c.material);
  return j;
}

}  // namespace orthocast::optimize
