// A twist at the hand: a torque about the cast's axis on the distal rim's wall, the proximal rim fixed - the
// wall carries it in shear (±1 N m of pronation and supination; the "clinical" preset).
#include <fmt/format.h>

#include <stdexcept>

#include "optimize/config/json_schema.hpp"
#include "optimize/load_case/paper_load_case.hpp"
#include "optimize/load_case/rim_case_kind.hpp"

namespace orthocast::optimize {
namespace {

class RimTorque final : public RimCaseKind {
 public:
  const char* name() const override { return "rim_torque"; }
  std::vector<std::string> keys() const override { return {"torque_nmm"}; }

  void read(const JsonReader& item, const LoadParams&, LoadCaseParams& c) const override {
    if (!item.has("torque_nmm"))
      throw std::invalid_argument("'" + item.path() + "' (" + name() + ") needs \"torque_nmm\" (N mm)");
    item.number("torque_nmm", c.torque_nmm, -1e9, 1e9);
    if (c.torque_nmm == 0) throw std::invalid_argument("'" + item.key_path("torque_nmm") + "' must not be 0");
  }
  void write(const LoadCaseParams& c, nlohmann::json& item) const override {
    item["torque_nmm"] = c.torque_nmm;
  }

  // ±1 N m of pronation and supination.
  std::vector<LoadCaseParams> preset_cases(const std::string& preset) const override {
    std::vector<LoadCaseParams> cases;
    if (preset != "clinical") return cases;
    for (double sign : {1.0, -1.0}) {
      LoadCaseParams t;
      t.name = sign > 0 ? "torque_positive" : "torque_negative";
      t.kind = this;
      t.torque_nmm = sign * 1000;
      cases.push_back(t);
    }
    return cases;
  }

  std::string summary() const override {
    return "`torque_nmm` N·mm about the cast's axis (right-handed) on the distal rim's wall, the proximal "
           "rim fixed";
  }

  std::string describe(const LoadCaseParams& c) const override {
    return fmt::format("{:.0f} N mm about the cast's axis on the distal rim, the proximal rim fixed",
                       c.torque_nmm);
  }

  std::optional<DistalLoad> distal_load(const LoadCaseParams& c, const CastFrame&) const override {
    return DistalLoad{geometry::Vec3::Zero(), c.torque_nmm};
  }

  std::string why_it_governs(const PeakPlace& peak) const override {
    return "a twist about the axis shears the wall; the shear concentrates at the holes' edges; its peak" +
           rim_place(peak);
  }

 protected:
  nlohmann::json load_json(const LoadCaseParams& c, const RimLoads&) const override {
    return {{"torque_nmm", c.torque_nmm}, {"about", "the axis"}};
  }
};

}  // namespace

const LoadCaseKind& rim_torque_kind() {
  static const RimTorque kind;
  return kind;
}

}  // namespace orthocast::optimize
