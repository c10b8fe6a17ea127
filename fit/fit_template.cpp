#include "fit/fit_template.h"

#include "core/deform/laplacian.h"
#include "core/errors.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/exposure.h"
#include "core/geometry/measures.h"
#include "core/geometry/ray_consensus.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

namespace fx::fit {

namespace {

using Clock = std::chrono::steady_clock;

// iBUG-68 ranges: the jaw line 0–16, the brows 17–26.
constexpr int kLastJawPoint = 16, kFirstBrowPoint = 17, kLastBrowPoint = 26;
constexpr std::size_t kMinLandmarkPairs = 4;  // a similarity needs them (3 could be collinear)
// Robust loss scales (Huber) in inter-ocular distances: the landmark fit tolerates a detector's
// millimetres; ICP rounds, with many dense pairs, trust them less.
constexpr double kLandmarkHuberIod = 0.05, kIcpHuberIod = 0.02;
constexpr double kIcpGateIod = 0.15;                        // farthest accepted closest point in an ICP round
constexpr std::size_t kMinIcpPairs = 10, kMinRbfPairs = 8;  // fewer: the round or level stops
constexpr double kPartNormalDot = 0.5;                      // normals within 60° agree (as in projection)
constexpr std::size_t kPartSamples = 64;                    // vertices of a hidden part whose counterpart is looked for
constexpr int kPartRays = 32;                               // rays per counterpart to tell a cavity from a surface
constexpr std::size_t kMinFringePart = 16;                  // smallest absent part whose fringe goes with it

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

// The fit's view of the target: the surface with what the dense stages test against it.
struct TargetSurface {
  std::unique_ptr<const SurfaceIndex> own;  // when the caller gives none
  const SurfaceIndex& index;
  Eigen::MatrixX3d normals;  // per triangle
  std::vector<char> border;  // triangles on the target's open border
  TargetSurface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const SurfaceIndex* given)
      : own(given ? nullptr : std::make_unique<const SurfaceIndex>(V, F)),
        index(given ? *given : *own),
        normals(face_normals(V, F)),
        border(border_triangles(F)) {}
};

// Landmark pairs by name: the template's point, the target's point.
struct LandmarkPairs {
  std::vector<std::string> names;
  Eigen::MatrixX3d from, to;
  //! Per pair, mean 1: how far the similarity trusts it (FitParams::confidence_weights).
  Eigen::VectorXd weight;
};

LandmarkPairs pair_landmarks(const FitInput& in, const FitParams& params) {
  std::vector<std::string> names;
  std::vector<Eigen::Vector3d> a, b;
  std::vector<double> w;
  for (const Landmark& t : in.target_landmarks->points) {
    const auto k = ibug_index(t.name);
    if (params.ignore_jaw_contour && k && *k <= kLastJawPoint) continue;
    if (params.ignore_brows && k && *k >= kFirstBrowPoint && *k <= kLastBrowPoint) continue;
    if (t.confidence >= 0 && t.confidence < params.min_landmark_confidence) continue;
    if (const Landmark* s = in.template_landmarks->find(t.name)) {
      names.push_back(t.name), a.push_back(s->xyz), b.push_back(t.xyz);
      // A confidence is known when ≥ 0; the floor keeps every pair in the fit.
      const auto trust = [](double c) { return c >= 0 ? std::max(c, 0.05) : 1.0; };
      w.push_back(params.confidence_weights ? trust(t.confidence) * trust(s->confidence) : 1.0);
    }
  }
  if (names.size() < kMinLandmarkPairs)
    throw InvalidInputError("fit: only " + std::to_string(names.size()) +
                            " landmark pairs shared by template and target (need 4)");
  LandmarkPairs p{std::move(names), Eigen::MatrixX3d(a.size(), 3), Eigen::MatrixX3d(b.size(), 3),
                  Eigen::Map<const Eigen::VectorXd>(w.data(), static_cast<Eigen::Index>(w.size()))};
  for (std::size_t i = 0; i < a.size(); ++i) p.from.row(i) = a[i].transpose(), p.to.row(i) = b[i].transpose();
  p.weight /= p.weight.mean();
  return p;
}

// The template's outer eye-corner distance, or a stand-in from the landmarks' spread.
double template_interocular(const LandmarkSet& landmarks, const Eigen::MatrixX3d& from) {
  if (const Landmark* ro = landmarks.find("right_eye_outer"), *lo = landmarks.find("left_eye_outer"); ro && lo)
    return (ro->xyz - lo->xyz).norm();
  return 0.5 * std::sqrt((from.rowwise() - from.colwise().mean()).rowwise().squaredNorm().mean());
}

// `count` of the vertices `ids`, spread by farthest-point sampling over the template's own
// positions TV: the ICP's samples and the dense warp's centres. Sampled on the template, not on
// a placed or warped copy of it, so that rounding there cannot break the sampling's ties (a
// left–right symmetric template is full of them; see warp_densely).
std::vector<int> spread_on_template(const Eigen::MatrixX3d& TV, const std::vector<int>& ids, int count) {
  Eigen::MatrixX3d P(ids.size(), 3);
  for (std::size_t i = 0; i < ids.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = TV.row(ids[i]);
  std::vector<int> out;
  for (int i : farthest_point_sample(P, count)) out.push_back(ids[i]);
  return out;
}

// `sample` with the mirror images (FitInput::mirror) of its vertices that are skin too.
std::vector<int> with_mirror_images(std::vector<int> sample, const std::vector<int>& mirror, const std::vector<char>& skin) {
  std::vector<char> taken(mirror.size(), 0);
  for (int v : sample) taken[v] = 1;
  const std::size_t count = sample.size();
  for (std::size_t i = 0; i < count; ++i)
    if (const int m = mirror[sample[i]]; m >= 0 && skin[m] && !taken[m]) taken[m] = 1, sample.push_back(m);
  return sample;
}

// The pairs whose vertex's mirror image, if it is among the samples, is paired too: the same
// coverage on both sides of the face, whatever the target lacks on one.
Pairs mirror_consistent(const Pairs& p, const std::vector<int>& mirror, const std::vector<char>& sampled) {
  std::vector<char> paired(mirror.size(), 0);
  for (int v : p.index) paired[v] = 1;
  std::vector<Eigen::Index> kept;
  for (std::size_t i = 0; i < p.index.size(); ++i)
    if (const int m = mirror[p.index[i]]; m < 0 || !sampled[m] || paired[m]) kept.push_back(static_cast<Eigen::Index>(i));
  Pairs out;
  out.from.resize(static_cast<Eigen::Index>(kept.size()), 3);
  out.to.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    out.index.push_back(p.index[kept[k]]);
    out.from.row(row) = p.from.row(kept[k]);
    out.to.row(row) = p.to.row(kept[k]);
  }
  return out;
}

// Mean distance of the paired outline vertices, with the template placed by S, from their
// points' rays.
double outline_residual(const Similarity& S, const Eigen::MatrixX3d& TV, const OutlinePairs& o,
                        const std::vector<OutlinePoint>& outline) {
  double sum = 0;
  for (std::size_t i = 0; i < o.vertex.size(); ++i) {
    const OutlinePoint& q = outline[o.point[i]];
    sum += distance_to_line(q.eye, q.direction, S.apply(Eigen::Vector3d(TV.row(o.vertex[i]).transpose())));
  }
  return sum / static_cast<double>(o.vertex.size());
}

// 1. Similarity: Umeyama on the landmarks, a robust refinement, then ICP rounds on dense pairs
// plus the landmarks until they converge or FitParams::similarity_icp_rounds end. Each landmark
// has the weight w = dense pairs / landmarks, which refine_similarity applies inside the Huber
// loss: beyond kIcpHuberIod / √w (a fraction of a millimetre) a landmark counts linearly, so the
// landmarks together weigh far less than the dense pairs (measured about a quarter of the
// intended weight). Giving them the full weight outside the loss instead gained scan-dev 0.16 mm
// but cost ict-dev 0.05 mm and scan-dev's inside-out bound (docs/accuracy.md, "The similarity's
// scale"). With FitParams::mirror_icp_pairs, only pairs whose mirror image is paired too.
void fit_similarity(const FitInput& in, const LandmarkPairs& lm, const std::vector<OutlinePoint>& outline,
                    const TargetSurface& target, const std::vector<int>& skin_ids, const std::vector<int>& shown,
                    double template_iod, const FitParams& params, FitResult& r) {
  const Eigen::MatrixX3d& TV = *in.template_V;
  const Similarity initial = umeyama_similarity(lm.from, lm.to);
  r.similarity_fit = refine_similarity(lm.from, lm.to, initial, lm.weight,
                                       {.huber_scale = kLandmarkHuberIod * initial.scale * template_iod});
  Similarity S = r.similarity_fit.similarity;
  const bool mirrored = params.mirror_icp_pairs && in.mirror && !in.mirror->empty();
  std::vector<int> sample = spread_on_template(TV, skin_ids, params.icp_samples);
  if (mirrored) sample = with_mirror_images(std::move(sample), *in.mirror, *in.skin);
  std::vector<char> sampled(TV.rows(), 0);
  for (int v : sample) sampled[v] = 1;
  const Eigen::MatrixX3d template_normals = vertex_normals(TV, *in.template_F);
  const Adjacency template_faces =
      outline.empty() ? Adjacency{} : vertex_face_adjacency(*in.template_F, static_cast<int>(TV.rows()));
  const Eigen::Index nl = lm.from.rows();
  for (int round = 0; round < params.similarity_icp_rounds; ++round) {
    const double iod = S.scale * template_iod;
    const Eigen::MatrixX3d X = S.apply(TV), N = S.apply_linear(template_normals) / S.scale;
    Pairs p = dense_pairs(X, N, sample, target.index, target.normals, target.border, kIcpGateIod * iod);
    if (mirrored) {
      // A target with too little of both sides (a profile, half a face) keeps its one-sided pairs.
      Pairs both = mirror_consistent(p, *in.mirror, sampled);
      if (both.index.size() >= kMinIcpPairs) p = std::move(both);
    }
    if (p.index.size() < kMinIcpPairs) break;
    // The outline points paired with this placement's silhouette (landmark marching), together
    // weighing as much as the landmarks: the jaw line is one curve, however many views drew it.
    const OutlinePairs o =
        outline.empty()
            ? OutlinePairs{}
            : pair_outline(X, *in.template_F, template_faces, shown, outline,
                           {.max_distance = params.outline_gate_iod * iod, .dead_zone = params.outline_dead_zone_iod * iod});
    const auto no = static_cast<Eigen::Index>(o.vertex.size());
    const auto first_landmark = static_cast<Eigen::Index>(p.index.size());
    Eigen::MatrixX3d from(first_landmark + nl + no, 3), to(first_landmark + nl + no, 3);
    Eigen::VectorXd w(first_landmark + nl + no);
    for (std::size_t i = 0; i < p.index.size(); ++i) from.row(i) = TV.row(p.index[i]), to.row(i) = p.to.row(i), w(i) = 1.0;
    from.middleRows(first_landmark, nl) = lm.from, to.middleRows(first_landmark, nl) = lm.to;
    const double landmark_weight = static_cast<double>(p.index.size()) / nl;
    w.segment(first_landmark, nl) = lm.weight * landmark_weight;
    for (Eigen::Index i = 0; i < no; ++i) {
      const Eigen::Index row = first_landmark + nl + i;
      from.row(row) = TV.row(o.vertex[i]), to.row(row) = o.to.row(i), w(row) = landmark_weight * nl / no;
    }
    r.outline_pairs = static_cast<int>(no);
    const Similarity next = refine_similarity(from, to, S, w, {.huber_scale = kIcpHuberIod * iod}).similarity;
    double motion = 0;
    for (int v : sample) motion += (next.apply(Eigen::Vector3d(TV.row(v).transpose())) - X.row(v).transpose()).norm();
    S = next;
    r.similarity_icp_rounds = round + 1;
    if (no > 0) r.outline_residual = outline_residual(next, TV, o, outline);
    if (motion / static_cast<double>(sample.size()) < params.icp_tolerance_iod * iod) break;
  }
  r.similarity = S;
  r.interocular = S.scale * template_iod;
}

// The fringe (FitInput::hidden_fringe) joined to an absent part, through fringe vertices, goes
// with it: a scanner sees a little way into a nostril, and the shallow surface it leaves there is
// no place for the template's wall (on ICT-FaceKit 66 of the face's 78 fringe vertices are at the
// nostrils, 10 at the mouth, 2 at the lids). Not from a part of fewer than kMinFringePart vertices (whether
// the target has a part of two or three vertices is a coin's toss: on ict-dev's targets, which
// have every part, such parts came out absent and their fringes then folded), nor from the lips'
// part (FitInput::inner_lip): where a scan's lips are one surface its lips are seen up to where
// they meet, and the lips' closure puts the template's contact lines there.
void grow_into_fringe(std::vector<char>& absent, const std::vector<const std::vector<int>*>& pieces, const Adjacency& vv,
                      const std::vector<char>& fringe, const std::vector<char>& skin, const std::vector<int>* inner_lip,
                      FitResult& r) {
  std::vector<char> lip(absent.size(), 0);  // the contact line's vertices and their neighbours
  if (inner_lip)
    for (int v : *inner_lip) {
      lip[v] = 1;
      for (int w : vv[v]) lip[w] = 1;
    }
  std::vector<int> front;
  for (const std::vector<int>* part : pieces) {
    if (part->size() < kMinFringePart) continue;
    if (std::any_of(part->begin(), part->end(), [&](int v) { return lip[v] != 0; })) continue;
    front.insert(front.end(), part->begin(), part->end());
  }
  // However far the fringe reaches: it ends where the skin's exposure reaches 0.2.
  grow_rings(vv, std::move(front), std::numeric_limits<int>::max(), [&](int w) {
    if (!fringe[w] || !skin[w] || absent[w]) return false;
    absent[w] = 1, ++r.absent_vertices;
    return true;
  });
}

// Hidden template parts (FitInput::hidden) the target lacks: the connected pieces of hidden skin
// vertices of which too few find, on the densely warped template X, a target point within the
// gate whose normal agrees with theirs and which is no more exposed than the template's own skin
// there (plus a margin).
std::vector<char> find_absent_parts(const Eigen::MatrixX3d& X, const FitInput& in, const TargetSurface& target, double iod,
                                    const FitParams& params, FitResult& r) {
  const Eigen::Index n = X.rows();
  std::vector<char> absent(n, 0);
  if (!in.hidden) return absent;
  const std::vector<char>& hidden = *in.hidden;
  const std::vector<char>& skin = *in.skin;
  const Adjacency vv = vertex_vertex_adjacency(*in.template_F, static_cast<int>(n));
  const Eigen::MatrixX3d N = vertex_normals(X, *in.template_F);
  const double gate = params.part_gate_iod * iod;
  const ExposureCone cone({.directions = kPartRays});
  const double eps = 1e-9 * bounding_box(*in.target_V).diagonal();
  std::vector<char> hidden_skin(n, 0);
  for (Eigen::Index v = 0; v < n; ++v) hidden_skin[v] = hidden[v] && skin[v];
  const std::vector<std::vector<int>> parts = marked_pieces(vv, hidden_skin);
  std::vector<const std::vector<int>*> absent_pieces;
  for (const std::vector<int>& part : parts) {
    if (static_cast<int>(part.size()) < params.min_tested_part) {
      // Too small to tell: kept in the template's shape, hanging from the skin around it.
      for (int v : part) absent[v] = 1;
      ++r.untested_parts;
      r.untested_vertices += static_cast<int>(part.size());
      continue;
    }
    // The target has the part where its surface near the part's vertices faces their way and is
    // itself hidden: a cavity, not a surface closing over one.
    int present = 0, samples = 0;
    const std::size_t stride = std::max<std::size_t>(1, part.size() / kPartSamples);
    for (std::size_t i = 0; i < part.size(); i += stride, ++samples) {
      const int v = part[i];
      const ClosestPoint c = target.index.closest(X.row(v).transpose());
      if (c.triangle < 0 || c.distance > gate) continue;
      const Eigen::Vector3d tn = target.normals.row(c.triangle).transpose();
      if (tn.dot(N.row(v).transpose()) < kPartNormalDot) continue;
      const double own = in.hidden_skin_exposure ? std::max(0.0, (*in.hidden_skin_exposure)[v]) : 0.0;
      const double e = cone.exposure(target.index.bvh(), c.point, tn, eps);
      present += e >= 0 && e <= own + params.part_exposure_margin;
    }
    if (present >= params.part_presence * samples) continue;
    for (int v : part) absent[v] = 1;
    absent_pieces.push_back(&part);
    ++r.absent_parts;
    r.absent_vertices += static_cast<int>(part.size());
  }
  if (in.hidden_fringe) grow_into_fringe(absent, absent_pieces, vv, *in.hidden_fringe, skin, in.inner_lip, r);
  return absent;
}

// 2. The landmark RBF on the similarity-placed template X (local Gaussian for few landmarks).
void warp_by_landmarks(Eigen::MatrixX3d& X, const LandmarkPairs& lm, const Similarity& S, double iod,
                       const FitParams& params) {
  const Eigen::MatrixX3d c = S.apply(lm.from);
  const bool sparse = static_cast<int>(lm.names.size()) < params.sparse_landmark_count;
  const RbfKernel kernel = sparse ? RbfKernel::Gaussian : params.landmark_kernel;
  const bool gaussian = kernel == RbfKernel::Gaussian;
  const double lambda = sparse ? params.sparse_landmark_regularization_iod : params.landmark_regularization_iod;
  const RbfWarp w = fit_rbf(c, lm.to - c,
                            {.kernel = kernel,
                             .regularization = lambda * (gaussian ? 1.0 : iod),
                             .gaussian_width = params.landmark_gaussian_width_iod * iod,
                             .affine = !gaussian});
  X += w.displacement(X);
}

// 3. Coarse-to-fine dense RBF: skin samples pulled to their closest target points, the gate
// shrinking from the first level to the last. The samples (RBF centres) are spread evenly over
// the template's own shape `TV` (spread_on_template), not over the shape being warped: that one is
// the similarity-placed template (with given landmarks also warped by them) and, from the second
// level on, the previous level's result, so its picks followed every rounding of the levels
// before — and farthest-point sampling is full of ties on a left–right symmetric template. A
// template landmark 4e-15 cm off moved ict-01's warped skin by 0.74 mm on average, up to
// 6.9 mm (docs/algorithms.md).
void warp_densely(Eigen::MatrixX3d& X, const Eigen::MatrixX3d& TV, const Eigen::MatrixX3i& TF,
                  const std::vector<int>& skin_ids, const TargetSurface& target, double iod, const FitParams& params) {
  const int levels = static_cast<int>(params.rbf_levels.size());
  for (int level = 0; level < levels; ++level) {
    const double f = levels > 1 ? static_cast<double>(level) / (levels - 1) : 1.0;
    const double gate = iod * (params.gate_first_iod * (1 - f) + params.gate_last_iod * f);
    const std::vector<int> centres = spread_on_template(TV, skin_ids, params.rbf_levels[level]);
    for (int it = 0; it < params.iterations_per_level; ++it) {
      const Eigen::MatrixX3d N = vertex_normals(X, TF);
      const Pairs p = dense_pairs(X, N, centres, target.index, target.normals, target.border, gate);
      if (p.index.size() < kMinRbfPairs) break;
      const RbfWarp w = fit_rbf(p.from, p.to - p.from, {.regularization = params.dense_regularization_iod * iod});
      X += w.displacement(X);
    }
  }
}

// 4. Skin vertices onto the target where a trustworthy closest point exists; the rest of the
// skin follows their displacement harmonically.
ProjectionResult project_skin(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const std::vector<char>& skin,
                              const std::vector<char>& absent, const TargetSurface& target, double iod,
                              const FitParams& params) {
  ProjectionParams pp = params.projection;
  pp.max_distance = params.projection_gate_iod * iod;
  std::vector<char> movable = skin;  // absent parts are not snapped
  for (std::size_t v = 0; v < movable.size(); ++v) movable[v] = movable[v] && !absent[v];
  ProjectionResult proj =
      project_to_surface(X, vertex_normals(X, TF), movable, target.index, target.normals, target.border, pp);
  const Eigen::Index nv = X.rows();
  Eigen::MatrixX3d delta = Eigen::MatrixX3d::Zero(nv, 3);
  std::vector<char> known(nv, 1);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (proj.snapped[v])
      delta.row(v) = proj.V.row(v) - X.row(v);
    else if (skin[v])
      known[v] = 0;
  }
  const Eigen::MatrixX3d filled = harmonic_fill(TF, delta, known);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (skin[v]) X.row(v) += filled.row(v);
  return proj;
}

