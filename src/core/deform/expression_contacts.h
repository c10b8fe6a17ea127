// facexfer — an expression's contacts (lids that close, lips that press) kept on the target.
#pragma once

#include "core/deform/expression_transfer.h"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace fx {

struct ContactParams {
  //! Template units: two vertices touch in an expression when they come this close…
  double touching = 0;
  //! … having been at least this far apart in the neutral (lids that close on a blink, not
  //! neighbours on the same lid). Both must be set (> 0) for any contact to be found.
  double apart = 0;
  //! Template units: vertices that move less than this in the expression stay where the transfer
  //! put them (the correction fades out towards them).
  double still = 0;
};

//! Vertex pairs (i < j, sorted, both with `movable`, at least one moving by more than `still`)
//! that an expression brings into contact on the template: within `touching` of each other in
//! `expression`, farther than `apart` in `neutral`.
//! Preconditions: `neutral` and `expression` have the same rows, `movable` one entry per row.
std::vector<std::pair<int, int>> expression_contacts(const Eigen::MatrixX3d& neutral, const Eigen::MatrixX3d& expression,
                                                     const std::vector<char>& movable, const ContactParams& params);

//! For pieces riding on `region` (lashes, the tear line on a lid): every vertex of each connected
//! piece (by F) of non-`skin` vertices that comes within `reach` of a `region` vertex gets the
//! `region` vertex nearest it; every other vertex −1. Pieces farther away (teeth, the mouth
//! socket, the eyeballs' back) ride on nothing, though an expression may move them. Preconditions:
//! F indexes the rows of V; `region` and `skin` one entry per row; reach ≥ 0.
std::vector<int> riding_anchors(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const std::vector<char>& region,
                                const std::vector<char>& skin, double reach);

//! A transferred motion (transfer_motion of `template_motion`) corrected so that every contact
//! pair ends at about the offset the template has between them in the expression, carried by the
//! transfer (a vertex in several pairs gets the mean of their corrections): where the fitted
//! neutral's lids stand wider apart than the template's, the plain transfer of a blink leaves them
//! open by the difference. Each pair's mismatch is shared in proportion to how far each vertex
//! moves on the template (the upper lid closes a blink, the lower barely moves). The corrections
//! are spread smoothly (harmonic_fill) over the vertices of `region` that move by more than
//! `still`; they are zero on the rest of `region`, on the skin outside it and on still vertices,
//! and each moving vertex v with anchors[v] ≥ 0 (riding_anchors: lashes and other pieces riding on
//! the lids) takes its anchor's correction, so it stays on its lid. Returns `motion` as it is
//! without contacts. Preconditions: F indexes the rows of all matrices, which agree in count;
//! `region` and `anchors` have one entry per row, every contact lies in `region` and every anchor
//! in it too; `transfer` was prepared for this template and fitted neutral.
Eigen::MatrixX3d keep_contacts(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& fitted, const Eigen::MatrixX3d& motion,
                               const Eigen::MatrixX3d& template_neutral, const Eigen::MatrixX3d& template_motion,
                               const std::vector<std::pair<int, int>>& contacts, const ExpressionTransfer& transfer,
                               const std::vector<char>& region, const std::vector<int>& anchors,
                               const ContactParams& params);

}  // namespace fx
