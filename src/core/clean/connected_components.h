// facexfer — connected components of a triangle mesh.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fx {

enum class Connectivity {
  SharedVertex,  //!< triangles sharing any vertex are connected
  //! Triangles are connected only across an edge that exactly two triangles use. Pieces that
  //! merely touch the skin — lashes rooted on eyelid vertices, shells glued along a rim where the
  //! edge then has 3–4 triangles — stay separate even after welding.
  ManifoldEdge,
};

struct Components {
  std::vector<int> face_component;  //!< #F component id
  //! #V component id of the vertex's first triangle; -1 for vertices no triangle uses. (With
  //! ManifoldEdge a vertex may lie in several components.)
  std::vector<int> vertex_component;
  int count = 0;  //!< ids are 0..count-1, numbered by their first triangle
};

//! Labels the triangles of F (and, through them, the vertices) by connected component under
//! `connectivity`. Precondition: every index of F lies in [0, vertex_count). Throws nothing.
Components connected_components(const Eigen::MatrixX3i& F, int vertex_count,
                                Connectivity connectivity = Connectivity::SharedVertex);

}  // namespace fx
