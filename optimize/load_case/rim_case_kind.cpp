#include "optimize/load_case/rim_case_kind.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "optimize/load_case/paper_load_case.hpp"

namespace orthocast::optimize {

std::string rim_place(const PeakPlace& peak) {
  return fmt::format(" (at {}, {:.1f} mm from the fixed rim and {:.1f} mm from the loaded one)", peak.at,
                     peak.from_proximal_mm, peak.from_distal_mm);
}

void RimCaseKind::build(const DesignLoadCase& c, const RimLoads& rims, fem::LoadCaseSpec& out) const {
  require_rim_walls(rims, c.params.name);
  out.fixed = {fem::triangle_selector(rims.proximal_triangles, "proximal rim")};
  const DistalLoad applied = distal_load(c.params, rims).value();
  fem::ResultantLoad load;
  load.faces = fem::triangle_selector(rims.distal_triangles, "distal rim");
  load.axis = rims.axis;
  load.force_n = applied.force_n;
  load.torque_nmm = applied.torque_nmm;
  out.resultants = {load};
}

nlohmann::json RimCaseKind::applied_json(const DesignLoadCase& c, const RimLoads& rims) const {
  nlohmann::json j = load_json(c.params, rims);
  j["fixed"] = "proximal rim";
  return j;
}

}  // namespace orthocast::optimize
