#include "fit/fit_template.h"

#include "core/deform/laplacian.h"
#include "core/errors.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/measures.h"

#include <chrono>
#include <cmath>
#include <limits>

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

// Dense correspondences from `points` (with unit normals) to the target: closest point within
// `gate`, normals agreeing, not beside the target's border.
struct Pairs {
  std::vector<int> index;
  Eigen::MatrixX3d from, to;
};

Pairs dense_pairs(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& N, const std::vector<int>& candidates,
                  const SurfaceIndex& target, const Eigen::MatrixX3d& target_normals, const std::vector<char>& border,
                  double gate) {
  ProjectionParams p;
  p.max_distance = gate;
  Eigen::MatrixX3d Xs(candidates.size(), 3), Ns(candidates.size(), 3);
  for (std::size_t i = 0; i < candidates.size(); ++i) Xs.row(i) = X.row(candidates[i]), Ns.row(i) = N.row(candidates[i]);
  const std::vector<char> all(candidates.size(), 1);
  const ProjectionResult pr = project_to_surface(Xs, Ns, all, target, target_normals, border, p);
  Pairs out;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    if (pr.snapped[i]) out.index.push_back(candidates[i]);
  out.from.resize(out.index.size(), 3);
  out.to.resize(out.index.size(), 3);
  for (std::size_t k = 0, i = 0; i < candidates.size(); ++i)
    if (pr.snapped[i]) out.from.row(k) = Xs.row(i), out.to.row(k) = pr.V.row(i), ++k;
  return out;
}

}  // namespace

