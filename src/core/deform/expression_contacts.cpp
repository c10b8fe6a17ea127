#include "core/deform/expression_contacts.h"

#include "core/deform/laplacian.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/close_pairs.h"

#include <cassert>
#include <limits>

namespace fx {

std::vector<std::pair<int, int>> expression_contacts(const Eigen::MatrixX3d& neutral, const Eigen::MatrixX3d& expression,
                                                     const std::vector<char>& movable, const ContactParams& params) {
  assert(neutral.rows() == expression.rows() && movable.size() == static_cast<std::size_t>(neutral.rows()));
  std::vector<std::pair<int, int>> out;
  if (params.touching <= 0 || params.apart <= 0) return out;
  // A pair that comes into contact has a vertex that moves (two still ones stay as far apart):
  // search around the moving ones among all.
  const double moved2 = params.still * params.still, apart2 = params.apart * params.apart;
  const auto moves = [&](int v) { return (expression.row(v) - neutral.row(v)).squaredNorm() > moved2; };
  for (const auto& [i, j] : close_pairs(expression, params.touching, movable))
    if ((moves(i) || moves(j)) && (neutral.row(j) - neutral.row(i)).squaredNorm() > apart2) out.emplace_back(i, j);
  return out;
}

std::vector<int> riding_anchors(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const std::vector<char>& region,
                                const std::vector<char>& skin, double reach) {
  const auto n = static_cast<int>(V.rows());
  assert(region.size() == static_cast<std::size_t>(n) && skin.size() == static_cast<std::size_t>(n));
  std::vector<int> anchors(n, -1), region_ids;
  for (int v = 0; v < n; ++v)
    if (region[v]) region_ids.push_back(v);
  if (region_ids.empty()) return anchors;
  // Each vertex's nearest region vertex, once per template: a plain search (a few thousand
  // non-skin vertices near the eyes against the region's) is fast enough for that.
  const auto nearest = [&](int v) {
    int best_u = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int u : region_ids)
      if (const double d = (V.row(u) - V.row(v)).squaredNorm(); d < best) best = d, best_u = u;
    return std::pair{best_u, best};
  };
  const Adjacency vv = vertex_vertex_adjacency(F, n);
  std::vector<char> not_skin(n, 0);
  for (int v = 0; v < n; ++v) not_skin[v] = !skin[v];
  for (const std::vector<int>& piece : marked_pieces(vv, not_skin)) {
    std::vector<std::pair<int, double>> near(piece.size());
    bool rides = false;
    for (std::size_t i = 0; i < piece.size(); ++i) {
      near[i] = nearest(piece[i]);
      rides = rides || near[i].second <= reach * reach;
    }
    if (rides)
      for (std::size_t i = 0; i < piece.size(); ++i) anchors[piece[i]] = near[i].first;
  }
  return anchors;
}

Eigen::MatrixX3d keep_contacts(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& fitted, const Eigen::MatrixX3d& motion,
                               const Eigen::MatrixX3d& template_neutral, const Eigen::MatrixX3d& template_motion,
                               const std::vector<std::pair<int, int>>& contacts, const ExpressionTransfer& transfer,
                               const std::vector<char>& region, const std::vector<int>& anchors,
                               const ContactParams& params) {
  if (contacts.empty()) return motion;
  const Eigen::Index n = motion.rows();
  Eigen::MatrixX3d correction = Eigen::MatrixX3d::Zero(n, 3);
  Eigen::VectorXd shares = Eigen::VectorXd::Zero(n);  // pairs each vertex is in: corrections averaged
  for (const auto& [i, j] : contacts) {
    assert(region[i] && region[j]);
    const Eigen::Vector3d template_offset =
        (template_neutral.row(j) + template_motion.row(j) - template_neutral.row(i) - template_motion.row(i)).transpose();
    const Eigen::Vector3d wanted = 0.5 * (transfer.map[i] + transfer.map[j]) * template_offset;
    const Eigen::Vector3d now = (fitted.row(j) + motion.row(j) - fitted.row(i) - motion.row(i)).transpose();
    const double mi = template_motion.row(i).norm(), mj = template_motion.row(j).norm();
    const double wi = mi + mj > 0 ? mi / (mi + mj) : 0.5;
    const Eigen::Vector3d mismatch = wanted - now;  // j − i must grow by this
    correction.row(i) -= wi * mismatch.transpose();
    correction.row(j) += (1 - wi) * mismatch.transpose();
    shares(i) += 1, shares(j) += 1;
  }
  // Known: the contacts (their averaged corrections) and everything outside the moving part of
  // the region (zero); the moving region is filled in smoothly.
  std::vector<char> known(n, 1);
  const double still2 = params.still * params.still;
  const auto moves = [&](Eigen::Index v) { return template_motion.row(v).squaredNorm() > still2; };
  for (Eigen::Index v = 0; v < n; ++v) {
    if (shares(v) > 0)
      correction.row(v) /= shares(v);
    else if (region[v] && moves(v))
      known[v] = 0;
  }
  correction = harmonic_fill(F, correction, known);
  // Pieces riding on the lids (lashes) move as the region vertex they ride on does.
  for (Eigen::Index v = 0; v < n; ++v)
    if (anchors[v] >= 0 && !region[v] && moves(v)) correction.row(v) = correction.row(anchors[v]);
  return motion + correction;
}

}  // namespace fx
