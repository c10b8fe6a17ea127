// facexfer — Loop subdivision: a smooth, finer stand-in of a coarse triangle mesh.
#pragma once

#include <Eigen/Core>

#include <array>
#include <vector>

namespace fx {

struct Subdivision {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;  //!< four per input triangle, in input order (see loop_subdivide)
  //! Per output vertex: the input vertex it moves (twice that id), or the input edge it splits.
  std::vector<std::array<int, 2>> origin;
};

//! One step of Loop subdivision (C. Loop, "Smooth Subdivision Surfaces Based on Triangles",
//! MSc thesis, University of Utah, 1987, with Loop's own β): each triangle (a, b, c)
//! becomes (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca) — output triangle 4t + k for
//! k = 0…3 — with ab the vertex that splits edge a–b. Edge vertices take 3/8 of their edge's ends
//! and 1/8 of the two opposite corners; old vertices move towards their neighbours by Loop's β.
//! Edges used by one triangle, or by more than two (a scan's non-manifold seams), are creases:
//! their vertices follow the cubic B-spline rule along them, (a + b) / 2 and 6/8 v + 1/8 of its
//! two crease neighbours; a vertex on more or fewer than two creases stays. Orientation is kept.
//! Precondition: F indexes rows of V.
Subdivision loop_subdivide(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace fx
