#include "core/deform/expression_contacts.h"

#include "core/deform/laplacian.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace fx {

namespace {

// Integer cell of a uniform grid with cells of size `cell`, packed into one key.
std::int64_t cell_key(const Eigen::Vector3d& p, double cell, int dx = 0, int dy = 0, int dz = 0) {
  const auto c = [&](int k, int d) { return static_cast<std::int64_t>(std::floor(p(k) / cell)) + d; };
  constexpr std::int64_t kSpan = 1 << 20;  // ±2^19 cells per axis: far beyond a face
  return ((c(0, dx) + kSpan / 2) * kSpan + (c(1, dy) + kSpan / 2)) * kSpan + (c(2, dz) + kSpan / 2);
}

}  // namespace

std::vector<std::pair<int, int>> expression_contacts(const Eigen::MatrixX3d& neutral, const Eigen::MatrixX3d& expression,
                                                     const std::vector<char>& movable, const ContactParams& params) {
  assert(neutral.rows() == expression.rows() && movable.size() == static_cast<std::size_t>(neutral.rows()));
  std::vector<std::pair<int, int>> out;
  if (params.touching <= 0 || params.apart <= 0) return out;
  // A pair that comes into contact has a vertex that moves (two still ones stay as far apart):
  // search around the moving ones among all.
  const double moved2 = params.still * params.still;
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  std::vector<char> moves(neutral.rows(), 0);
  for (Eigen::Index v = 0; v < neutral.rows(); ++v) {
    if (!movable[v]) continue;
    moves[v] = (expression.row(v) - neutral.row(v)).squaredNorm() > moved2;
    grid[cell_key(expression.row(v).transpose(), params.touching)].push_back(static_cast<int>(v));
  }
  const double touching2 = params.touching * params.touching, apart2 = params.apart * params.apart;
  for (Eigen::Index i = 0; i < neutral.rows(); ++i) {
    if (!moves[i]) continue;
    const Eigen::Vector3d p = expression.row(i).transpose();
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto cell = grid.find(cell_key(p, params.touching, dx, dy, dz));
          if (cell == grid.end()) continue;
          for (int j : cell->second)
            if ((moves[j] ? i < j : i != j) && (expression.row(j).transpose() - p).squaredNorm() < touching2 &&
                (neutral.row(j) - neutral.row(i)).squaredNorm() > apart2)
              out.emplace_back(std::min<int>(static_cast<int>(i), j), std::max<int>(static_cast<int>(i), j));
        }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::MatrixX3d keep_contacts(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& fitted, const Eigen::MatrixX3d& motion,
                               const Eigen::MatrixX3d& template_neutral, const Eigen::MatrixX3d& template_motion,
                               const std::vector<std::pair<int, int>>& contacts, const ExpressionTransfer& transfer,
                               const std::vector<char>& region, const std::vector<char>& skin, const ContactParams& params) {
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
  // Pieces riding on the lids (lashes) move as the region vertex nearest them does.
  std::vector<int> region_ids;
  for (Eigen::Index v = 0; v < n; ++v)
    if (region[v]) region_ids.push_back(static_cast<int>(v));
  for (Eigen::Index v = 0; v < n; ++v) {
    if (skin[v] || region[v] || !moves(v)) continue;
    int nearest = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int u : region_ids)
      if (const double d = (template_neutral.row(u) - template_neutral.row(v)).squaredNorm(); d < best)
        best = d, nearest = u;
    if (nearest >= 0) correction.row(v) = correction.row(nearest);
  }
  return motion + correction;
}

}  // namespace fx
