// A force at the hand: the resultant on the distal rim's wall, the proximal rim fixed - the cast bends as a
// cantilever (Chen 2020's 400 N in four directions; the "clinical" preset).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/paper_load_case.hpp"
#include "optimize/load_case/rim_case_kind.hpp"

namespace orthocast::optimize {
namespace {

// The directions a force can be named by, in the cast's frame at the distal rim.
const std::vector<std::string>& named_directions() {
  static const std::vector<std::string> names = {"toward_marker", "away_from_marker", "across_positive",
                                                 "across_negative"};
  return names;
}

class RimForce final : public RimCaseKind {
 public:
  const char* name() const override { return "rim_force"; }
  std::vector<std::string> keys() const override { return {"force_n", "direction"}; }

  void read(const JsonReader& item, const LoadParams&, LoadCaseParams& c) const override {
    if (!item.has("force_n") || !item.has("direction"))
      throw std::invalid_argument("'" + item.path() + "' (" + name() +
                                  ") needs \"force_n\" (N) and a \"direction\"");
    item.number("force_n", c.force_n, 0.0, 1e6, true);
    const nlohmann::json& d = item.at("direction");
    if (d.is_string()) {
      c.direction = d.get<std::string>();
      if (std::find(named_directions().begin(), named_directions().end(), c.direction) ==
          named_directions().end())
        throw std::invalid_argument("'" + item.key_path("direction") + "' \"" + c.direction +
                                    "\" is not a direction: use [x, y, z] or \"toward_marker\", "
                                    "\"away_from_marker\", \"across_positive\", \"across_negative\"");
    } else {
      item.vec3("direction", c.direction_vector, true);
      c.direction_vector.normalize();
    }
  }
  void write(const LoadCaseParams& c, nlohmann::json& item) const override {
    item["force_n"] = c.force_n;
    item["direction"] = c.direction.empty() ? to_json(c.direction_vector) : nlohmann::json(c.direction);
  }

  // 400 N at the hand in flexion, extension, radial and ulnar deviation (Chen et al. 2020 and the
  // lattice-cast studies after it), here on the distal rim.
  std::vector<LoadCaseParams> preset_cases(const std::string& preset) const override {
    std::vector<LoadCaseParams> cases;
    if (preset != "clinical") return cases;
    for (const std::string& d : named_directions()) {
      LoadCaseParams f;
      f.name = "force_" + d;
      f.kind = this;
      f.force_n = 400;
      f.direction = d;
      cases.push_back(f);
    }
    return cases;
  }

  std::string summary() const override {
    return "`force_n` N on the distal rim's wall along `direction` ([x, y, z] in scan coordinates, or one of "
           "\"toward_marker\", \"away_from_marker\", \"across_positive\", \"across_negative\" in the cast's "
           "frame), the proximal rim fixed";
  }

  std::string describe(const LoadCaseParams& c) const override {
    return fmt::format("{:.0f} N on the distal rim, {}, the proximal rim fixed", c.force_n,
                       c.direction.empty() ? std::string("along the given vector") : c.direction);
  }

  // The force in scan coordinates: a named direction needs the marker's side; a rim force is a bending case,
  // so a direction within 25 degrees of the axis (an axial load) is refused.
  std::optional<DistalLoad> distal_load(const LoadCaseParams& c, const CastFrame& frame) const override {
    geometry::Vec3 direction = c.direction_vector;
    if (!c.direction.empty()) {
      if (!frame.toward_marker)
        throw std::invalid_argument("load case '" + c.name + "': direction \"" + c.direction +
                                    "\" is named in the cast's frame, which needs a \"marker\"; give the "
                                    "direction as [x, y, z] instead");
      const geometry::Vec3 m = *frame.toward_marker, across = frame.axis.cross(m);
      if (c.direction == "toward_marker")
        direction = m;
      else if (c.direction == "away_from_marker")
        direction = -m;
      else if (c.direction == "across_positive")
        direction = across;
      else
        direction = -across;
    }
    if (std::abs(direction.normalized().dot(frame.axis)) > std::cos(25.0 * M_PI / 180.0))
      throw std::invalid_argument("load case '" + c.name +
                                  "': its force is within 25 degrees of the cast's axis; a rim force bends "
                                  "the cast - give a direction across the axis");
    return DistalLoad{c.force_n * direction.normalized(), 0.0};
  }

  std::string why_it_governs(const PeakPlace& peak) const override {
    if (peak.from_distal_mm < peak.from_proximal_mm / 3)
      return "its peak is near the loaded rim" + rim_place(peak) +
             ", where the bending moment is small: the load enters the wall there (a traction on the rim's wall, "
             "the band of fea.exclude_near_supports_mm round it left out), so the figure is decided by how the "
             "load is introduced rather than by the cast's bending - read it with that in mind";
    return "a force at the distal rim bends the cast as a cantilever from the fixed rim, the bending moment "
           "growing toward it; its peak" +
           rim_place(peak);
  }

 protected:
  nlohmann::json load_json(const LoadCaseParams& c, const RimLoads& rims) const override {
    return {{"force_n", to_json(distal_load(c, rims)->force_n)},
            {"direction", c.direction.empty() ? nlohmann::json("given") : nlohmann::json(c.direction)}};
  }
};

}  // namespace

const LoadCaseKind& rim_force_kind() {
  static const RimForce kind;
  return kind;
}

}  // namespace orthocast::optimize
