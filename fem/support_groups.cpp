// Load cases grouped by their supports, so that the cases whose fixed sets nest share one factorization
// (solve_elasticity_cases): the extra fixed dofs of each are a tail of the group's numbering, held at zero.
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "fem/elasticity_internal.hpp"

namespace orthocast::fem::detail {

namespace {

bool same_rollers(const LoadCase& a, const LoadCase& b) {
  if (a.roller_nodes.size() != b.roller_nodes.size()) return false;
  for (std::size_t i = 0; i < a.roller_nodes.size(); ++i)
    if (a.roller_nodes[i].node != b.roller_nodes[i].node ||
        a.roller_nodes[i].normal != b.roller_nodes[i].normal)
      return false;
  return true;
}

bool nested(const std::vector<int>& a, const std::vector<int>& b) {
  return std::includes(a.begin(), a.end(), b.begin(), b.end()) ||
         std::includes(b.begin(), b.end(), a.begin(), a.end());
}

}  // namespace

std::vector<SupportGroup> group_by_supports(const std::vector<LoadCase>& cases, std::size_t nodes) {
  std::vector<SupportGroup> groups;
  for (int c = 0; c < static_cast<int>(cases.size()); ++c) {
    std::vector<int> fixed = cases[c].fixed_nodes;
    for (int v : fixed)
      if (v < 0 || static_cast<std::size_t>(v) >= nodes)
        throw std::invalid_argument("fixed node index out of range");
    std::sort(fixed.begin(), fixed.end());
    fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
    SupportGroup* home = nullptr;
    const auto prescribes = [&](int k) { return !cases[k].prescribed_nodes.empty(); };
    for (SupportGroup& g : groups)
      if (!prescribes(c) && !prescribes(g.cases.front()) && same_rollers(cases[g.cases.front()], cases[c]) &&
          std::all_of(g.fixed_nodes.begin(), g.fixed_nodes.end(),
                      [&](const auto& f) { return nested(f, fixed); })) {
        home = &g;
        break;
      }
    if (!home) home = &groups.emplace_back();
    home->cases.push_back(c);
    home->fixed_nodes.push_back(std::move(fixed));
  }
  for (SupportGroup& g : groups) {  // fewest fixed nodes first (nested sets: by size is by inclusion)
    std::vector<int> order(g.cases.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return g.fixed_nodes[a].size() < g.fixed_nodes[b].size(); });
    SupportGroup sorted;
    for (int i : order) sorted.cases.push_back(g.cases[i]), sorted.fixed_nodes.push_back(g.fixed_nodes[i]);
    g = std::move(sorted);
  }
  return groups;
}

// The group's numbering: the base case's free dofs, those that more-constrained cases fix numbered last -
// the dofs the first extra set fixes at the very end, so that every case's extra dofs are a tail of the
// numbering. Returns per case how many trailing unknowns it holds at zero.
std::vector<int> number_for_group(const SupportGroup& g, DofMap& map) {
  const std::size_t dofs = map.constrained.size();
  const int levels = static_cast<int>(g.cases.size());
  std::vector<int> key(dofs, 0);  // 0: free in every case; else the level (later = higher key) it is fixed at
  for (int level = levels - 1; level >= 1; --level)
    for (int v : g.fixed_nodes[level])
      for (int k = 0; k < 3; ++k)
        if (!map.constrained[3 * v + k]) key[3 * v + k] = levels - level;
  // key levels - level for the dofs first fixed at `level` (the loop's last write wins: the lowest level)
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < dofs; ++i)
    if (!map.constrained[i]) free.push_back(i);
  std::stable_sort(free.begin(), free.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  for (std::size_t r = 0; r < free.size(); ++r) map.free_index[free[r]] = static_cast<int>(r);
  std::vector<int> held(levels, 0);
  for (int level = 1; level < levels; ++level) {
    int count = 0;
    for (std::size_t i = 0; i < dofs; ++i) count += key[i] >= levels - level;
    held[level] = count;
  }
  return held;
}

}  // namespace orthocast::fem::detail
