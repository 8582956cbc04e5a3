// The one registration of the load-case kinds (load_case_kind.hpp): a new kind is its own file and a line
// here.
#include <algorithm>

#include "optimize/config/config.hpp"
#include "optimize/load_case/load_case_kind.hpp"

namespace orthocast::optimize {

const LoadCaseKind& hole_pressure_kind();  // hole_pressure.cpp
const LoadCaseKind& rim_force_kind();      // rim_force.cpp
const LoadCaseKind& rim_torque_kind();     // rim_torque.cpp

const std::vector<const LoadCaseKind*>& load_case_kinds() {
  static const std::vector<const LoadCaseKind*> kinds = {&hole_pressure_kind(), &rim_force_kind(),
                                                         &rim_torque_kind()};
  return kinds;
}

const LoadCaseKind* find_load_case_kind(std::string_view name) {
  const auto& kinds = load_case_kinds();
  const auto it =
      std::find_if(kinds.begin(), kinds.end(), [&](const LoadCaseKind* k) { return name == k->name(); });
  return it == kinds.end() ? nullptr : *it;
}

std::string load_case_kind_list(std::optional<LoadedPart> part) {
  std::vector<const LoadCaseKind*> kinds;
  for (const LoadCaseKind* k : load_case_kinds())
    if (!part || k->loads() == *part) kinds.push_back(k);
  std::string list;
  for (std::size_t i = 0; i < kinds.size(); ++i)
    list += (i == 0                  ? ""
             : i + 1 == kinds.size() ? " or "
                                     : ", ") +
            std::string("\"") + kinds[i]->name() + "\"";
  return list;
}

const LoadCaseKind& default_load_case_kind() { return *load_case_kinds().front(); }

std::vector<LoadCaseParams> LoadCaseKind::preset_cases(const std::string&) const { return {}; }

bool LoadCaseParams::loads_hole_rings() const { return kind->loads() == LoadedPart::hole_rings; }

const char* LoadCaseParams::kind_name() const { return kind->name(); }

}  // namespace orthocast::optimize
