// facexfer — rebuilding, in the template's own local shape, the skin a viewer would see turned
// inside out: a scan's smooth ear pressing the template's ear bowl open, a transferred
// expression baring the back of a nostril's wall or of the crease under the lip.
#pragma once

#include "render/camera.h"
#include "render/visible_inside_out.h"

#include <Eigen/Core>

#include <vector>

namespace fx::pipeline {

struct FaceTemplate;

struct VisibleRepairParams {
  //! Render–rebuild rounds at most; a round that does not lessen the inside-out pixels is undone.
  //! Four reach 0.32 IOD at most: on the dev heads a nostril bared by mouthRight needs that
  //! (0.16 halves it), and a fifth round (0.64: most of the face) adds little.
  int rounds = 4;
  //! The skin rebuilt in a round: within this many inter-ocular distances of a corner of a
  //! triangle seen inside-out; each round after one that leaves some reaches twice as far, to
  //! take in what should hide them (an ear's rim, a nostril's wing, the lip above a crease).
  double reach_iod = 0.04;
  //! The views: the review's, at its resolution (the cost is in the triangles, not the pixels:
  //! 128 px costs the same and misses small patches the review then flags).
  render::VisibleInsideOutParams views = [] {
    render::VisibleInsideOutParams v;
    v.size = 256;
    v.per_triangle = true;
    return v;
  }();
};

struct VisibleRepair {
  Eigen::MatrixX3d V;        //!< the shape, rebuilt where it was seen inside-out
  long pixels_before = 0;    //!< inside-out skin pixels over the views, before
  long pixels_after = 0;     //!< and after (at the repair's resolution)
  std::vector<int> rebuilt;  //!< the vertices rebuilt, ascending
  int rounds = 0;            //!< rounds kept
  //! The last drawing of V (over tmpl.review's regions): what the review would measure.
  render::VisibleInsideOut seen;
};

//! A drawing to draw against (render::VisibleInsideOutInput::baseline): a shape of the same
//! template and its drawing from the same views (render::VisibleInsideOutParams::keep_ids), such as
//! the repaired neutral's, against which an expression is redrawn only where it moves.
struct VisibleBaseline {
  const Eigen::MatrixX3d* V = nullptr;
  const render::VisibleInsideOut* drawing = nullptr;  //!< drawn with keep_ids
};

//! Draws `shape` (template topology, target frame) as render::visible_inside_out does for the
//! review (tmpl.review's opaque groups, its skin scored, around `face`) and, where skin is seen
//! facing away, rebuilds the skin around it in the local shape of `reference` (the template's
//! same shape placed in the target's frame by the fit's similarity) by Laplacian editing
//! (core/deform/laplacian: Sorkine et al. 2004), the rest fixed. The template itself shows no
//! such pixel, so its local shape there is one that hides what it should. `interocular` is the
//! target's (target units). Returns `shape` unchanged when nothing is seen inside-out.
//! With `baseline`, each drawing redraws only around the vertices that differ from it (the same
//! figures, for less). Preconditions: shape and reference have the template's vertex count;
//! face.radius > 0.
VisibleRepair repair_visible_inside_out(const FaceTemplate& tmpl, const Eigen::MatrixX3d& shape,
                                        const Eigen::MatrixX3d& reference, const render::FaceView& face, double interocular,
                                        const VisibleRepairParams& params = {}, const VisibleBaseline& baseline = {});

}  // namespace fx::pipeline
