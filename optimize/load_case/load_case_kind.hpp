// A kind of load case - the paper's pressure round the holes, a force or a torque at the distal rim, and
// whatever comes next - as one struct: its config keys (read, checked, written), its preset cases, its FE
// case on a design's fea model, and how the outputs describe it. Each kind lives in its own file and is
// registered once (load_case_kinds.cpp); the config, the design, the search models, the outputs, the report
// and the CLI ask the registry, so adding a kind is its file, a line there and, for parameters no kind has, their
// fields in LoadCaseParams.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.hpp"

namespace orthocast::fem {
struct LoadCaseSpec;
}

namespace orthocast::optimize {

struct LoadParams;
struct LoadCaseParams;
struct CastFrame;
struct RimLoads;
struct DesignLoadCase;
class JsonReader;

/// What a case loads, which decides the fea-model faces it needs and the search model that can hold it:
/// rings on the outer surface round ventilation holes (the paper's case; the search patch), or the distal
/// rim with the proximal one held (the shell model).
enum class LoadedPart { hole_rings, rims };

/// A resultant on the distal rim's wall, in scan coordinates: what a rim case applies.
struct DistalLoad {
  geometry::Vec3 force_n = geometry::Vec3::Zero();
  double torque_nmm = 0;  ///< about the cast's axis (right-handed)
};

/// Where a case's governing peak is, for the report: the point in words and its distances from the two rims.
struct PeakPlace {
  std::string at;                ///< "(x, y, z)"
  double from_proximal_mm = 0;  ///< the rim the rim cases fix
  double from_distal_mm = 0;    ///< the rim the rim cases load
};

class LoadCaseKind {
 public:
  virtual ~LoadCaseKind() = default;
  /// Its "kind" in a "load_cases" item, loads.json and the outputs.
  virtual const char* name() const = 0;
  virtual LoadedPart loads() const = 0;
  /// Its own keys in a "load_cases" item (besides name, kind and max_displacement_mm).
  virtual std::vector<std::string> keys() const = 0;
  /// Reads and checks its keys into `c`; `defaults` are the config's "load" section.
  /// @throws std::invalid_argument naming the key path.
  virtual void read(const JsonReader& item, const LoadParams& defaults, LoadCaseParams& c) const = 0;
  /// Writes its keys, as read() reads them.
  virtual void write(const LoadCaseParams& c, nlohmann::json& item) const = 0;
  /// The cases it adds to a named "load_preset" (none by default).
  virtual std::vector<LoadCaseParams> preset_cases(const std::string& preset) const;
  /// What any case of this kind applies and what holds the cast, one clause (the config reference).
  virtual std::string summary() const = 0;
  /// One line for the report's list of cases: what it applies and what holds the cast.
  virtual std::string describe(const LoadCaseParams& c) const = 0;
  /// A rim case's resultant on this design (none for a case on the holes).
  /// @throws std::invalid_argument where the case cannot be applied to this frame (named in the message).
  virtual std::optional<DistalLoad> distal_load(const LoadCaseParams& c, const CastFrame& frame) const = 0;
  /// The case on a design's fea model: supports and loads (`c.holes` for a case on the holes, `rims` for a
  /// rim case). @throws std::invalid_argument where the fea model lacks what the case loads.
  virtual void build(const DesignLoadCase& c, const RimLoads& rims, fem::LoadCaseSpec& out) const = 0;
  /// design.json's entry beyond name and kind: what it applies on this design and what it holds.
  virtual nlohmann::json applied_json(const DesignLoadCase& c, const RimLoads& rims) const = 0;
  /// The report's clause on why this case's peak governs, given where the peak is.
  virtual std::string why_it_governs(const PeakPlace& peak) const = 0;
};

/// Every kind, in registration order (the paper's first).
const std::vector<const LoadCaseKind*>& load_case_kinds();
/// The kind named `name`, or nullptr.
const LoadCaseKind* find_load_case_kind(std::string_view name);
/// The kinds' names for messages, "\"a\", \"b\" or \"c\"": every kind's, or those that load `part`.
std::string load_case_kind_list(std::optional<LoadedPart> part = std::nullopt);
/// The case a design gets when its config names none: the paper's, on `load`.
LoadCaseParams paper_case_params(const LoadParams& load);

}  // namespace orthocast::optimize
