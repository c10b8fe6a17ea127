// facexfer — every pair of points within a distance of each other.
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace fx {

//! Every pair (i, j), i < j, of finite rows of P with |P_i − P_j| ≤ radius, among the rows
//! `among` marks (all rows when `among` is empty); sorted. Serves welding (radius: the weld
//! tolerance) and contact finding (radius: the touching distance) alike. Preconditions:
//! radius ≥ 0; `among` empty or of #P entries. Throws nothing but std::bad_alloc.
std::vector<std::pair<int, int>> close_pairs(const Eigen::MatrixX3d& P, double radius, const std::vector<char>& among = {});

}  // namespace fx
