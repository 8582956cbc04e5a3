// The design config's schema: one table per section (key, type, range, echo), and the checks that span
// fields. The README's config table lists the same keys and ranges.
#include "optimize/config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {

double DesignConfig::unit_scale_to_mm() const {
  if (units == "mm") return 1.0;
  if (units == "cm") return 10.0;
  if (units == "m") return 1000.0;
  if (units == "in") return 25.4;
  throw std::invalid_argument("units must be one of mm, cm, m, in (got '" + units + "')");
}

geometry::ImportParams scan_import_params(const DesignConfig& config) {
  geometry::ImportParams params;
  params.unit_scale_to_mm = config.unit_scale_to_mm();
  const auto in_mm = [&](const geometry::Plane& p) {
    return geometry::Plane{p.point * params.unit_scale_to_mm, p.normal};
  };
  params.region =
      geometry::ScanRegion{in_mm(config.clip[0]), in_mm(config.clip[1]), config.scan.region_margin_mm};
  params.repair = config.scan.repair;
  params.smoothing = config.scan.smoothing;
  return params;
}

namespace {

using nlohmann::json;
using C = DesignConfig;

Schema<RecordSettings> record_schema() {
  using R = RecordSettings;
  return {{text<R>("patient_code", &R::patient_code), text<R>("prescriber", &R::prescriber),
           text<R>("device", &R::device), text<R>("intended_use", &R::intended_use)}};
}

Schema<geometry::PrintPoseParams> print_schema() {
  using S = geometry::PrintPoseParams;
  return {{number<S>("overhang_deg", &S::overhang_deg, 0.0, 89.0, true),
           choice<S, int>("rim", &S::rim, {{"auto", -1}, {"first", 0}, {"second", 1}},
                          "\"auto\" (the rim that needs less support), \"first\" or \"second\"")}};
}

Schema<ScanSettings> scan_schema() {
  using S = ScanSettings;
  return {
      {number<S>(
           "max_hole_mm", [](auto& s) -> auto& { return s.repair.max_hole_mm; }, 0.0, 200.0),
       number<S>(
           "island_area_fraction", [](auto& s) -> auto& { return s.repair.island_area_fraction; }, 0.0, 0.5),
       number<S>(
           "needle_ratio", [](auto& s) -> auto& { return s.repair.needle_ratio; }, 4.0, 1000.0),
       number<S>(
           "cap_angle_deg", [](auto& s) -> auto& { return s.repair.cap_angle_deg; }, 120.0, 179.9),
       integer<S>(
           "smoothing", [](auto& s) -> auto& { return s.smoothing.steps; }, 0, 200),
       number<S>(
           "refine_edge_mm", [](auto& s) -> auto& { return s.smoothing.refine_edge_mm; }, 0.5, 20.0),
       number<S>("region_margin_mm", &S::region_margin_mm, 1.0, 100.0)}};
}

Schema<geometry::CenterlineParams> centerline_schema() {
  using S = geometry::CenterlineParams;
  return {{integer<S>("max_surface_points", &S::max_surface_points, 1000, 2000000),
           number<S>("spacing_mm", &S::spacing_mm, 0.05, 20.0),
           integer<S>("smoothing_iterations", &S::smoothing_iterations, 0, 100000),
           number<S>("smoothing_factor", &S::smoothing_factor, 0.0, 1.0, true)}};
}

Schema<geometry::FineClipParams> fine_clip_schema() {
  using S = geometry::FineClipParams;
  return {{integer<S>("tangent_points", &S::tangent_points, 1, 100)}};
}

Schema<geometry::FlareParams> flare_schema() {
  using S = geometry::FlareParams;
  return {{number<S>("band_mm", &S::band_mm, 0.0, 100.0, true),
           number<S>("max_coefficient", &S::max_coefficient, 1.0, 2.0)}};
}

Schema<geometry::RemeshParams> remesh_schema() {
  using S = geometry::RemeshParams;
  return {{number<S>("target_edge_mm", &S::target_edge_mm, 0.05, 20.0),
           integer<S>("iterations", &S::iterations, 1, 50)}};
}

Schema<geometry::VentilationParams> ventilation_schema() {
  using S = geometry::VentilationParams;
  return {{boolean<S>("enabled", &S::enabled),
           number<S>("hole_diameter_mm", &S::hole_diameter_mm, 0.0, 50.0, true),
           integer<S>("holes_per_row", &S::holes_per_row, 2, 200),
           number<S>("row_spacing_mm", &S::row_spacing_mm, 0.0, 500.0, true),
           number<S>("blank_angle_deg", &S::blank_angle_deg, 0.0, 179.999),
           number<S>("min_ligament_mm", &S::min_ligament_mm, 0.0, 50.0),
           integer<S>("min_rim_edges", &S::min_rim_edges, 3, 64),
           integer<S>("rim_segments", &S::rim_segments, 3, 128),
           integer<S>("cast_rim_segments", &S::cast_rim_segments, 3, 256)}};
}

Schema<geometry::GapParams> gap_schema() {
  using S = geometry::GapParams;
  return {{boolean<S>("enabled", &S::enabled), number<S>("width_mm", &S::width_mm, 0.0, 50.0, true)}};
}

Schema<geometry::SolidParams> solid_schema() {
  using S = geometry::SolidParams;
  return {{number<S>("thickness_mm", &S::thickness_mm, 0.0, 30.0, true),
           number<S>("step_mm", &S::step_mm, 0.0, 30.0, true),
           integer<S>("smoothing_iterations", &S::smoothing_iterations, 0, 100)}};
}

Schema<LoadParams> load_schema() {
  using S = LoadParams;
  return {{number<S>("pressure_mpa", &S::pressure_mpa, -1e4, 1e4),
           number<S>("ring_mm", &S::ring_mm, 0.0, 100.0, true),
           custom<S>(
               "holes",
               [](const JsonReader& r, S& s) {
                 if (!r.has("holes")) return;
                 const json& h = r.at("holes");
                 if (h.is_string() && h.get<std::string>() == "all")
                   s.holes = -1;
                 else if (whole_number_in(h, 1, 100000))
                   s.holes = static_cast<int>(h.get<long long>());
                 else
                   throw std::invalid_argument("'" + r.key_path("holes") +
                                               "' must be \"all\" or a whole number >= 1");
               },
               [](const S& s, json& j) { j["holes"] = s.holes < 0 ? json("all") : json(s.holes); }),
           optional_point<S>("center", &S::center)}};
}

// One item of "load_cases": the keys every case has, then its kind's (load_case_kind.hpp); `defaults` are the
// "load" section's.
LoadCaseParams read_load_case(const json& j, const std::string& path, const LoadParams& defaults) {
  const JsonReader r(j, path);
  LoadCaseParams c;
  if (!r.has("name") || !r.has("kind"))
    throw std::invalid_argument("'" + path + "' needs a \"name\" and a \"kind\" (" + load_case_kind_list() +
                                ")");
  r.string("name", c.name);
  check_case_name(c.name, path + ".name");
  std::string kind;
  r.string("kind", kind);
  c.kind = find_load_case_kind(kind);
  if (!c.kind)
    throw std::invalid_argument("'" + path + ".kind' \"" + kind + "\" is not a load case kind: use " +
                                load_case_kind_list());
  std::vector<std::string> allowed = {"name", "kind", "max_displacement_mm"};
  for (const std::string& key : c.kind->keys()) allowed.push_back(key);
  r.allow_only(allowed);
  if (r.has("max_displacement_mm")) {
    double limit = 0;
    r.number("max_displacement_mm", limit, 0.0, 1e3, true);
    c.max_displacement_mm = limit;
  }
  c.kind->read(r, defaults, c);
  return c;
}

json load_case_json(const LoadCaseParams& c) {
  json j{{"name", c.name}, {"kind", c.kind_name()}};
  if (c.max_displacement_mm) j["max_displacement_mm"] = *c.max_displacement_mm;
  c.kind->write(c, j);
  return j;
}

Schema<FeaMeshSettings> fea_schema() {
  using S = FeaMeshSettings;
  return {{number<S>("max_edge_mm", &S::max_edge_mm, 0.05, 50.0),
           choice<S, bool>("surface", &S::refine_surface, {{"keep", false}, {"refine", true}},
                           refine_surface_explanation()),
           number<S>("hole_edge_mm", &S::hole_edge_mm, 0.0, 50.0), boolean<S>("round_holes", &S::round_holes),
           choice<S, fem::SafetyBasis>("safety_factor_basis", &S::safety_factor_basis, safety_basis_names(),
                                       safety_basis_explanation()),
           number<S>("stress_average_radius_mm", &S::stress_average_radius_mm, 0.01, 100.0),
           number<S>("exclude_near_supports_mm", &S::exclude_near_supports_mm, -1.0, 1000.0)},
          [](const S& s, const JsonReader&) {
            if (s.hole_edge_mm > 0 && !s.refine_surface)
              throw std::invalid_argument(
                  "'fea.hole_edge_mm' needs \"surface\": \"refine\" (kept surface triangles cannot "
                  "get finer at the holes)");
          }};
}

// optimize.variables: a [min, max] range per variable to search, within its row's limits: the rows searched
// by default keep their default ranges unless given, and any other row given joins the search.
void read_variable_ranges(const JsonReader& r, OptimizeSettings& o) {
  if (!r.has("variables")) return;
  const JsonReader v = r.child("variables");
  std::vector<std::string> names;
  for (const DesignVariable& var : design_variables()) names.push_back(var.name);
  v.allow_only(names);
  for (const DesignVariable& var : design_variables()) {
    if (!v.has(var.name)) continue;
    const std::string key = v.key_path(var.name);
    const json& a = v.at(var.name);
    if (!a.is_array() || a.size() != 2 || !a[0].is_number() || !a[1].is_number() ||
        (var.integer && (!a[0].is_number_integer() || !a[1].is_number_integer())))
      throw std::invalid_argument("'" + key + "' must be a range [min, max]" +
                                  (var.integer ? " of whole numbers" : ""));
    const double lo = a[0].get<double>(), hi = a[1].get<double>();
    if (!(lo < hi)) throw std::invalid_argument("'" + key + "' is an empty range: min must be below max");
    if (lo < var.limits[0] || hi > var.limits[1])
      throw std::invalid_argument(
          fmt::format("'{}' must lie within [{:g}, {:g}]", key, var.limits[0], var.limits[1]));
    o.ranges[var.name] = {lo, hi};
  }
}

json write_variable_ranges(const OptimizeSettings& o) {
  json j = json::object();
  for (const DesignVariable& var : design_variables()) {
    const auto it = o.ranges.find(var.name);
    if (it == o.ranges.end()) continue;
    const auto& range = it->second;
    j[var.name] = var.integer ? json::array({static_cast<int>(range[0]), static_cast<int>(range[1])})
                              : json::array({range[0], range[1]});
  }
  return j;
}

Schema<OptimizeSettings> optimize_schema() {
  using S = OptimizeSettings;
  return {{custom<S>("variables", read_variable_ranges,
                     [](const S& s, json& j) { j["variables"] = write_variable_ranges(s); }),
           number<S>("min_safety_factor", &S::min_safety_factor, 0.0, 1e3, true),
           number<S>("max_displacement_mm", &S::max_displacement_mm, 0.0, 1e3, true),
           integer<S>("max_evaluations", &S::max_evaluations, 1, 100000),
           number<S>("time_limit_s", &S::time_limit_s, 0.0, 1e7, true),
           number<S>("coarse_max_edge_mm", &S::coarse_max_edge_mm, 0.1, 20.0),
           number<S>("search_patch_radius_mm", &S::search_patch_radius_mm, 0.0, 1000.0),
           number<S>("check_hole_edge_mm", &S::check_hole_edge_mm, 0.0, 10.0),
           number<S>("check_max_edge_mm", &S::check_max_edge_mm, -1.0, 20.0),
           choice<S, bool>("search_model", &S::search_models, {{"auto", true}, {"whole_cast", false}},
                           "\"auto\" (the search patch and the shell model, calibrated) or \"whole_cast\"")}};
}

// The two raw clip planes, normals into the kept part, facing each other.
void read_clip(const JsonReader& root, C& c) {
  if (!root.has("clip"))
    throw std::invalid_argument(
        "'clip' is required: two planes [{\"point\": [x,y,z], \"normal\": [x,y,z]}, {...}] "
        "with normals pointing into the part to keep");
  const json& clip = root.at("clip");
  if (!clip.is_array() || clip.size() != 2)
    throw std::invalid_argument(
        "'clip' must be an array of exactly two planes {\"point\": [...], \"normal\": [...]}");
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
    throw std::invalid_argument(
        "the two clip planes must face each other: each normal points from its plane "
        "towards the other plane's point");
}

void read_margins(const JsonReader& root, C& c) {
  if (!root.has("margin_mm")) return;
  const json& m = root.at("margin_mm");
  if (!m.is_array() || m.size() != 2 || !m[0].is_number() || !m[1].is_number() || m[0].get<double>() < 0 ||
      m[1].get<double>() < 0)
    throw std::invalid_argument("'margin_mm' must be two lengths >= 0 [first end, second end], mm");
  c.margin_mm = {m[0].get<double>(), m[1].get<double>()};
}

const Schema<C>& design_config_schema() {
  static const Schema<C> schema = {
      {text<C>("units", &C::units),
       section<C>("scan", &C::scan, scan_schema()),
       custom<C>("clip", read_clip,
                 [](const C& c, json& j) {
                   j["clip"] = json::array({to_json(c.clip[0]), to_json(c.clip[1])});
                 }),
       section<C>("centerline", &C::centerline, centerline_schema()),
       section<C>("fine_clip", &C::fine_clip, fine_clip_schema()),
       section<C>("flare", &C::flare, flare_schema()),
       section<C>("remesh", &C::remesh, remesh_schema()),
       number<C>("clearance_mm", &C::clearance_mm, 0.0, 20.0),
       optional_point<C>("marker", &C::marker),
       custom<C>("margin_mm", read_margins,
                 [](const C& c, json& j) {
                   j["margin_mm"] = {c.margin_mm[0], c.margin_mm[1]};
                 }),
       section<C>("ventilation", &C::ventilation, ventilation_schema()),
       section<C>("gap", &C::gap, gap_schema()),
       section<C>("solid", &C::solid, solid_schema()),
       material_section<C>("material", &C::material),
       section<C>("load", &C::load, load_schema()),
       custom<C>(
           "load_cases",
           [](const JsonReader& r, C& c) {
             if (!r.has("load_cases")) return;
             const json& items = r.at("load_cases");
             if (!items.is_array() || items.empty())
               throw std::invalid_argument("'load_cases' must be a non-empty array of load cases");
             // "load" is read before: the defaults of the cases on the holes.
             for (std::size_t i = 0; i < items.size(); ++i) {
               const std::string path = "load_cases[" + std::to_string(i) + "]";
               LoadCaseParams lc = read_load_case(items[i], path, c.load);
               for (const LoadCaseParams& other : c.load_cases)
                 if (other.name == lc.name)
                   throw std::invalid_argument("'" + path + ".name' \"" + lc.name +
                                               "\" is taken: name each case once");
               c.load_cases.push_back(std::move(lc));
             }
           },
           [](const C& c, json& j) {
             if (c.load_cases.empty()) return;
             j["load_cases"] = json::array();
             for (const LoadCaseParams& lc : c.load_cases) j["load_cases"].push_back(load_case_json(lc));
           }),
       choice<C, std::string>("load_preset", &C::load_preset, {{"none", "none"}, {"clinical", "clinical"}},
                              "\"none\" or \"clinical\" (adds 400 N across the distal rim in four directions "
                              "and +-1 N m about the axis)"),
       choice<C, int>("proximal_rim", &C::proximal_rim, {{"first", 0}, {"second", 1}},
                      "\"first\" (the rim at the first clip plane) or \"second\": the rim the rim cases fix"),
       section<C>("fea", &C::fea, fea_schema()),
       section<C>("print", &C::print, print_schema()),
       section<C>("record", &C::record, record_schema()),
       section<C>("optimize", &C::optimize, optimize_schema())},
      [](const C& c, const JsonReader&) {
        c.unit_scale_to_mm();  // validates the unit name
        fem::validate(c.material);
      }};
  return schema;
}

}  // namespace

