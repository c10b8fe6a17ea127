#include "pipeline/visible_repair.h"

#include "core/deform/laplacian.h"
#include "pipeline/face_template.h"

#include <algorithm>
#include <cassert>

namespace fx::pipeline {

namespace {

render::VisibleInsideOut draw(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, const render::FaceView& face,
                              const VisibleRepairParams& params, const VisibleBaseline& baseline) {
  render::VisibleInsideOutInput in;
  in.V = &V;
  in.F = &tmpl.neutral.F;
  in.opaque = &tmpl.review.opaque;
  in.scored = &tmpl.review.skin;
  in.region = &tmpl.review.regions;
  in.region_count = kFaceRegionCount;
  in.face = face;
  std::vector<char> moved;
  if (baseline.V && baseline.drawing && baseline.V->rows() == V.rows()) {
    moved.resize(static_cast<std::size_t>(V.rows()));
    // A twentieth of a pixel: the template's expressions move every vertex a little, and a move
    // that small changes no pixel but one whose centre lies on an edge.
    const double pixel = params.views.span * face.radius / params.views.size;
    const double still2 = 0.05 * pixel * 0.05 * pixel;
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      moved[static_cast<std::size_t>(v)] = (V.row(v) - baseline.V->row(v)).squaredNorm() > still2;
    in.baseline = baseline.drawing;
    in.moved = &moved;
  }
  render::VisibleInsideOutParams views = params.views;
  views.per_triangle = true;
  return render::visible_inside_out(in, views);
}

// Skin vertices within `reach` of a corner of a triangle with inside-out pixels.
std::vector<char> region_around(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, const std::vector<int>& by_triangle,
                                double reach) {
  const Eigen::MatrixX3i& F = tmpl.neutral.F;
  std::vector<int> seeds;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (by_triangle[static_cast<std::size_t>(t)] > 0)
      for (int j = 0; j < 3; ++j) seeds.push_back(F(t, j));
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<char> region(static_cast<std::size_t>(V.rows()), 0);
  const double reach2 = reach * reach;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    if (!tmpl.skin[static_cast<std::size_t>(v)]) continue;
    for (int s : seeds)
      if ((V.row(v) - V.row(s)).squaredNorm() <= reach2) {
        region[static_cast<std::size_t>(v)] = 1;
        break;
      }
  }
  return region;
}

}  // namespace

VisibleRepair repair_visible_inside_out(const FaceTemplate& tmpl, const Eigen::MatrixX3d& shape,
                                        const Eigen::MatrixX3d& reference, const render::FaceView& face, double interocular,
                                        const VisibleRepairParams& params, const VisibleBaseline& baseline) {
  assert(shape.rows() == tmpl.neutral.V.rows() && reference.rows() == shape.rows());
  VisibleRepair out;
  out.V = shape;
  render::VisibleInsideOut seen = draw(tmpl, out.V, face, params, baseline);
  out.pixels_before = out.pixels_after = seen.inside_out_pixels;
  std::vector<char> rebuilt(static_cast<std::size_t>(shape.rows()), 0);
  double reach = params.reach_iod * interocular;
  for (int round = 0; round < params.rounds && seen.inside_out_pixels > 0; ++round, reach *= 2) {
    const std::vector<char> region = region_around(tmpl, out.V, seen.by_triangle, reach);
    std::vector<char> known(region.size());
    for (std::size_t v = 0; v < region.size(); ++v) known[v] = !region[v];
    Eigen::MatrixX3d candidate = laplacian_edit(tmpl.neutral.F, out.V, known, reference);
    render::VisibleInsideOut after = draw(tmpl, candidate, face, params, baseline);
    if (after.inside_out_pixels >= seen.inside_out_pixels) continue;  // undone; the next reaches farther
    out.V = std::move(candidate);
    seen = std::move(after);
    out.pixels_after = seen.inside_out_pixels;
    ++out.rounds;
    for (std::size_t v = 0; v < region.size(); ++v) rebuilt[v] = rebuilt[v] || region[v];
  }
  for (std::size_t v = 0; v < rebuilt.size(); ++v)
    if (rebuilt[v]) out.rebuilt.push_back(static_cast<int>(v));
  out.seen = std::move(seen);
  return out;
}

}  // namespace fx::pipeline
