#include "fit/fit_template.h"

#include "fit/absent_parts.h"
#include "fit/closures.h"
#include "fit/dense_pairs.h"
#include "fit/fit_similarity.h"
#include "fit/landmark_pairs.h"
#include "fit/measure_fit.h"
#include "fit/project_skin.h"
#include "fit/relax_and_smooth.h"
#include "fit/skin_triangles.h"
#include "fit/slide_skin.h"
#include "fit/tuck_cycles.h"
#include "fit/warps.h"

#include <chrono>

namespace fx::fit {

namespace {

using Clock = std::chrono::steady_clock;

struct Timer {
  std::vector<StageTime>& out;
  Clock::time_point start = Clock::now();
  void lap(const char* stage) {
    const auto now = Clock::now();
    out.push_back({stage, std::chrono::duration<double>(now - start).count()});
    start = now;
  }
};

// The skin's vertex ids, and those of it every target shows (not FitInput::hidden): what dense
// correspondences are sought for.
struct SkinIds {
  std::vector<int> all, shown;
};

SkinIds skin_ids(const FitInput& in) {
  SkinIds s;
  for (int v = 0; v < static_cast<int>(in.template_V->rows()); ++v)
    if ((*in.skin)[v]) s.all.push_back(v);
  for (int v : s.all)
    if (!in.hidden || !(*in.hidden)[v]) s.shown.push_back(v);
  return s;
}

// The stages' results as FitResult reports them; those that change the shape hand it back.
void record(const IcpSimilarity& s, FitResult& r) {
  r.similarity = r.rest_similarity = s.similarity;
  r.similarity_fit = s.landmark_fit;
  r.similarity_icp_rounds = s.icp_rounds;
  r.outline_points = s.outline_points, r.outline_usable = s.outline_usable, r.outline_pairs = s.outline_pairs;
  r.outline_residual = s.outline_residual;
  r.interocular = s.interocular;
}

void record(AbsentParts a, FitResult& r) {
  r.absent = std::move(a.absent);
  r.absent_parts = a.parts, r.absent_vertices = a.vertices;
  r.untested_parts = a.untested_parts, r.untested_vertices = a.untested_vertices;
}

Eigen::MatrixX3d record(SlideResult s, FitResult& r) {
  r.slide_energy_before = s.energy_before, r.slide_energy_after = s.energy_after, r.slide_rounds = s.rounds;
  return std::move(s.V);
}

// What the lips and lids move is let off the target (`snapped`).
Eigen::MatrixX3d record(LipClosure s, FitResult& r, std::vector<char>& snapped) {
  r.lips_closed = s.closed;
  for (int v : s.moved) snapped[v] = 0;
  return std::move(s.V);
}

Eigen::MatrixX3d record(LidSeating s, FitResult& r, std::vector<char>& snapped) {
  r.eyes = std::move(s.eyes);
  for (const EyeSeat& e : r.eyes) r.lids_seated += e.seated;
  for (int v : s.moved) snapped[v] = 0;
  return std::move(s.V);
}

Eigen::MatrixX3d record(RelaxedSkin s, FitResult& r) {
  r.folded_before_relax = s.folded_before;
  return std::move(s.V);
}

Eigen::MatrixX3d record(TuckedSkin s, FitResult& r) {
  r.inside_out_before_tuck = s.inside_out_before, r.tucked = s.tucked;
  return std::move(s.V);
}

void record(FitMeasures m, FitResult& r) {
  r.distance = std::move(m.distance);
  r.mean_distance = m.mean_distance, r.max_distance = m.max_distance;
  r.landmark_residuals = std::move(m.landmark_residuals);
  r.folded_after = m.folded, r.inside_out = m.inside_out;
}

}  // namespace

FitResult fit_template(const FitInput& in, const FitParams& params) {
  FitResult r;
  Timer timer{r.timings};
  const Eigen::MatrixX3d& TV = *in.template_V;
  const Eigen::MatrixX3i& TF = *in.template_F;
  const LandmarkPairs lm = pair_landmarks(in, params);
  r.landmark_pairs = static_cast<int>(lm.names.size());
  const TargetSurface target(*in.target_V, *in.target_F, in.target_index);
  const SkinIds skin = skin_ids(in);
  // 1. Similarity: the landmarks, then ICP rounds with the outline.
  record(fit_similarity(in, lm, similarity_outline(in, lm, params), target, skin.all, skin.shown,
                        template_interocular(*in.template_landmarks, lm.from), params),
         r);
  const double iod = r.interocular;
  timer.lap("similarity");
  // 2. Warps: the landmark RBF, the dense coarse-to-fine RBF; the rest shape (FitParams::rest_*).
  Eigen::MatrixX3d X = r.similarity.apply(TV);
  if (params.warps.landmark_rbf) X = warp_by_landmarks(std::move(X), lm, r.similarity, iod, params);
  timer.lap("rbf_landmarks");
  Eigen::MatrixX3d rest = params.warps.rest_from_landmark_warp ? X : Eigen::MatrixX3d();
  X = warp_densely(std::move(X), TV, TF, skin.shown, target, iod, params);
  if (params.warps.rest_from_landmark_warp && params.warps.place_rest_on_dense_warp) {
    RestShape placed = rest_on_warp(rest, X, skin.shown, r.similarity);
    rest = std::move(placed.V), r.rest_similarity = placed.similarity;
  }
  timer.lap("rbf_dense");
  // 3. Absent parts.
  record(find_absent_parts(X, in, target, iod, params), r);
  timer.lap("absent_parts");
  if (!params.warps.rest_from_landmark_warp) rest = X;
  // 4. Projection.
  const ProjectionResult proj = project_skin(X, TF, *in.skin, r.absent, target, iod, params);
  r.snapped = proj.snapped_count;
  r.unsnapped = static_cast<int>(skin.all.size()) - r.absent_vertices - r.untested_vertices - proj.snapped_count;
  timer.lap("projection");
  // 5. Slide; the absent parts rebuilt in the rest shape's form.
  SlideResult slid = slide_skin(X, TF, rest, proj.snapped, target, params);
  const std::vector<int> on_triangle = std::move(slid.triangle);  // snapped vertices' last target triangle: hints
  X = rebuild_absent(record(std::move(slid), r), TF, rest, r.absent);
  timer.lap("slide");
  // 6. Lips.  7. Lids.
  std::vector<char> snapped = proj.snapped;
  X = record(close_target_lips(X, in, rest, r.absent, r.absent_vertices, target, iod, params), r, snapped);
  timer.lap("lips");
  X = record(seat_target_lids(X, in, rest, r.absent, target, iod, params), r, snapped);
  timer.lap("lids");
  // 8. Relaxation.  9. Smoothing.  10. Tuck.  11. Measures.
  const SkinTriangles triangles = skin_triangles(rest, TF, *in.skin);
  X = record(relax_skin(X, TF, rest, triangles, *in.skin, snapped, target, params), r);
  timer.lap("relaxation");
  X = smooth_skin(X, TF, rest, triangles, *in.skin, snapped, on_triangle, target, params);
  timer.lap("smoothing");
  X = record(tuck_cycles(X, TF, rest, triangles, *in.skin, snapped, target, iod, params), r);
  timer.lap("tuck");
  record(measure_fit(X, in, lm, skin.all, r.absent, on_triangle, triangles, target, r.similarity, iod, params), r);
  r.V = std::move(X);
  timer.lap("measures");
  return r;
}

}  // namespace fx::fit