LoadParams read_load_params(const JsonReader& section, LoadParams defaults) {
  read_section(section, load_schema(), defaults);
  return defaults;
}

json load_params_json(const LoadParams& load) { return write_section(load_schema(), load); }

double OptimizeSettings::check_edge_mm(double thickness_mm, double remesh_mm, double fea_mm) const {
  if (check_max_edge_mm > 0) return check_max_edge_mm;
  if (check_max_edge_mm == 0) return 0;
  return std::max({coarse_max_edge_mm, 0.8 * thickness_mm, remesh_mm, fea_mm});
}

std::string refine_surface_explanation() {
  return "\"keep\" (the solid's triangles are the FE boundary faces) or \"refine\" (TetGen splits them in "
         "their planes "
         "to reach max_edge_mm)";
}

std::vector<std::pair<std::string, fem::SafetyBasis>> safety_basis_names() {
  return {{fem::safety_basis_name(fem::SafetyBasis::nodal_peak), fem::SafetyBasis::nodal_peak},
          {fem::safety_basis_name(fem::SafetyBasis::gauss_peak), fem::SafetyBasis::gauss_peak},
          {fem::safety_basis_name(fem::SafetyBasis::ball_average), fem::SafetyBasis::ball_average}};
}

std::string safety_basis_explanation() {
  return "\"nodal_peak\" (max von Mises at the nodes: the surface value, converges; the default), "
         "\"gauss_peak\" (max von Mises at the Gauss points, the paper's) or \"ball_average\" (von Mises "
         "averaged over a small ball: mesh-independent)";
}

