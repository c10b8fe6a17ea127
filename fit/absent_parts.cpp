#include "fit/absent_parts.h"

#include "core/geometry/adjacency.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/exposure.h"
#include "core/geometry/measures.h"

#include <algorithm>
#include <limits>

namespace fx::fit {

namespace {

constexpr double kPartNormalDot = 0.5;      // normals within 60° agree (as in projection)
constexpr std::size_t kPartSamples = 64;    // vertices of a hidden part whose counterpart is looked for
constexpr int kPartRays = 32;               // rays per counterpart to tell a cavity from a surface
constexpr std::size_t kMinFringePart = 16;  // smallest absent part whose fringe goes with it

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
                      int& absent_vertices) {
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
    absent[w] = 1, ++absent_vertices;
    return true;
  });
}

}  // namespace

AbsentParts find_absent_parts(const Eigen::MatrixX3d& X, const FitInput& in, const TargetSurface& target, double iod,
                              const FitParams& params) {
  const Eigen::Index n = X.rows();
  AbsentParts r;
  r.absent.assign(static_cast<std::size_t>(n), 0);
  std::vector<char>& absent = r.absent;
  if (!in.hidden) return r;
  const std::vector<char>& hidden = *in.hidden;
  const std::vector<char>& skin = *in.skin;
  const Adjacency vv = vertex_vertex_adjacency(*in.template_F, static_cast<int>(n));
  const Eigen::MatrixX3d N = vertex_normals(X, *in.template_F);
  const double gate = params.absent_parts.gate_iod * iod;
  const ExposureCone cone({.directions = kPartRays});
  const double eps = 1e-9 * bounding_box(*in.target_V).diagonal();
  std::vector<char> hidden_skin(n, 0);
  for (Eigen::Index v = 0; v < n; ++v) hidden_skin[v] = hidden[v] && skin[v];
  const std::vector<std::vector<int>> parts = marked_pieces(vv, hidden_skin);
  std::vector<const std::vector<int>*> absent_pieces;
  for (const std::vector<int>& part : parts) {
    if (static_cast<int>(part.size()) < params.absent_parts.min_tested) {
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
      present += e >= 0 && e <= own + params.absent_parts.exposure_margin;
    }
    if (present >= params.absent_parts.presence * samples) continue;
    for (int v : part) absent[v] = 1;
    absent_pieces.push_back(&part);
    ++r.parts;
    r.vertices += static_cast<int>(part.size());
  }
  if (in.hidden_fringe) grow_into_fringe(absent, absent_pieces, vv, *in.hidden_fringe, skin, in.inner_lip, r.vertices);
  return r;
}

}  // namespace fx::fit
