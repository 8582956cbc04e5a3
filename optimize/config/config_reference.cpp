// The config reference (README.md's table, `orthocast config --reference`): the keys and what they accept
// come from the schema itself (config.cpp), the defaults from a default DesignConfig's echo, the meaning of
// each key from the table below - so the table cannot list a key the parser does not take, a range it does
// not check or a default it does not apply. A schema key without a meaning here (or a meaning without a key)
// is a logic error that the tests catch.
#include <fmt/format.h>

#include <iterator>
#include <map>
#include <stdexcept>
#include <utility>

#include "optimize/config/config.hpp"
#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {
namespace {

// Each key's meaning, by its dotted path.
const std::pair<const char*, const char*> kMeanings[] = {
    {"units",
     "unit of the scan file and the clip points: `mm`, `cm`, `m`, `in` (everything is converted to mm)"},
    {"scan.max_hole_mm",
     "holes in the region up to this size (diagonal of the hole rim's bounding box) are filled and faired "
     "(Liepa); a "
     "larger opening inside the cast region is refused, naming its size and centre"},
    {"scan.island_area_fraction",
     "separate pieces smaller than this fraction of the largest are dropped (scanner noise)"},
    {"scan.needle_ratio",
     "a triangle whose longest / shortest edge is above this is collapsed or flipped away"},
    {"scan.cap_angle_deg", "a triangle with an angle above this (degrees) is collapsed or flipped away"},
    {"scan.smoothing",
     "Taubin λ|μ smoothing steps (0 = off): removes noise and facet creases shorter than ~13 edges without "
     "shrinking the limb (design.json `input.smoothing`: steps applied, distance moved)"},
    {"scan.refine_edge_mm",
     "a region coarser than this (a depth camera's 5-10 mm facets) is first remeshed to this edge, so that "
     "the "
     "smoother can round its facets, and gets (its edge / this)² times the steps (at most 10x)"},
    {"scan.region_margin_mm",
     "the scan is kept, checked and repaired this far beyond the clip planes (mm); the rest is never looked "
     "at"},
    {"clip",
     "required: two planes `{\"point\": [x,y,z], \"normal\": [x,y,z]}`, each normal pointing into the part "
     "to keep"},
    {"centerline.max_surface_points", "surface samples for the Voronoi diagram"},
    {"centerline.spacing_mm", "spacing of the resampled centerline (mm)"},
    {"centerline.smoothing_iterations", "Laplacian smoothing passes of the Voronoi path"},
    {"centerline.smoothing_factor", "the Laplacian smoothing's step"},
    {"fine_clip.tangent_points", "centerline tangents averaged for each end plane (paper: 5)"},
    {"flare.band_mm", "flared band at each end (mm; paper: 3-5 mm)"},
    {"flare.max_coefficient", "extending coefficient b at the rim, eq. (1)"},
    {"remesh.target_edge_mm", "edge length of the isotropic remesh before the offset (mm)"},
    {"remesh.iterations", "passes of the isotropic remesh"},
    {"clearance_mm",
     "the cast's inner surface this far outside the skin (mm: padding, and the swelling the cast must "
     "accommodate): the remeshed skin is offset outward by the solid's stepwise offset before the pattern"},
    {"marker", "a point on the limb where the opening gap runs; without it no holes or gap are made"},
    {"margin_mm", "[first, second]: centerline length kept free of holes at each end (mm)"},
    {"ventilation.enabled", "ventilation holes"},
    {"ventilation.hole_diameter_mm", "sphere diameter (mm; paper: 2-3 mm)"},
    {"ventilation.holes_per_row", "m of eq. (2)"},
    {"ventilation.row_spacing_mm", "distance between cutting planes along the centerline (mm)"},
    {"ventilation.blank_angle_deg", "θ of eq. (2): half-width of the blank strip round the marker (degrees)"},
    {"ventilation.min_ligament_mm",
     "holes closer than this to a rim, the gap or another hole are dropped (and counted)"},
    {"ventilation.min_rim_edges",
     "a hole whose rim would span fewer surface edges gets a finer surface round it (`rim_segments` edges)"},
    {"ventilation.rim_segments", "edges round a refined hole's rim (see `min_rim_edges`)"},
    {"ventilation.cast_rim_segments",
     "the printable cast's hole rims: each hole's wall split after the offset so that its rim has at least "
     "this "
     "many corners, on its circle; the fea model keeps the surface's (the FE mesh rounds them: "
     "`fea.round_holes`)"},
    {"gap.enabled", "the opening gap"},
    {"gap.width_mm", "diameter of the swept tube that cuts the gap (mm; paper: about 2 mm)"},
    {"solid.thickness_mm", "wall thickness t, eq. (3) (mm)"},
    {"solid.step_mm",
     "offset per step (mm): directions are recomputed on the shell every step (paper: 1 mm steps)"},
    {"solid.smoothing_iterations",
     "passes of neighbour averaging of each step's offset directions (before the local untangling)"},
    {"material.base",
     "a library material the other keys change: `PP` (the paper's), `PLA-FDM`, `PETG-FDM`, `PA12-MJF`, each "
     "with its source; `\"material\": \"PLA-FDM\"` alone takes it whole"},
    {"material.name", "the material's name in every output"},
    {"material.density_g_cm3", "density (g/cm³): the mass"},
    {"material.E_mpa", "Young's modulus (MPa)"},
    {"material.nu", "Poisson's ratio"},
    {"material.yield_mpa", "yield strength (MPa); for a printed material the strength along its layers"},
    {"material.allowable_mpa",
     "the stress every safety factor divides (MPa; 0 = the yield): a design stress below yield for printed "
     "parts"},
    {"material.cross_layer_strength_mpa",
     "tensile strength across the printed layers (MPa; 0 = as strong as along them): with it the safety "
     "factor "
     "is the smaller of von Mises and the layer criterion on the print pose's layers"},
    {"material.interlayer_shear_strength_mpa",
     "shear strength of the layers' interfaces (MPa; 0 = the cross-layer strength)"},
    {"material.source", "where the material's figures come from, in every output"},
    {"load.pressure_mpa", "the paper's load (MPa)"},
    {"load.ring_mm",
     "width of the loaded ring around each hole's edge (mm; the paper leaves the loaded area open)"},
    {"load.holes", "rings around all holes (\"all\") or the N holes nearest `load.center`"},
    {"load.center", "where `load.holes` counts from (default: the centerline's middle)"},
    {"load_cases",
     "named load cases, each `{\"name\", \"kind\", ...}` with its kind's keys; default: the paper's case "
     "from `load`; any case may give its own `max_displacement_mm` for `optimize`. Kinds:"},
    {"load_preset",
     "\"clinical\": adds 400 N on the distal rim towards, away from and across the marker both ways and ±1 "
     "N·m "
     "about the axis to the cases"},
    {"proximal_rim",
     "the rim the rim cases fix (the other is loaded): at the first clip plane or the second"},
    {"fea.max_edge_mm", "tet size written into loads.json (mm)"},
    {"fea.surface",
     "\"refine\": the fea model's triangles are split in their planes to reach `max_edge_mm` (and the holes "
     "rounded); \"keep\": they are the FE faces"},
    {"fea.hole_edge_mm",
     "with \"refine\": target tet edge on and within ring + 1 mm of each loaded hole (mm; 0 = off)"},
    {"fea.round_holes",
     "with \"refine\": every hole's wall is moved from its facets onto its cylinder as the surface is split "
     "(`mesh.round_holes` in loads.json)"},
    {"fea.safety_factor_basis",
     "the stress the safety factor divides the allowable by: the nodal peak (converges), the Gauss-point "
     "peak "
     "(the paper's) or the ball average"},
    {"fea.stress_average_radius_mm", "radius of the ball average (mm)"},
    {"fea.exclude_near_supports_mm",
     "band next to the fixed rims left out of the safety factor (singular clamp edges; mm): -1 = three wall "
     "thicknesses, 0 = none"},
    {"print.overhang_deg",
     "a surface facing down more steeply than this from the vertical needs support (degrees)"},
    {"print.rim", "the rim `cast_print.stl` stands on: the one that needs less support, or the one named"},
    {"record.patient_code", "the patient's code or acronym in design_record.json (free text; optional)"},
    {"record.prescriber", "the prescribing clinician in design_record.json (optional)"},
    {"record.device", "the device's description in design_record.json"},
    {"record.intended_use", "the intended use in design_record.json (optional)"},
    {"optimize.variables",
     "search range `[min, max]` per design variable: `hole_diameter_mm`, `holes_per_row`, `thickness_mm` are "
     "searched by default; `clearance_mm` joins the search when given a range (it re-runs the stages before "
     "the "
     "pattern)"},
    {"optimize.min_safety_factor", "the least safety factor a design must keep"},
    {"optimize.max_displacement_mm", "the largest displacement a design may have (mm; the paper's 4.9 mm)"},
    {"optimize.max_evaluations", "search evaluations (the whole-cast verifications come on top)"},
    {"optimize.time_limit_s", "the search stops after this long (s) and verifies the best design it has"},
    {"optimize.coarse_max_edge_mm", "surface and FE edge of the search's models (mm)"},
    {"optimize.search_patch_radius_mm",
     "the search's patch of the cast round the loaded holes (mm; 0 = the whole cast)"},
    {"optimize.check_hole_edge_mm",
     "FE edge at the loaded holes of the whole-cast verification (mm; 0 = `fea.hole_edge_mm`)"},
    {"optimize.check_max_edge_mm",
     "surface and FE edge of the whole-cast verification (mm): -1 = auto (the largest of the search's, 0.8 "
     "walls "
     "and the config's), 0 = the config's own"},
    {"optimize.search_model",
     "\"auto\": the search patch and the shell model, calibrated on the whole cast; \"whole_cast\": every "
     "search "
     "evaluation analyses the whole cast"},
};

const std::map<std::string, std::string>& meanings() {
  static const std::map<std::string, std::string> m(std::begin(kMeanings), std::end(kMeanings));
  return m;
}

// `value` as the table shows it: numbers as JSON writes them, strings quoted, arrays inline.
std::string shown(const nlohmann::json& value) {
  std::string text = "`";
  for (char c : value.dump()) {
    text += c;
    if (c == ',') text += ' ';
  }
  return text + "`";
}

// A table cell: a '|' in the text escaped (it would end the cell).
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string config_reference_markdown() {
  const DesignConfig default_config;
  const nlohmann::json defaults = design_config_to_json(default_config);
  std::string md = "| key | default | accepts | meaning |\n|---|---|---|---|\n";
  std::size_t described = 0;
  for (const KeyReference& k : config_keys()) {
    const auto meaning = meanings().find(k.key);
    if (meaning == meanings().end())
      throw std::logic_error("config key '" + k.key + "' has no meaning in config_reference.cpp");
    ++described;
    std::string text = meaning->second;
    if (k.key == "load_cases")  // the registered kinds and their keys, as the reader takes them
      for (const LoadCaseKind* kind : load_case_kinds()) {
        text += fmt::format(" `\"{}\"`", kind->name());
        const std::vector<std::string> keys = kind->keys();
        for (std::size_t i = 0; i < keys.size(); ++i)
          text += fmt::format("{}`{}`", i == 0 ? " (" : ", ", keys[i]);
        text += keys.empty() ? ": " : "): ";
        text += kind->summary() + (kind == load_case_kinds().back() ? "." : ";");
      }
    std::string pointer = "/";  // "flare.band_mm" -> "/flare/band_mm"
    for (char c : k.key) pointer += c == '.' ? '/' : c;
    const nlohmann::json::json_pointer at(pointer);
    const std::string value = k.key == "clip"         ? std::string("required")
                              : defaults.contains(at) ? shown(defaults.at(at))
                                                      : std::string("none");
    md += fmt::format("| `{}` | {} | {} | {} |\n", k.key, cell(value),
                      cell(k.accepted.empty() ? "see meaning" : k.accepted), cell(text));
  }
  if (described != meanings().size())
    throw std::logic_error("config_reference.cpp describes a key the schema does not have");
  return md;
}

}  // namespace orthocast::optimize
