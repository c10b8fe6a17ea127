#include "fit/fit_similarity.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"
#include "core/geometry/ray_consensus.h"

namespace fx::fit {

namespace {

// Robust loss scales (Huber) in inter-ocular distances: the landmark fit tolerates a detector's
// millimetres; ICP rounds, with many dense pairs, trust them less.
constexpr double kLandmarkHuberIod = 0.05, kIcpHuberIod = 0.02;
constexpr double kIcpGateIod = 0.15;      // farthest accepted closest point in an ICP round
constexpr std::size_t kMinIcpPairs = 10;  // fewer: the rounds stop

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

}  // namespace

std::vector<OutlinePoint> similarity_outline(const FitInput& in, const LandmarkPairs& lm, const FitParams& params) {
  if (!params.similarity.outline || !in.target_outline || in.target_outline->empty()) return {};
  // The gate in target units before the similarity is known: the landmarks' spread stands in.
  const double lm_iod = template_interocular(*in.target_landmarks, lm.to);
  return outline_on_target(*in.target_outline, *in.target_V, *in.target_F,
                           {.max_distance = params.similarity.outline_gate_iod * lm_iod});
}

IcpSimilarity fit_similarity(const FitInput& in, const LandmarkPairs& lm, const std::vector<OutlinePoint>& outline,
                             const TargetSurface& target, const std::vector<int>& skin_ids, const std::vector<int>& shown,
                             double template_iod, const FitParams& params) {
  IcpSimilarity r;
  if (params.similarity.outline && in.target_outline) r.outline_points = static_cast<int>(in.target_outline->size());
  r.outline_usable = static_cast<int>(outline.size());
  const Eigen::MatrixX3d& TV = *in.template_V;
  const Similarity initial = umeyama_similarity(lm.from, lm.to);
  r.landmark_fit = refine_similarity(lm.from, lm.to, initial, lm.weight,
                                     {.huber_scale = kLandmarkHuberIod * initial.scale * template_iod});
  Similarity S = r.landmark_fit.similarity;
  const bool mirrored = params.similarity.mirror_pairs && in.mirror && !in.mirror->empty();
  std::vector<int> sample = spread_on_template(TV, skin_ids, params.similarity.icp_samples);
  if (mirrored) sample = with_mirror_images(std::move(sample), *in.mirror, *in.skin);
  std::vector<char> sampled(TV.rows(), 0);
  for (int v : sample) sampled[v] = 1;
  const Eigen::MatrixX3d template_normals = vertex_normals(TV, *in.template_F);
  const Adjacency template_faces =
      outline.empty() ? Adjacency{} : vertex_face_adjacency(*in.template_F, static_cast<int>(TV.rows()));
  const Eigen::Index nl = lm.from.rows();
  for (int round = 0; round < params.similarity.icp_rounds; ++round) {
    const double iod = S.scale * template_iod;
    const Eigen::MatrixX3d X = S.apply(TV), N = S.apply_linear(template_normals) / S.scale;
    Pairs p = dense_pairs(X, N, sample, target, kIcpGateIod * iod);
    if (mirrored) {
      // A target with too little of both sides (a profile, half a face) keeps its one-sided pairs.
      Pairs both = mirror_consistent(p, *in.mirror, sampled);
      if (both.index.size() >= kMinIcpPairs) p = std::move(both);
    }
    if (p.index.size() < kMinIcpPairs) break;
    // The outline points paired with this placement's silhouette (landmark marching), together
    // weighing as much as the landmarks: the jaw line is one curve, however many views drew it.
    const OutlinePairs o = outline.empty() ? OutlinePairs{}
                                           : pair_outline(X, *in.template_F, template_faces, shown, outline,
                                                          {.max_distance = params.similarity.outline_gate_iod * iod,
                                                           .dead_zone = params.similarity.outline_dead_zone_iod * iod});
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
    r.icp_rounds = round + 1;
    if (no > 0) r.outline_residual = outline_residual(next, TV, o, outline);
    if (motion / static_cast<double>(sample.size()) < params.similarity.icp_tolerance_iod * iod) break;
  }
  r.similarity = S;
  r.interocular = S.scale * template_iod;
  return r;
}

}  // namespace fx::fit
