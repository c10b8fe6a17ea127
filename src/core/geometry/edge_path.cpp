#include "core/geometry/edge_path.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace fx {

std::vector<int> shortest_edge_path(const Eigen::MatrixX3d& V, const Adjacency& neighbours, int from, int to) {
  const auto n = static_cast<int>(V.rows());
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> previous(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  distance[from] = 0;
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    if (v == to) break;
    for (int w : neighbours[v])
      if (const double through = d + (V.row(v) - V.row(w)).norm(); through < distance[w])
        distance[w] = through, previous[w] = v, queue.emplace(through, w);
  }
  if (from != to && previous[to] < 0) return {};
  std::vector<int> path;
  for (int v = to; v >= 0; v = previous[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<int> edge_path_through(const Eigen::MatrixX3d& V, const Adjacency& neighbours, const std::vector<int>& points) {
  std::vector<int> line;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const std::vector<int> leg = shortest_edge_path(V, neighbours, points[k], points[k + 1]);
    if (leg.empty()) return {};
    line.insert(line.end(), leg.begin() + (k ? 1 : 0), leg.end());
  }
  return line;
}

}  // namespace fx
