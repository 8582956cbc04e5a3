// What the rim kinds share (private to optimize/load_case): the proximal rim's wall fixed, the kind's
// resultant spread over the distal rim's wall (fem::ResultantLoad), both walls found by rim_loads.
#pragma once

#include <nlohmann/json.hpp>

#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {

/// " (at X, a mm from the fixed rim and b mm from the loaded one)": where a rim case's peak is.
std::string rim_place(const PeakPlace& peak);

class RimCaseKind : public LoadCaseKind {
 public:
  LoadedPart loads() const override { return LoadedPart::rims; }
  void build(const DesignLoadCase& c, const RimLoads& rims, fem::LoadCaseSpec& out) const override;
  nlohmann::json applied_json(const DesignLoadCase& c, const RimLoads& rims) const override;

 protected:
  /// design.json's figures of the load itself (applied_json adds what holds the cast).
  virtual nlohmann::json load_json(const LoadCaseParams& c, const RimLoads& rims) const = 0;
};

}  // namespace orthocast::optimize
