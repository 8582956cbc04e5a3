#include "optimize/load_case/analysis_spec.hpp"

#include <climits>
#include <functional>
#include <stdexcept>

#include "optimize/config/json_schema.hpp"

namespace orthocast::optimize {
namespace {

using nlohmann::json;
using Spec = fem::AnalysisSpec;

fem::Selector parse_selector(const json& j, const std::string& path) {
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
    const json& list = r.at("triangles");
    if (!list.is_array())
      throw std::invalid_argument("'" + path + ".triangles' must be an array of triangle indices");
    for (const auto& t : list) {
      // Range-checked before narrowing: a huge index must not wrap into a valid one.
      if (!whole_number_in(t, 0, INT_MAX))
        throw std::invalid_argument("'" + path +
                                    ".triangles' must hold triangle indices (whole numbers >= 0)");
      s.triangles.push_back(static_cast<int>(t.get<long long>()));
    }
  } else if (r.has("any")) {
    r.allow_only({"any"});
    s.kind = fem::Selector::Kind::any;
    const auto& list = r.at("any");
    if (!list.is_array()) throw std::invalid_argument("'" + path + ".any' must be an array of selectors");
    for (std::size_t i = 0; i < list.size(); ++i)
      s.any.push_back(parse_selector(list[i], path + ".any[" + std::to_string(i) + "]"));
  } else {
    throw std::invalid_argument("'" + path +
                                "' must be one of {\"plane\"}, {\"cylinder\"}, {\"sphere\"}, {\"box\"}, "
                                "{\"triangles\"}, {\"any\"}");
  }
  return s;
}

json selector_json(const fem::Selector& s) {
  using K = fem::Selector::Kind;
  switch (s.kind) {
    case K::plane:
      return {{"plane", {{"point", to_json(s.point)}, {"normal", to_json(s.direction)}}},
              {"tolerance_mm", s.tolerance_mm}};
    case K::cylinder:
      return {{"cylinder",
               {{"point", to_json(s.point)}, {"axis", to_json(s.direction)}, {"radius_mm", s.radius_mm}}},
              {"tolerance_mm", s.tolerance_mm}};
    case K::sphere:
      return {{"sphere", {{"center", to_json(s.point)}, {"radius_mm", s.radius_mm}}}};
    case K::box:
      return {{"box", {{"min", to_json(s.box_min)}, {"max", to_json(s.box_max)}}}};
    case K::triangles:
      return {{"triangles", s.triangles}};
    case K::any: {
      json list = json::array();
      for (const auto& sub : s.any) list.push_back(selector_json(sub));
      return {{"any", list}};
    }
  }
  return nullptr;
}

// A list under `key`: each item read by `item(json, path)` and written by `write(item)`.
template <class T, class S = Spec>
Field<S> list(const char* key, std::vector<T> S::*member, const char* shape,
              std::function<T(const json&, const std::string&)> item, std::function<json(const T&)> write) {
  return custom<S>(
      key,
      [=](const JsonReader& r, S& spec) {
        if (!r.has(key)) return;
        const json& items = r.at(key);
        if (!items.is_array())
          throw std::invalid_argument("'" + r.key_path(key) + "' must be an array of " + shape);
        for (std::size_t i = 0; i < items.size(); ++i)
          (spec.*member).push_back(item(items[i], r.key_path(key) + "[" + std::to_string(i) + "]"));
      },
      [=](const S& spec, json& j) {
        j[key] = json::array();
        for (const T& t : spec.*member) j[key].push_back(write(t));
      });
}

fem::LocalSize parse_local_size(const json& j, const std::string& path) {
  const JsonReader l(j, path);
  l.allow_only({"faces", "max_edge_mm"});
  if (!l.has("faces") || !l.has("max_edge_mm"))
    throw std::invalid_argument("'" + path + "' needs \"faces\" and \"max_edge_mm\"");
  fem::LocalSize local;
  l.number("max_edge_mm", local.max_edge_mm, 0.01, 100.0);
  local.faces = parse_selector(l.at("faces"), path + ".faces");
  return local;
}

fem::RoundHole parse_round_hole(const json& j, const std::string& path) {
  const JsonReader r(j, path);
  r.allow_only({"center", "axis", "radius_mm", "wall"});
  if (!r.has("center") || !r.has("axis") || !r.has("radius_mm") || !r.has("wall"))
    throw std::invalid_argument("'" + path + "' needs \"center\", \"axis\", \"radius_mm\" and \"wall\"");
  fem::RoundHole hole;
  r.vec3("center", hole.centre);
  r.vec3("axis", hole.axis, true);
  r.number("radius_mm", hole.radius_mm, 1e-3, 1e4, true);
  hole.wall = parse_selector(r.at("wall"), path + ".wall");
  return hole;
}

fem::PressureRing parse_pressure_ring(const json& j, const std::string& path) {
  const JsonReader r(j, path);
  r.allow_only({"center", "axis", "inner_radius_mm", "outer_radius_mm", "along_mm", "label"});
  if (!r.has("center") || !r.has("axis") || !r.has("outer_radius_mm"))
    throw std::invalid_argument("'" + path + "' needs \"center\", \"axis\" and \"outer_radius_mm\"");
  fem::PressureRing ring;
  r.vec3("center", ring.centre);
  r.vec3("axis", ring.axis, true);
  ring.axis.normalize();
  r.number("inner_radius_mm", ring.inner_radius_mm, 0.0, 1e4);
  r.number("outer_radius_mm", ring.outer_radius_mm, 0.0, 1e4, true);
  if (ring.outer_radius_mm <= ring.inner_radius_mm)
    throw std::invalid_argument("'" + path + ".outer_radius_mm' must exceed inner_radius_mm");
  if (r.has("along_mm")) {
    const json& a = r.at("along_mm");
    if (!a.is_array() || a.size() != 2 || !a[0].is_number() || !a[1].is_number() ||
        !(a[0].get<double>() < a[1].get<double>()))
      throw std::invalid_argument("'" + path +
                                  ".along_mm' must be [min, max] with min < max (mm along the axis)");
    ring.along_min_mm = a[0].get<double>(), ring.along_max_mm = a[1].get<double>();
  }
  r.string("label", ring.label);
  return ring;
}

json pressure_ring_json(const fem::PressureRing& ring) {
  json j{{"center", to_json(ring.centre)},
         {"axis", to_json(ring.axis)},
         {"inner_radius_mm", ring.inner_radius_mm},
         {"outer_radius_mm", ring.outer_radius_mm},
         {"along_mm", json::array({ring.along_min_mm, ring.along_max_mm})}};
  if (!ring.label.empty()) j["label"] = ring.label;
  return j;
}

fem::PressureLoad parse_pressure(const json& j, const std::string& path) {
  const JsonReader r(j, path);
  r.allow_only({"mpa", "faces", "rings"});
  if (!r.has("mpa") || !r.has("faces"))
    throw std::invalid_argument("'" + path + "' needs \"mpa\" and \"faces\"");
  fem::PressureLoad load;
  r.number("mpa", load.mpa, -1e4, 1e4);
  load.faces = parse_selector(r.at("faces"), path + ".faces");
  if (r.has("rings")) {
    const json& rings = r.at("rings");
    if (!rings.is_array())
      throw std::invalid_argument("'" + path +
                                  ".rings' must be an array of {\"center\", \"axis\", "
                                  "\"inner_radius_mm\", \"outer_radius_mm\", \"along_mm\"}");
    for (std::size_t i = 0; i < rings.size(); ++i)
      load.rings.push_back(parse_pressure_ring(rings[i], path + ".rings[" + std::to_string(i) + "]"));
  }
  return load;
}

fem::ResultantLoad parse_resultant(const json& j, const std::string& path) {
  const JsonReader r(j, path);
  r.allow_only({"faces", "force_n", "torque_nmm", "axis"});
  if (!r.has("faces") || (!r.has("force_n") && !r.has("torque_nmm")))
    throw std::invalid_argument("'" + path +
                                "' needs \"faces\" and a \"force_n\" [x, y, z] or \"torque_nmm\"");
  fem::ResultantLoad load;
  r.vec3("force_n", load.force_n);
  r.number("torque_nmm", load.torque_nmm, -1e9, 1e9);
  if (load.torque_nmm != 0 && !r.has("axis"))
    throw std::invalid_argument("'" + path + "' has a torque: give its \"axis\" [x, y, z]");
  r.vec3("axis", load.axis, true);
  load.axis.normalize();
  if (load.force_n.norm() == 0 && load.torque_nmm == 0)
    throw std::invalid_argument("'" + path + "' has neither force nor torque: give a non-zero one");
  load.faces = parse_selector(r.at("faces"), path + ".faces");
  return load;
}

json resultant_json(const fem::ResultantLoad& l) {
  return json{{"faces", selector_json(l.faces)},
              {"force_n", to_json(l.force_n)},
              {"torque_nmm", l.torque_nmm},
              {"axis", to_json(l.axis)}};
}

json pressure_json(const fem::PressureLoad& p) {
  json j{{"mpa", p.mpa}, {"faces", selector_json(p.faces)}};
  if (!p.rings.empty()) {
    j["rings"] = json::array();
    for (const fem::PressureRing& ring : p.rings) j["rings"].push_back(pressure_ring_json(ring));
  }
  return j;
}

// One load case: supports and loads. A file with one case gives its keys at the top level (the paper's
// loads.json), with several a "cases" list of such objects.
const Schema<fem::LoadCaseSpec>& case_schema() {
  using C = fem::LoadCaseSpec;
  static const Schema<C> schema = {
      {text<C>("name", &C::name), text<C>("kind", &C::kind),
       list<fem::Selector, C>("fixed", &C::fixed, "selectors", parse_selector, selector_json),
       list<fem::Selector, C>("roller", &C::roller, "selectors", parse_selector, selector_json),
       list<fem::PressureLoad, C>("pressure", &C::pressure, "{\"mpa\": p, \"faces\": SELECTOR}",
                                  parse_pressure, pressure_json),
       list<fem::ResultantLoad, C>("resultants", &C::resultants,
                                   "{\"faces\": SELECTOR, \"force_n\": [x, y, z], \"torque_nmm\": T, "
                                   "\"axis\": [x, y, z]}",
                                   parse_resultant, resultant_json)},
      [](const C& c, const JsonReader& r) {
        check_case_name(c.name, r.key_path("name"));
        const std::string where = r.path().empty() ? "the load case" : "'" + r.path() + "'";
        if (c.fixed.empty() && c.roller.empty())
          throw std::invalid_argument(where + " needs at least one \"fixed\" (or \"roller\") selector");
        if (c.pressure.empty() && c.resultants.empty())
          throw std::invalid_argument(where + " has no load: give a \"pressure\" or \"resultants\"");
      }};
  return schema;
}

// The single-case keys at the top level: read by the "cases" field (which sees the whole object), written
// from the one case.
std::vector<Field<Spec>> single_case_fields() {
  std::vector<Field<Spec>> fields;
  for (const Field<fem::LoadCaseSpec>& f : case_schema().fields)
    fields.push_back(custom<Spec>(
        f.key.c_str(), [](const JsonReader&, Spec&) {},
        [write = f.write](const Spec& spec, json& j) {
          if (spec.cases.size() == 1) write(spec.cases.front(), j);
        }));
  return fields;
}

Field<Spec> cases_field() {
  return custom<Spec>(
      "cases",
      [](const JsonReader& r, Spec& spec) {
        std::vector<std::string> single;
        for (const Field<fem::LoadCaseSpec>& f : case_schema().fields)
          if (r.has(f.key.c_str())) single.push_back(f.key);
        if (!r.has("cases")) {
          json top = json::object();
          for (const std::string& key : single) top[key] = r.at(key.c_str());
          read_section(JsonReader(top, r.path()), case_schema(), spec.cases.emplace_back());
          return;
        }
        if (!single.empty())
          throw std::invalid_argument("'" + single.front() +
                                      "' and 'cases' are both given: put every case's supports and loads "
                                      "in 'cases'");
        const json& items = r.at("cases");
        if (!items.is_array() || items.empty())
          throw std::invalid_argument("'" + r.key_path("cases") +
                                      "' must be a non-empty array of load cases");
        for (std::size_t i = 0; i < items.size(); ++i) {
          const std::string path = r.key_path("cases") + "[" + std::to_string(i) + "]";
          fem::LoadCaseSpec c;
          c.name = "case" + std::to_string(i + 1);
          read_section(JsonReader(items[i], path), case_schema(), c);
          for (const fem::LoadCaseSpec& other : spec.cases)
            if (other.name == c.name)
              throw std::invalid_argument("'" + path + ".name' \"" + c.name +
                                          "\" is taken: name each case once");
          spec.cases.push_back(std::move(c));
        }
      },
      [](const Spec& spec, json& j) {
        if (spec.cases.size() == 1) return;
        j["cases"] = json::array();
        for (const fem::LoadCaseSpec& c : spec.cases) j["cases"].push_back(write_section(case_schema(), c));
      });
}

fem::Vec3 parse_point(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw std::invalid_argument("'" + path + "' must be an array of three numbers [x, y, z]");
  const fem::Vec3 p(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  if (!p.allFinite()) throw std::invalid_argument("'" + path + "' has a non-finite component");
  return p;
}

const auto itself = [](auto& spec) -> auto& { return spec; };

Schema<Spec> mesh_schema() {
  return {{integer<Spec>(
               "refine", [](auto& s) -> auto& { return s.mesh.refine_levels; }, 0, 3),
           number<Spec>(
               "max_edge_mm", [](auto& s) -> auto& { return s.mesh.max_edge_mm; }, 0.01, 100.0),
           number<Spec>(
               "radius_edge", [](auto& s) -> auto& { return s.mesh.radius_edge; }, 1.05, 10.0),
           number<Spec>("max_memory_gib", &Spec::max_memory_gib, 0.0, 1e6),
           choice<Spec, bool>(
               "surface", [](auto& s) -> auto& { return s.mesh.keep_surface; },
               {{"keep", true}, {"refine", false}}, refine_surface_explanation()),
           list<fem::LocalSize>(
               "local", &Spec::local_size, "{\"faces\": SELECTOR, \"max_edge_mm\": h}", parse_local_size,
               [](const fem::LocalSize& l) {
                 return json{{"faces", selector_json(l.faces)}, {"max_edge_mm", l.max_edge_mm}};
               }),
           list<fem::RoundHole>("round_holes", &Spec::round_holes,
                                "{\"center\": [x, y, z], \"axis\": [x, y, z], \"radius_mm\": r, "
                                "\"wall\": SELECTOR}",
                                parse_round_hole,
                                [](const fem::RoundHole& h) {
                                  return json{{"center", to_json(h.centre)},
                                              {"axis", to_json(h.axis)},
                                              {"radius_mm", h.radius_mm},
                                              {"wall", selector_json(h.wall)}};
                                }),
           choice<Spec, int>("element", &Spec::element_nodes, {{"quadratic", 10}, {"linear", 4}},
                             "\"quadratic\" (10-node tets) or \"linear\" (4-node)")},
          [](const Spec& s, const JsonReader&) {
            if (!s.local_size.empty() && s.mesh.keep_surface)
              throw std::invalid_argument(
                  "'mesh.local' needs \"surface\": \"refine\" (with \"keep\" the surface triangles "
                  "cannot get finer)");
            if (!s.round_holes.empty() && s.mesh.keep_surface)
              throw std::invalid_argument(
                  "'mesh.round_holes' needs \"surface\": \"refine\" (with \"keep\" the hole walls "
                  "keep their facets)");
          }};
}

Schema<Spec> stress_schema() {
  return {{number<Spec>("average_radius_mm", &Spec::stress_average_radius_mm, 0.01, 100.0),
           number<Spec>("exclude_near_supports_mm", &Spec::exclude_near_supports_mm, 0.0, 1000.0),
           boolean<Spec>("hot_spot_check", &Spec::hot_spot_check),
           choice<Spec, fem::SafetyBasis>("safety_factor_basis", &Spec::safety_factor_basis,
                                          safety_basis_names(), safety_basis_explanation()),
           custom<Spec>(
               "build_direction",
               [](const JsonReader& r, Spec& s) {
                 if (!r.has("build_direction")) return;
                 geometry::Vec3 n = geometry::Vec3::Zero();
                 r.vec3("build_direction", n, true);
                 s.build_direction = n.normalized();
               },
               [](const Spec& s, json& j) {
                 if (s.build_direction) j["build_direction"] = to_json(*s.build_direction);
               })}};
}

const Schema<Spec>& analysis_spec_schema() {
  static const Schema<Spec> schema = [] {
    Schema<Spec> schema = {
        {custom<Spec>(
             "units",
             [](const JsonReader& r, Spec&) {
               std::string units = "mm";
               r.string("units", units);
               if (units != "mm")
                 throw std::invalid_argument("load-case 'units' must be \"mm\" (lengths mm, pressures MPa)");
             },
             [](const Spec&, json& j) { j["units"] = "mm"; }),
         material_section<Spec>("material", &Spec::material), section<Spec>("mesh", itself, mesh_schema()),
         section<Spec>("stress", itself, stress_schema()), cases_field(),
         list<fem::Vec3>("probes", &Spec::probes, "points [x, y, z]", parse_point,
                         [](const fem::Vec3& p) { return to_json(p); }),
         choice<Spec, std::optional<fem::LinearSolverKind>>(
             "solver", &Spec::solver,
             {{"auto", std::nullopt},
              {"direct", fem::LinearSolverKind::direct},
              {"iterative", fem::LinearSolverKind::iterative}},
             "\"auto\" (direct while its factor fits the memory, else iterative), \"direct\" (CHOLMOD) or "
             "\"iterative\" (PETSc CG + multigrid; `mpirun -n N orthocast analyze` spreads it over N "
             "processes)"),
         number<Spec>(
             "solver_relative_tolerance", [](auto& s) -> auto& { return s.iterative.relative_tolerance; },
             1e-14, 1e-3),
         integer<Spec>(
             "solver_max_iterations", [](auto& s) -> auto& { return s.iterative.max_iterations; }, 1,
             1000000),
         choice<Spec, fem::Preconditioner>(
             "solver_preconditioner", [](auto& s) -> auto& { return s.iterative.preconditioner; },
             {{"two_level", fem::Preconditioner::two_level}, {"gamg", fem::Preconditioner::gamg}},
             "\"two_level\" (p-multigrid onto the linear elements, the default) or \"gamg\" (smoothed "
             "aggregation)")}};
    for (Field<Spec>& f : single_case_fields()) schema.fields.push_back(std::move(f));
    return schema;
  }();
  return schema;
}

}  // namespace

fem::AnalysisSpec parse_analysis_spec(const std::string& json_text) {
  fem::AnalysisSpec spec;
  read_section(JsonReader(parse_json_text(json_text, "load case"), ""), analysis_spec_schema(), spec);
  return spec;
}

fem::AnalysisSpec load_analysis_spec(const std::filesystem::path& path) {
  return load_json_file<fem::AnalysisSpec>(path, "load case", parse_analysis_spec);
}

std::string analysis_spec_json(const fem::AnalysisSpec& spec) {
  return write_section(analysis_spec_schema(), spec).dump(2);
}

}  // namespace orthocast::optimize
