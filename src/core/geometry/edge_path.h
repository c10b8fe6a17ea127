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

//! The shortest edge paths through `points` in order, joined (each joint once): a lip's or a
//! lid's contact line through its landmark vertices. Empty when one leg cannot be walked.
std::vector<int> edge_path_through(const Eigen::MatrixX3d& V, const Adjacency& neighbours, const std::vector<int>& points);

}  // namespace fx