// Ids of the triangles touching any of `vertices`, ascending.
std::vector<int> triangles_around(const Adjacency& vertex_faces, const std::vector<int>& vertices) {
  std::vector<int> out;
  for (int v : vertices) out.insert(out.end(), vertex_faces[v].begin(), vertex_faces[v].end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The vertices where A and B differ.
std::vector<int> differing(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B) {
  std::vector<int> out;
  for (Eigen::Index v = 0; v < A.rows(); ++v)
    if (A.row(v) != B.row(v)) out.push_back(static_cast<int>(v));
  return out;
}

// 8. Triangles lying on the target inside-out go behind it; what that folds is relaxed with the
// tucked vertices off the target; again for what the relaxation turned back, up to tuck_cycles
// times. The relaxation can turn more triangles back than the tuck moved away (on the real scan,
// 182 inside-out became 255 after a first cycle), and the fit must not end worse than it was:
// after each cycle, each connected piece of vertices where the cycle's mesh differs from the best
// one is taken into the best only if it leaves fewer faults (`faults(Y, among)`: the triangles of
// `among` inside-out or folded) among the triangles it touches. Deciding per piece keeps a change
// at the eyes from undoing, or being undone by, one at the mouth; the cycles go on from the
// cycle's mesh, not the best one (from the best, a cycle repeats the one before and stalls).
template <class Faults>
void tuck(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
          const Eigen::MatrixX3d& reference_normals, const std::vector<char>& checked, const std::vector<char>& skin,
          const std::vector<char>& snapped, const TargetSurface& target, const FitParams& params, const Faults& faults,
          FitResult& r) {
  TuckParams tp = params.tuck_params;
  tp.on_surface *= r.interocular, tp.margin *= r.interocular, tp.other_layer *= r.interocular;
  const int n = static_cast<int>(X.rows());
  const Adjacency vv = vertex_vertex_adjacency(TF, n), vf = vertex_face_adjacency(TF, n);
  std::vector<int> all(TF.rows());
  std::iota(all.begin(), all.end(), 0);
  std::vector<char> held = snapped, tucked_in_best(n, 0), best_faults(TF.rows(), 0);
  for (int t : faults(X, all)) best_faults[t] = 1;
  Eigen::MatrixX3d best = X;
  // What the tuck starts from: X's inside-out triangles (by the tuck's own distance), kept up to
  // date around what each cycle moves instead of searched for over every triangle.
  std::vector<int> inside_out = inside_out_on_target(X, TF, checked, target.index, target.normals, tp.on_surface);
  for (int cycle = 0; cycle < params.tuck_cycles; ++cycle) {
    const Eigen::MatrixX3d before_cycle = X;
    TuckResult tucked = tuck_behind_target(X, TF, rest, checked, skin, target.index, target.normals, tp, &inside_out);
    X = std::move(tucked.V);
    std::vector<char> freed_now(n, 0);
    for (int v : tucked.freed) held[v] = 0, freed_now[v] = 1;
    if (params.relax && !folded_triangles(X, TF, reference_normals, checked).empty())
      X = relax_folds(X, TF, rest, reference_normals, checked, skin, held, &target.index, params.relax_params).V;
    {
      const std::vector<int> changed = triangles_around(vf, differing(X, before_cycle));
      std::vector<char> is_bad(TF.rows(), 0);
      for (int t : inside_out) is_bad[t] = 1;
      for (int t : changed) is_bad[t] = 0;
      for (int t : inside_out_on_target(X, TF, checked, target.index, target.normals, tp.on_surface, changed)) is_bad[t] = 1;
      inside_out.clear();
      for (int t = 0; t < static_cast<int>(TF.rows()); ++t)
        if (is_bad[t]) inside_out.push_back(t);
    }
    // The cycle's faults where its mesh differs from the best; elsewhere they are the best's.
    const std::vector<int> unlike_best = differing(X, best);
    std::vector<char> now = best_faults;
    const std::vector<int> judged = triangles_around(vf, unlike_best);
    for (int t : judged) now[t] = 0;
    for (int t : faults(X, judged)) now[t] = 1;
    std::vector<char> in_piece(n, 0);
    for (int v : unlike_best) in_piece[v] = 1;
    for (const std::vector<int>& piece : marked_pieces(vv, in_piece)) {
      const std::vector<int> touched = triangles_around(vf, piece);
      int faults_best = 0, faults_now = 0;
      for (int t : touched) faults_best += best_faults[t], faults_now += now[t];
      if (faults_now >= faults_best) continue;
      for (int v : piece) best.row(v) = X.row(v), tucked_in_best[v] = tucked_in_best[v] || freed_now[v];
      for (int t : touched) best_faults[t] = now[t];
    }
    if (tucked.moved == 0) break;
  }
  X = std::move(best);
  r.tucked = static_cast<int>(std::count(tucked_in_best.begin(), tucked_in_best.end(), 1));
}

// 6. Fold relaxation, 7. bilateral-normal smoothing, both keeping snapped vertices on the target
// (re-projected from their last triangle) and judging folds against the rest shape.
void relax_and_smooth(Eigen::MatrixX3d& X, const Eigen::MatrixX3i& TF, const Eigen::MatrixX3d& rest,
                      const std::vector<char>& skin, const std::vector<char>& snapped, const std::vector<int>& on_triangle,
                      const TargetSurface& target, const FitParams& params, FitResult& r, Timer& timer) {
  const Eigen::MatrixX3d reference_normals = face_normals(rest, TF);
  std::vector<char> checked(TF.rows(), 0);
  for (Eigen::Index t = 0; t < TF.rows(); ++t) checked[t] = skin[TF(t, 0)] && skin[TF(t, 1)] && skin[TF(t, 2)];
  r.folded_before_relax = static_cast<int>(folded_triangles(X, TF, reference_normals, checked).size());
  auto relax = [&] {
    X = relax_folds(X, TF, rest, reference_normals, checked, skin, snapped, &target.index, params.relax_params).V;
  };
  if (params.relax && r.folded_before_relax > 0) relax();
  timer.lap("relaxation");
  if (params.smooth) {
    X = bilateral_normal_smoothing(X, TF, skin, params.smoothing);
    for (Eigen::Index v = 0; v < X.rows(); ++v)
      if (snapped[v]) X.row(v) = target.index.closest(X.row(v).transpose(), on_triangle[v]).point.transpose();
    if (params.relax) relax();
  }
  timer.lap("smoothing");
  const double on_surface = params.inside_out_on_surface_iod * r.interocular;
  auto inside_out = [&] {
    return static_cast<int>(inside_out_on_target(X, TF, checked, target.index, target.normals, on_surface).size());
  };
  r.inside_out_before_tuck = inside_out();
  if (params.tuck && r.inside_out_before_tuck > 0)
    tuck(
        X, TF, rest, reference_normals, checked, skin, snapped, target, params,
        [&](const Eigen::MatrixX3d& Y, const std::vector<int>& among) {
          std::vector<char> checked_among(TF.rows(), 0);
          for (int t : among) checked_among[t] = checked[t];
          std::vector<int> out = inside_out_on_target(Y, TF, checked, target.index, target.normals, on_surface, among);
          const std::vector<int> folded =
              folded_triangles(Y, TF, reference_normals, checked_among, params.relax_params.min_dot);
          out.insert(out.end(), folded.begin(), folded.end());
          return out;
        },
        r);
  r.folded_after = static_cast<int>(folded_triangles(X, TF, reference_normals, checked).size());
  r.inside_out = inside_out();
  timer.lap("tuck");
}

// The skin's distances to the target, and each landmark's residual: where the template
// landmark's surface point ended up (a point without one: moved rigidly) to the target's.
void measure(const Eigen::MatrixX3d& X, const FitInput& in, const LandmarkPairs& lm, const std::vector<int>& skin_ids,
             const std::vector<int>& on_triangle, const TargetSurface& target, FitResult& r) {
  double sum = 0;
  r.distance = Eigen::VectorXd::Constant(X.rows(), std::numeric_limits<double>::quiet_NaN());
  int counted = 0;
  for (int v : skin_ids) {
    const double d = target.index.closest(X.row(v).transpose(), on_triangle[v]).distance;
    r.distance(v) = d;
    if (r.absent[v]) continue;  // behind the target's surface on purpose
    sum += d, ++counted;
    r.max_distance = std::max(r.max_distance, d);
  }
  r.mean_distance = counted == 0 ? 0 : sum / counted;
  const LandmarkSet carried = carry_landmarks(*in.template_landmarks, *in.template_F, X);
  for (std::size_t i = 0; i < lm.names.size(); ++i) {
    const Landmark* c = carried.find(lm.names[i]);
    const Eigen::Vector3d fitted = c ? c->xyz : r.similarity.apply(in.template_landmarks->find(lm.names[i])->xyz);
    const Eigen::Vector3d target_point = lm.to.row(i).transpose();
    r.landmark_residuals.emplace_back(lm.names[i], (fitted - target_point).norm());
  }
}

}  // namespace

FitResult fit_template(const FitInput& in, const FitParams& params) {
  FitResult r;
  Timer timer{r.timings};
  const Eigen::MatrixX3d& TV = *in.template_V;
  const Eigen::MatrixX3i& TF = *in.template_F;
  const std::vector<char>& skin = *in.skin;
  const LandmarkPairs lm = pair_landmarks(in, params);
  r.landmark_pairs = static_cast<int>(lm.names.size());
  const TargetSurface target(*in.target_V, *in.target_F, in.target_index);
  std::vector<int> skin_ids;
  for (int v = 0; v < static_cast<int>(TV.rows()); ++v)
    if (skin[v]) skin_ids.push_back(v);

  std::vector<int> shown;  // skin every target shows: what dense correspondences are sought for
  for (int v : skin_ids)
    if (!in.hidden || !(*in.hidden)[v]) shown.push_back(v);
  // The outline points that mark the target's own outline (not a crop's or a mask's border).
  std::vector<OutlinePoint> outline;
  if (params.outline && in.target_outline && !in.target_outline->empty()) {
    r.outline_points = static_cast<int>(in.target_outline->size());
    // The gate in target units before the similarity is known: the landmarks' spread stands in.
    const double lm_iod = template_interocular(*in.target_landmarks, lm.to);
    outline = outline_on_target(*in.target_outline, *in.target_V, *in.target_F,
                                {.max_distance = params.outline_gate_iod * lm_iod});
    r.outline_usable = static_cast<int>(outline.size());
  }
  fit_similarity(in, lm, outline, target, skin_ids, shown, template_interocular(*in.template_landmarks, lm.from), params, r);
  const double iod = r.interocular;
  timer.lap("similarity");
  Eigen::MatrixX3d X = r.similarity.apply(TV);
  const std::vector<int>& pulling = shown;  // what pulls the dense warp
  if (params.landmark_rbf) warp_by_landmarks(X, lm, r.similarity, iod, params);
  timer.lap("rbf_landmarks");
  // The rest shape the slide restores and folds are judged against (see rest_before_dense_warp).
  Eigen::MatrixX3d rest;
  if (params.rest_before_dense_warp) rest = X;
  warp_densely(X, TV, TF, pulling, target, iod, params);
  r.rest_similarity = r.similarity;
  if (params.rest_before_dense_warp && params.rest_placed_by_dense_warp && pulling.size() >= kMinLandmarkPairs) {
    Eigen::MatrixX3d from(pulling.size(), 3), to(pulling.size(), 3);
    for (std::size_t i = 0; i < pulling.size(); ++i) from.row(i) = rest.row(pulling[i]), to.row(i) = X.row(pulling[i]);
    const Similarity onto_warp = umeyama_similarity(from, to);
    rest = onto_warp.apply(rest);
    r.rest_similarity = compose(onto_warp, r.similarity);
  }
  r.absent = find_absent_parts(X, in, target, iod, params, r);
  timer.lap("rbf_dense");
  if (!params.rest_before_dense_warp) rest = X;
  const ProjectionResult proj = project_skin(X, TF, skin, r.absent, target, iod, params);
  r.snapped = proj.snapped_count;
  r.unsnapped = static_cast<int>(skin_ids.size()) - r.absent_vertices - r.untested_vertices - proj.snapped_count;
  timer.lap("projection");

  // 5. Even spacing: the snapped skin slides along the target towards the rest shape's spacing.
  std::vector<int> on_triangle(TV.rows(), -1);  // snapped vertices' last target triangle: hints
  if (params.slide) {
    SlideResult slid = slide_on_surface(X, TF, rest, proj.snapped, target.index, params.slide_params);
    on_triangle = std::move(slid.triangle);
    X = std::move(slid.V);
    r.slide_energy_before = slid.energy_before;
    r.slide_energy_after = slid.energy_after;
    r.slide_rounds = slid.rounds;
  }
  if (r.absent_vertices + r.untested_vertices > 0) {
    // Absent parts in the rest shape's own form, hanging from the fitted skin around them.
    std::vector<char> known(TV.rows(), 1);
    for (Eigen::Index v = 0; v < TV.rows(); ++v) known[v] = !r.absent[v];
    X = laplacian_edit(TF, X, known, rest);
  }
  // The lips closed on a target whose lips are one surface; what that moves is let off the target.
  std::vector<char> snapped = proj.snapped;
  if (params.close_lips && in.inner_lip && in.inner_lip->size() == 8 && r.absent_vertices > 0) {
    std::array<int, 8> lip{};
    std::copy(in.inner_lip->begin(), in.inner_lip->end(), lip.begin());
    LipClosureParams lp = params.lip_closure;
    lp.depth = params.lip_depth_iod * iod;
    lp.max_seam_distance = params.lip_seam_gate_iod * iod;
    LipClosure closure = close_lips(X, TF, rest, skin, r.absent, lip, target.index, target.normals, lp);
    X = std::move(closure.V);
    r.lips_closed = closure.closed;
    for (int v : closure.moved) snapped[v] = 0;
  }
  if (params.seat_lids && in.lid_margins && !in.lid_margins->empty()) {
    LidSeatParams lp = params.lid_seat;
    lp.max_recess = params.lid_max_recess_iod * iod, lp.min_radius = params.lid_min_radius_iod * iod;
    lp.max_rms = params.lid_max_rms_iod * iod;
    lp.rise = params.lid_rise_iod * iod, lp.step = params.lid_step_iod * iod, lp.ray_start = 0.2 * iod;
    LidSeating seating = seat_lids(X, TF, rest, skin, r.absent, *in.lid_margins, target.index, lp);
    X = std::move(seating.V);
    for (const EyeSeat& e : seating.eyes) r.lids_seated += e.seated;
    r.eyes = std::move(seating.eyes);
    for (int v : seating.moved) snapped[v] = 0;
  }
  timer.lap("slide");
  relax_and_smooth(X, TF, rest, skin, snapped, on_triangle, target, params, r, timer);
  measure(X, in, lm, skin_ids, on_triangle, target, r);
  r.V = std::move(X);
  timer.lap("report");
  return r;
}

}  // namespace fx::fit
