// Dijkstra's shortest path on an implicit graph: the centerline's Voronoi graph (cost ∫ 1/R ds) and the
// opening gap's mesh-edge graph (cost = length) are the same algorithm with different edges and weights.
#pragma once

#include <functional>
#include <limits>
#include <queue>
#include <vector>

namespace orthocast::geometry {

/// Node sequence of a cheapest path from `source` to `target` over nodes 0..node_count-1, or empty when
/// `target` is unreachable. `for_each_edge(n, visit)` calls visit(m, weight >= 0) for every edge n -> m.
inline std::vector<int> shortest_path(
    int node_count, int source, int target,
    const std::function<void(int, const std::function<void(int, double)>&)>& for_each_edge) {
  std::vector<double> cost(node_count, std::numeric_limits<double>::infinity());
  std::vector<int> previous(node_count, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  cost[source] = 0;
  queue.push({0.0, source});
  while (!queue.empty()) {
    // Plain copies, not structured bindings: the lambda below captures them (clang 14 cannot capture bindings).
    const double d = queue.top().first;
    const int n = queue.top().second;
    queue.pop();
    if (n == target) break;
    if (d > cost[n]) continue;
    for_each_edge(n, [&](int m, double w) {
      if (d + w < cost[m]) {
        cost[m] = d + w;
        previous[m] = n;
        queue.push({cost[m], m});
      }
    });
  }
  if (target != source && previous[target] < 0) return {};
  std::vector<int> path;
  for (int n = target; n >= 0; n = previous[n]) {
    path.push_back(n);
    if (n == source) break;
  }
  return {path.rbegin(), path.rend()};
}

}  // namespace orthocast::geometry
