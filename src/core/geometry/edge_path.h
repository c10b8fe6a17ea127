// facexfer — the shortest path between two vertices along a mesh's edges.
#pragma once

#include "core/geometry/adjacency.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

//! The vertices of the shortest path from `from` to `to` along the edges `neighbours` lists
//! (Dijkstra 1959, edge lengths measured on V), `from` first and `to` last; empty when `to`
//! cannot be reached. Preconditions: both ids are rows of V; `neighbours` has V's rows.
std::vector<int> shortest_edge_path(const Eigen::MatrixX3d& V, const Adjacency& neighbours, int from, int to);

}  // namespace fx
