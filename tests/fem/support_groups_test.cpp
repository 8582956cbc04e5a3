// Load cases grouped by their supports: nested fixed sets share one group (and one factorization), fewest
// fixed nodes first; a case with prescribed displacements or other rollers has its own; each case's extra
// fixed dofs are a tail of the group's numbering.
#include <gtest/gtest.h>

#include <algorithm>

#include "fem/elasticity_internal.hpp"

namespace orthocast::fem::detail {
namespace {

LoadCase fixed(std::vector<int> nodes) {
  LoadCase c;
  c.fixed_nodes = std::move(nodes);
  return c;
}

TEST(SupportGroups, NestedFixedSetsShareAGroupFewestFirst) {
  LoadCase prescribed = fixed({0});
  prescribed.prescribed_nodes.push_back({5, Vec3(0.1, 0, 0)});
  const std::vector<LoadCase> cases = {fixed({0, 1, 2}), fixed({0, 1}), fixed({3, 4}), prescribed};
  const std::vector<SupportGroup> groups = group_by_supports(cases, 10);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].cases, (std::vector<int>{1, 0}));  // {0, 1} inside {0, 1, 2}
  EXPECT_EQ(groups[0].fixed_nodes[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(groups[1].cases, (std::vector<int>{2}));  // {3, 4} nests with neither
  EXPECT_EQ(groups[2].cases, (std::vector<int>{3}));  // prescribed displacements: alone
  EXPECT_THROW(group_by_supports({fixed({0, 12})}, 10), std::invalid_argument);
}

TEST(SupportGroups, EachCasesExtraFixedDofsAreATailOfTheNumbering) {
  const std::vector<LoadCase> cases = {fixed({0}), fixed({0, 1}), fixed({0, 1, 2})};
  const std::vector<SupportGroup> groups = group_by_supports(cases, 4);
  ASSERT_EQ(groups.size(), 1u);
  DofMap map;
  map.constrained.assign(12, 0);
  for (int k = 0; k < 3; ++k) map.constrained[k] = 1;  // node 0: the base case's support
  map.free_index.assign(12, -1);
  map.free_count = 9;
  const std::vector<int> held = number_for_group(groups[0], map);
  EXPECT_EQ(held, (std::vector<int>{0, 3, 6}));  // the second case holds node 1, the third nodes 1 and 2
  // Node 3 (free in every case) first, then node 2 (fixed by the third case only), then node 1 (by both).
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(map.free_index[9 + k], 3);
    EXPECT_GE(map.free_index[6 + k], 3);
    EXPECT_LT(map.free_index[6 + k], 6);
    EXPECT_GE(map.free_index[3 + k], 6);
  }
  std::vector<int> rows(map.free_index.begin() + 3, map.free_index.end());
  std::sort(rows.begin(), rows.end());
  for (int r = 0; r < 9; ++r) EXPECT_EQ(rows[r], r);  // a permutation of the free rows
}

}  // namespace
}  // namespace orthocast::fem::detail