std::vector<LoadCaseParams> design_load_cases(const DesignConfig& config) {
  std::vector<LoadCaseParams> cases = config.load_cases;
  if (cases.empty()) cases.push_back(paper_case_params(config.load));
  if (config.load_preset != "none")
    for (const LoadCaseKind* kind : load_case_kinds())
      for (LoadCaseParams& c : kind->preset_cases(config.load_preset)) cases.push_back(std::move(c));
  for (std::size_t i = 0; i < cases.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (cases[i].name == cases[j].name)
        throw std::invalid_argument("load case name \"" + cases[i].name +
                                    "\" is used twice (the preset names its cases force_<direction> and "
                                    "torque_positive / torque_negative): rename yours");
  return cases;
}

std::vector<KeyReference> config_keys() { return schema_keys(design_config_schema()); }

DesignConfig parse_design_config(const std::string& json_text) {
  DesignConfig c;
  read_section(JsonReader(parse_json_text(json_text, "config"), ""), design_config_schema(), c);
  return c;
}

DesignConfig load_design_config(const std::filesystem::path& path) {
  return load_json_file<DesignConfig>(path, "config", parse_design_config);
}

nlohmann::json design_config_to_json(const DesignConfig& config) {
  return write_section(design_config_schema(), config);
}

std::string design_config_json(const DesignConfig& config, int indent) {
  return design_config_to_json(config).dump(indent);
}

}  // namespace orthocast::optimize
