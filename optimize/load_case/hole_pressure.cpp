// The paper's load case as a kind ("Engineering analysis"): a pressure on the outer surface in rings round
// the ventilation holes' edges, both end rims (the Velcro-strapped opening edges) fixed. Its keys default to
// the config's "load" section.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/load_case_kind.hpp"
#include "optimize/load_case/paper_load_case.hpp"

namespace orthocast::optimize {
namespace {

class HolePressure final : public LoadCaseKind {
 public:
  const char* name() const override { return "hole_pressure"; }
  LoadedPart loads() const override { return LoadedPart::hole_rings; }
  std::vector<std::string> keys() const override { return {"pressure_mpa", "ring_mm", "holes", "center"}; }

  void read(const JsonReader& item, const LoadParams& defaults, LoadCaseParams& c) const override {
    nlohmann::json section = nlohmann::json::object();
    for (const std::string& key : keys())
      if (item.has(key.c_str())) section[key] = item.at(key.c_str());
    c.pressure = read_load_params(JsonReader(section, item.path()), defaults);
  }
  void write(const LoadCaseParams& c, nlohmann::json& item) const override {
    item.update(load_params_json(c.pressure));
  }

  std::string summary() const override {
    return "the paper's case: `pressure_mpa` on the outer surface in rings `ring_mm` wide round the edges of "
           "the "
           "`holes` nearest `center`, both rims fixed; the keys default to the `load` section's";
  }

  std::string describe(const LoadCaseParams& c) const override {
    return fmt::format(
        "{:.2f} MPa on the outer surface in rings {:.2f} mm wide around the edges of {} hole(s), the two end "
        "rims "
        "fixed (the paper's Velcro-strapped opening edges; the paper: \"a 3 MPa pressure applied on areas "
        "near "
        "ventilated holes\", without the area)",
        c.pressure.pressure_mpa, c.pressure.ring_mm,
        c.pressure.holes < 0 ? std::string("all") : std::to_string(c.pressure.holes));
  }

  std::optional<DistalLoad> distal_load(const LoadCaseParams&, const CastFrame&) const override {
    return std::nullopt;
  }

  void build(const DesignLoadCase& c, const RimLoads&, fem::LoadCaseSpec& out) const override {
    out.fixed = {fem::triangle_selector(c.holes.fixed_triangles, "fixed rims")};
    out.pressure = {
        {c.params.pressure.pressure_mpa, fem::triangle_selector(c.holes.pressure_triangles, "hole rings"), c.holes.rings}};
  }

  nlohmann::json applied_json(const DesignLoadCase& c, const RimLoads&) const override {
    return {{"pressure_mpa", c.params.pressure.pressure_mpa}, {"ring_mm", c.params.pressure.ring_mm},
            {"holes_loaded", c.holes.loaded_holes.size()},    {"loaded_area_mm2", c.holes.loaded_area_mm2},
            {"total_force_n", c.holes.total_force_n},         {"fixed", "both rims"}};
  }

  std::string why_it_governs(const PeakPlace& peak) const override {
    return "the pressure round the loaded holes bends the wall locally; the peak is at a loaded hole's edge (at " +
           peak.at + ")";
  }
};

}  // namespace

const LoadCaseKind& hole_pressure_kind() {
  static const HolePressure kind;
  return kind;
}

LoadCaseParams paper_case_params(const LoadParams& load) {
  LoadCaseParams paper;
  paper.name = "paper";
  paper.kind = &hole_pressure_kind();
  paper.pressure = load;
  return paper;
}

}  // namespace orthocast::optimize
