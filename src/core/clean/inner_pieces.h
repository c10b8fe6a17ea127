// facexfer — tell the outer skin from dangling inner pieces (eyeballs, teeth, lashes, shells).
#pragma once

#include "core/clean/connected_components.h"

#include <Eigen/Core>

#include <vector>

namespace fx {

struct PieceParams {
  //! A component whose area is below this fraction of the largest component's area is a piece
  //! (tooth, eyeball, lash strip, scan debris), never skin.
  double min_skin_area_fraction = 0.01;
  //! A larger component is skin only if it is open to the outside: the fraction of rays from
  //! points on it that escape the largest component must reach this. The default lies between
  //! enclosed pieces, which see out through the lid opening at most, and an outer surface, which
  //! sees at least a half-space (docs/algorithms.md#measured-reasons-for-the-defaults).
  double min_openness = 0.35;
  int openness_samples = 32;     //!< points per component (triangle centroids, spread evenly)
  int openness_directions = 64;  //!< rays per point (Fibonacci sphere)
};

enum class PieceFate {
  Skin,    //!< kept: part of the outer surface to fit
  Small,   //!< dropped: too small to be skin
  Inside,  //!< dropped: enclosed by the skin (hidden from outside)
};

//! "skin", "small" or "inside".
const char* to_string(PieceFate fate);

struct Piece {
  //! Id in the Components it was classified from.
  int component = -1;
  //! Distinct vertices of its triangles.
  int vertices = 0;
  int triangles = 0;
  //! Squared mesh units.
  double area = 0;
  double area_fraction = 0;                            //!< of the largest component
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  //!< area-weighted
  double openness = -1;                                //!< fraction of escaping rays; -1 when not evaluated
  PieceFate fate = PieceFate::Skin;
};

struct PieceResult {
  std::vector<Piece> pieces;        //!< one per component, largest area first
  std::vector<bool> keep_triangle;  //!< #F true for triangles of skin components
};

//! Decides, per connected component, whether it is outer skin or a dangling piece to remove. The
//! largest component (by area) is skin; others by the size and then the openness test of
//! PieceParams (rays cast against the largest component only). Precondition: F indexes rows of
//! V and `components` was computed from this F. Throws nothing.
PieceResult classify_pieces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Components& components,
                            const PieceParams& params = {});

}  // namespace fx