FitResult fit_template(const FitInput& in, const FitParams& params) {
  FitResult r;
  Timer timer{r.timings};
  const Eigen::MatrixX3d& TV = *in.template_V;
  const Eigen::MatrixX3i& TF = *in.template_F;
  const std::vector<char>& skin = *in.skin;
  const int nv = static_cast<int>(TV.rows());

  // Landmark pairs by name.
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> a, b;
  for (const Landmark& t : in.target_landmarks->points) {
    const auto k = ibug_index(t.name);
    if (params.ignore_jaw_contour && k && *k <= 16) continue;
    if (params.ignore_brows && k && *k >= 17 && *k <= 26) continue;
    if (t.confidence >= 0 && t.confidence < params.min_landmark_confidence) continue;
    if (const Landmark* s = in.template_landmarks->find(t.name)) names.push_back(t.name), a.push_back(s->xyz), b.push_back(t.xyz);
  }
  r.landmark_pairs = static_cast<int>(names.size());
  if (names.size() < 4)
    throw InvalidInputError("fit: only " + std::to_string(names.size()) + " landmark pairs shared by template and target (need 4)");
  Eigen::MatrixX3d LA(a.size(), 3), LB(b.size(), 3);
  for (std::size_t i = 0; i < a.size(); ++i) LA.row(i) = a[i].transpose(), LB.row(i) = b[i].transpose();

  // 1. Similarity: Umeyama, then robust refinement, then ICP rounds on dense pairs + landmarks.
  const Similarity initial = umeyama_similarity(LA, LB);
  double template_iod = 0;
  if (const Landmark *ro = in.template_landmarks->find("right_eye_outer"), *lo = in.template_landmarks->find("left_eye_outer"); ro && lo)
    template_iod = (ro->xyz - lo->xyz).norm();
  else
    template_iod = 0.5 * std::sqrt((LA.rowwise() - LA.colwise().mean()).rowwise().squaredNorm().mean());
  r.similarity_fit = refine_similarity(LA, LB, initial, Eigen::VectorXd(),
                                       {.huber_scale = 0.05 * initial.scale * template_iod});
  Similarity S = r.similarity_fit.similarity;
  const SurfaceIndex target(*in.target_V, *in.target_F);
  const Eigen::MatrixX3d target_normals = face_normals(*in.target_V, *in.target_F);
  const std::vector<char> border = border_triangles(*in.target_F);
  std::vector<int> skin_ids;
  for (int v = 0; v < nv; ++v)
    if (skin[v]) skin_ids.push_back(v);
  Eigen::MatrixX3d skin_points(skin_ids.size(), 3);
  for (std::size_t i = 0; i < skin_ids.size(); ++i) skin_points.row(i) = TV.row(skin_ids[i]);
  std::vector<int> icp_sample;
  for (int i : farthest_point_sample(skin_points, params.icp_samples)) icp_sample.push_back(skin_ids[i]);
  const Eigen::MatrixX3d template_normals = vertex_normals(TV, TF);
  for (int round = 0; round < params.similarity_icp_rounds; ++round) {
    const double iod = S.scale * template_iod;
    const Eigen::MatrixX3d X = S.apply(TV), N = S.apply_linear(template_normals) / S.scale;
    const Pairs p = dense_pairs(X, N, icp_sample, target, target_normals, border, 0.15 * iod);
    if (p.index.size() < 10) break;
    Eigen::MatrixX3d from(p.index.size() + LA.rows(), 3), to(p.index.size() + LA.rows(), 3);
    Eigen::VectorXd w(p.index.size() + LA.rows());
    for (std::size_t i = 0; i < p.index.size(); ++i) from.row(i) = TV.row(p.index[i]), to.row(i) = p.to.row(i), w(i) = 1.0;
    // Landmarks weigh as much as the dense pairs together.
    from.bottomRows(LA.rows()) = LA, to.bottomRows(LA.rows()) = LB;
    w.tail(LA.rows()).setConstant(static_cast<double>(p.index.size()) / LA.rows());
    const Similarity next = refine_similarity(from, to, S, w, {.huber_scale = 0.02 * iod}).similarity;
    double motion = 0;
    for (int v : icp_sample) motion += (next.apply(Eigen::Vector3d(TV.row(v).transpose())) - X.row(v).transpose()).norm();
    S = next;
    r.similarity_icp_rounds = round + 1;
    if (motion / static_cast<double>(icp_sample.size()) < params.icp_tolerance_iod * iod) break;
  }
  r.similarity = S;
  const double iod = S.scale * template_iod;
  r.interocular = iod;
  timer.lap("similarity");

  // 2. Landmark RBF on the similarity-placed template.
  Eigen::MatrixX3d X = S.apply(TV);
  if (params.landmark_rbf) {
    const Eigen::MatrixX3d c = S.apply(LA);
    const bool sparse = static_cast<int>(names.size()) < params.sparse_landmark_count;
    const RbfKernel kernel = sparse ? RbfKernel::Gaussian : params.landmark_kernel;
    const bool gaussian = kernel == RbfKernel::Gaussian;
    const double lambda = sparse ? params.sparse_landmark_regularization_iod : params.landmark_regularization_iod;
    const RbfWarp w = fit_rbf(c, LB - c,
                              {.kernel = kernel,
                               .regularization = lambda * (gaussian ? 1.0 : iod),
                               .gaussian_width = params.landmark_gaussian_width_iod * iod,
                               .affine = !gaussian});
    X += w.displacement(X);
  }
  timer.lap("rbf_landmarks");
  // The rest shape (see `rest_before_dense_warp`): taken here, or after the dense warp.
  Eigen::MatrixX3d rest;
  if (params.rest_before_dense_warp) rest = X;

  // 3. Coarse-to-fine dense RBF: skin samples pulled to their closest target points.
  const int levels = static_cast<int>(params.rbf_levels.size());
  for (int level = 0; level < levels; ++level) {
    const double f = levels > 1 ? static_cast<double>(level) / (levels - 1) : 1.0;
    const double gate = iod * (params.gate_first_iod * (1 - f) + params.gate_last_iod * f);
    Eigen::MatrixX3d current_skin(skin_ids.size(), 3);
    for (std::size_t i = 0; i < skin_ids.size(); ++i) current_skin.row(i) = X.row(skin_ids[i]);
    std::vector<int> centres;
    for (int i : farthest_point_sample(current_skin, params.rbf_levels[level])) centres.push_back(skin_ids[i]);
    for (int it = 0; it < params.iterations_per_level; ++it) {
      const Eigen::MatrixX3d N = vertex_normals(X, TF);
      const Pairs p = dense_pairs(X, N, centres, target, target_normals, border, gate);
      if (p.index.size() < 8) break;
      const RbfWarp w = fit_rbf(p.from, p.to - p.from, {.regularization = params.dense_regularization_iod * iod});
      X += w.displacement(X);
    }
  }
  timer.lap("rbf_dense");

  // 4. Projection of skin vertices; the rest of the skin follows harmonically.
  // Folds are judged against, and relaxed towards, the rest shape (see `rest_before_dense_warp`):
  // smooth and fold-free at the scale that matters.
  if (!params.rest_before_dense_warp) rest = X;
  const Eigen::MatrixX3d reference_normals = face_normals(rest, TF);
  ProjectionParams pp = params.projection;
  pp.max_distance = params.projection_gate_iod * iod;
  ProjectionResult proj = project_to_surface(X, vertex_normals(X, TF), skin, target, target_normals, border, pp);
  {
    Eigen::MatrixX3d delta = Eigen::MatrixX3d::Zero(nv, 3);
    std::vector<char> known(nv, 1);
    for (int v = 0; v < nv; ++v) {
      if (proj.snapped[v]) delta.row(v) = proj.V.row(v) - X.row(v);
      else if (skin[v]) known[v] = 0;
    }
    const Eigen::MatrixX3d filled = harmonic_fill(TF, delta, known);
    for (int v = 0; v < nv; ++v)
      if (skin[v]) X.row(v) += filled.row(v);
  }
  r.snapped = proj.snapped_count;
  r.unsnapped = static_cast<int>(skin_ids.size()) - proj.snapped_count;
  timer.lap("projection");

  // 5. Even spacing on the target: the snapped skin slides along it towards the rest shape's
  // spacing (folds are then judged and relaxed against the same rest shape).
  std::vector<int> on_triangle(nv, -1);  // snapped vertices' last target triangle: hints for re-projection
  if (params.slide) {
    SlideResult slid = slide_on_surface(X, TF, rest, proj.snapped, target, params.slide_params);
    on_triangle = std::move(slid.triangle);
    X = slid.V;
    r.slide_energy_before = slid.energy_before;
    r.slide_energy_after = slid.energy_after;
    r.slide_rounds = slid.rounds;
  }
  timer.lap("slide");

  // 6. Relaxation of folds, 7. bilateral-normal smoothing, both keeping snapped vertices on the target.
  std::vector<char> checked(TF.rows(), 0);
  for (Eigen::Index t = 0; t < TF.rows(); ++t) checked[t] = skin[TF(t, 0)] && skin[TF(t, 1)] && skin[TF(t, 2)];
  r.folded_before_relax = static_cast<int>(folded_triangles(X, TF, reference_normals, checked).size());
  if (params.relax && r.folded_before_relax > 0) {
    X = relax_folds(X, TF, rest, reference_normals, checked, skin, proj.snapped, &target, params.relax_params).V;
  }
  timer.lap("relaxation");
  if (params.smooth) {
    X = bilateral_normal_smoothing(X, TF, skin, params.smoothing);
    for (int v = 0; v < nv; ++v)
      if (proj.snapped[v]) X.row(v) = target.closest(X.row(v).transpose(), on_triangle[v]).point.transpose();
    if (params.relax) X = relax_folds(X, TF, rest, reference_normals, checked, skin, proj.snapped, &target, params.relax_params).V;
  }
  r.folded_after = static_cast<int>(folded_triangles(X, TF, reference_normals, checked).size());
  timer.lap("smoothing");

  // Report.
  double sum = 0;
  r.distance = Eigen::VectorXd::Constant(nv, std::numeric_limits<double>::quiet_NaN());
  for (int v : skin_ids) {
    const double d = target.closest(X.row(v).transpose(), on_triangle[v]).distance;
    r.distance(v) = d;
    sum += d;
    r.max_distance = std::max(r.max_distance, d);
  }
  r.mean_distance = skin_ids.empty() ? 0 : sum / skin_ids.size();
  // Where each template landmark's surface point ended up (a point without one: moved rigidly).
  const LandmarkSet carried = carry_landmarks(*in.template_landmarks, TF, X);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const Landmark* c = carried.find(names[i]);
    const Eigen::Vector3d fitted = c ? c->xyz : S.apply(in.template_landmarks->find(names[i])->xyz);
    r.landmark_residuals.emplace_back(names[i], (fitted - b[i]).norm());
  }
  r.V = std::move(X);
  timer.lap("report");
  return r;
}

}  // namespace fx::fit
