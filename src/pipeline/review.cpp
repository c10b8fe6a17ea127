#include "pipeline/review.h"

#include "core/errors.h"
#include "core/geometry/adjacency.h"
#include "core/geometry/measures.h"
#include "core/geometry/median.h"
#include "core/geometry/surface_coverage.h"
#include "pipeline/face_template.h"
#include "pipeline/template_materials.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fx::pipeline {

namespace {

FaceRegion region_of_landmark(int k) {
  if (k <= 5 || (k >= 11 && k <= 16)) return FaceRegion::Jaw;
  if (k <= 10) return FaceRegion::Chin;
  if (k <= 26) return FaceRegion::Brows;
  if (k <= 30) return FaceRegion::Nose;
  if (k <= 35) return FaceRegion::Nostrils;
  if (k <= 47) return FaceRegion::Lids;
  return FaceRegion::Lips;
}

// tmpl.review, checked against the template's triangles (a template not from load_template).
const TemplateReview& review_of(const FaceTemplate& tmpl) {
  const auto n = static_cast<std::size_t>(tmpl.neutral.F.rows());
  const TemplateReview& r = tmpl.review;
  if (r.regions.size() != n || r.opaque.size() != n || r.skin.size() != n)
    throw InvalidInputError(tmpl.dir + ": the template's review masks are not filled (template_review)");
  return r;
}

// Skin that a viewer sees and a target can have: skin, not hidden.
bool visible_skin_vertex(const FaceTemplate& tmpl, Eigen::Index v) {
  const auto i = static_cast<std::size_t>(v);
  return tmpl.skin[i] && !(i < tmpl.hidden.size() && tmpl.hidden[i]);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

ReviewFlag above(std::string figure, std::string where, double value, double limit, const std::string& what) {
  ReviewFlag f{std::move(figure), std::move(where), value, limit, value / limit, ""};
  f.text = what + (f.where.empty() ? "" : " (" + f.where + ")") + " " + number(value) + " > " + number(limit);
  return f;
}

// Severities and stretches stay finite (JSON has no infinity): at most this.
constexpr double kWorst = 1e3;

ReviewFlag below(std::string figure, std::string where, double value, double limit, const std::string& what) {
  ReviewFlag f{std::move(figure), std::move(where), value, limit, limit / std::max(value, limit / kWorst), ""};
  f.text = what + (f.where.empty() ? "" : " (" + f.where + ")") + " " + number(value) + " < " + number(limit);
  return f;
}

}  // namespace

FaceRegion ShapeVisibility::worst_region() const {
  const auto worst = std::max_element(by_region.begin(), by_region.end());
  if (*worst == 0) return FaceRegion::Rest;
  return static_cast<FaceRegion>(worst - by_region.begin());
}

std::vector<int> face_regions(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const LandmarkSet& landmarks,
                              double near_iod, double side_iod) {
  std::vector<int> out(static_cast<std::size_t>(F.rows()), static_cast<int>(FaceRegion::Rest));
  std::vector<std::pair<int, Eigen::Vector3d>> points;
  for (const Landmark& l : landmarks.points)
    if (const auto k = ibug_index(l.name)) points.emplace_back(*k, l.xyz);
  const Landmark* ro = landmarks.find(ibug_name(36));
  const Landmark* lo = landmarks.find(ibug_name(45));
  const Landmark* j0 = landmarks.find(ibug_name(0));
  const Landmark* j16 = landmarks.find(ibug_name(16));
  if (!ro || !lo || !j0 || !j16 || points.empty()) return out;
  const double iod = (lo->xyz - ro->xyz).norm();
  const Eigen::Vector3d across = (j16->xyz - j0->xyz).normalized();
  const double mid = 0.5 * across.dot(j0->xyz + j16->xyz), half = 0.5 * (j16->xyz - j0->xyz).norm();
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d c = (V.row(F(t, 0)) + V.row(F(t, 1)) + V.row(F(t, 2))).transpose() / 3;
    double best = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (const auto& [k, p] : points)
      if (const double d = (c - p).norm(); d < best) best = d, nearest = k;
    FaceRegion r = FaceRegion::Rest;
    if (best > side_iod * iod || std::abs(across.dot(c) - mid) > half)
      r = FaceRegion::EarsSide;
    else if (best <= near_iod * iod)
      r = region_of_landmark(nearest);
    out[static_cast<std::size_t>(t)] = static_cast<int>(r);
  }
  return out;
}

TemplateReview template_review(const FaceTemplate& tmpl) {
  const Eigen::MatrixX3i& F = tmpl.neutral.F;
  TemplateReview r;
  r.regions = face_regions(tmpl.neutral.V, F, tmpl.landmarks);
  r.opaque.assign(static_cast<std::size_t>(F.rows()), 1);
  if (!tmpl.materials.materials.empty()) r.opaque = triangle_looks(tmpl.materials, F.rows(), Eigen::Vector3d::Ones()).drawn;
  r.skin.resize(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    r.skin[static_cast<std::size_t>(t)] = tmpl.skin[F(t, 0)] && tmpl.skin[F(t, 1)] && tmpl.skin[F(t, 2)];
  return r;
}

std::vector<ShapeVisibility> measure_visibility(const FaceTemplate& tmpl,
                                                const std::vector<std::pair<std::string, const Eigen::MatrixX3d*>>& shapes,
                                                const render::FaceView& face, const VisibilityParams& params) {
  const TemplateReview& review = review_of(tmpl);
  render::VisibleInsideOutInput in;
  in.F = &tmpl.neutral.F;
  in.opaque = &review.opaque;
  in.scored = &review.skin;
  in.region = &review.regions;
  in.region_count = kFaceRegionCount;
  in.face = face;
  std::vector<ShapeVisibility> out;
  for (const auto& [name, V] : shapes) {
    in.V = V;
    out.push_back(shape_visibility(name, render::visible_inside_out(in, params.views)));
  }
  return out;
}

ShapeVisibility shape_visibility(const std::string& name, const render::VisibleInsideOut& drawn) {
  ShapeVisibility s;
  s.shape = name;
  s.per_10k = drawn.per_10k();
  s.inside_out_pixels = drawn.inside_out_pixels;
  s.skin_pixels = drawn.scored_pixels;
  std::copy_n(drawn.inside_out_by_region.begin(),
              std::min<std::size_t>(drawn.inside_out_by_region.size(), s.by_region.size()), s.by_region.begin());
  return s;
}

CoverageFigures measure_coverage(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, const SurfaceIndex& target,
                                 double interocular, double on_surface_iod, double hole_reach_iod) {
  // Each vertex's region: the first of its triangles' (any: regions are large against a triangle).
  const Eigen::MatrixX3i& F = tmpl.neutral.F;
  const std::vector<int>& regions = review_of(tmpl).regions;
  std::vector<int> vertex_region(static_cast<std::size_t>(V.rows()), -1);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (int& r = vertex_region[static_cast<std::size_t>(F(t, k))]; r < 0) r = regions[static_cast<std::size_t>(t)];
  std::vector<int> counted;
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (visible_skin_vertex(tmpl, v) && vertex_region[static_cast<std::size_t>(v)] >= 0)
      counted.push_back(static_cast<int>(v));
  Eigen::MatrixX3d P(static_cast<Eigen::Index>(counted.size()), 3);
  for (std::size_t i = 0; i < counted.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = V.row(counted[i]);
  const SurfaceCoverage c = surface_coverage(target, border_edges(target.F()), P, hole_reach_iod * interocular);
  CoverageFigures out;
  std::array<long, kFaceRegionCount> all{}, covered{};
  std::array<double, kFaceRegionCount> distance{};
  long covered_total = 0, on_surface = 0;
  double distance_total = 0;
  const double on_surface_limit = on_surface_iod * interocular;
  out.uncovered.assign(static_cast<std::size_t>(V.rows()), 0);
  for (std::size_t i = 0; i < counted.size(); ++i) {
    const auto r = static_cast<std::size_t>(vertex_region[static_cast<std::size_t>(counted[i])]);
    ++all[r];
    if (!c.covered[i]) out.uncovered[static_cast<std::size_t>(counted[i])] = 1;
    if (!c.covered[i]) continue;
    ++covered[r], ++covered_total;
    distance[r] += c.closest[i].distance;
    distance_total += c.closest[i].distance;
    on_surface += c.closest[i].distance <= on_surface_limit;
  }
  out.coverage = counted.empty() ? 0 : static_cast<double>(covered_total) / static_cast<double>(counted.size());
  out.mean_distance = covered_total > 0 ? distance_total / static_cast<double>(covered_total) : 0;
  out.on_surface = covered_total > 0 ? static_cast<double>(on_surface) / static_cast<double>(covered_total) : 0;
  for (std::size_t r = 0; r < all.size(); ++r) {
    out.coverage_by_region[r] = all[r] > 0 ? static_cast<double>(covered[r]) / static_cast<double>(all[r]) : 1;
    out.mean_distance_by_region[r] = covered[r] > 0 ? distance[r] / static_cast<double>(covered[r]) : 0;
  }
  return out;
}

std::array<double, kFaceRegionCount> stretch_by_region(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V, double scale) {
  const Eigen::MatrixX3i& F = tmpl.neutral.F;
  const Eigen::MatrixX3d& T = tmpl.neutral.V;
  const TemplateReview& review = review_of(tmpl);
  std::array<std::vector<double>, kFaceRegionCount> values;
  // The triangle's two edges in its own plane's frame: the map between the template's (scaled)
  // and the fitted triangle is the 2×2 matrix B A⁻¹, whose singular values are its stretches.
  const auto in_plane = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                           Eigen::Matrix2d& E) {
    const Eigen::Vector3d u = b - a, w = c - a;
    const double lu = u.norm();
    const Eigen::Vector3d n = u.cross(w);
    if (lu <= 0 || n.norm() <= 1e-14 * lu * lu) return false;
    const Eigen::Vector3d x = u / lu, y = n.normalized().cross(x);
    E << lu, x.dot(w), 0, y.dot(w);
    return true;
  };
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (!review.skin[static_cast<std::size_t>(t)]) continue;
    Eigen::Matrix2d A, B;
    if (!in_plane(scale * T.row(F(t, 0)).transpose(), scale * T.row(F(t, 1)).transpose(), scale * T.row(F(t, 2)).transpose(),
                  A))
      continue;
    double stretch = kWorst;  // collapsed onto a line
    if (in_plane(V.row(F(t, 0)), V.row(F(t, 1)), V.row(F(t, 2)), B)) {
      const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(B * A.inverse()).singularValues();
      stretch = std::min(std::max(s(0), s(1) > 1 / kWorst ? 1 / s(1) : kWorst), kWorst);
    }
    values[static_cast<std::size_t>(review.regions[static_cast<std::size_t>(t)])].push_back(stretch);
  }
  std::array<double, kFaceRegionCount> out{};
  for (std::size_t r = 0; r < values.size(); ++r) {
    std::vector<double>& v = values[r];
    if (v.empty()) continue;
    out[r] = nth_smallest(v, static_cast<std::size_t>(0.9 * static_cast<double>(v.size() - 1)));
  }
  return out;
}

double roughness(const FaceTemplate& tmpl, const Eigen::MatrixX3d& V) {
  const Eigen::MatrixX3i& F = tmpl.neutral.F;
  const Eigen::MatrixX3d fitted = face_normals(V, F), own = face_normals(tmpl.neutral.V, F);
  const TemplateReview& review = review_of(tmpl);
  const auto counted = [&](int t) {
    const auto i = static_cast<std::size_t>(t);
    return review.skin[i] && review.regions[i] != static_cast<int>(FaceRegion::EarsSide);
  };
  double fitted_sum = 0, own_sum = 0;
  for (const ManifoldEdge& e : manifold_edges(F)) {
    if (!counted(e.t) || !counted(e.u)) continue;
    const auto angle = [&](const Eigen::MatrixX3d& n) {
      return std::acos(std::clamp(n.row(e.t).dot(n.row(e.u)), -1.0, 1.0));
    };
    fitted_sum += angle(fitted), own_sum += angle(own);
  }
  return own_sum > 0 ? fitted_sum / own_sum : 1;
}

std::vector<ReviewFlag> review_flags(const ReviewFigures& f, const QualityGate& q) {
  std::vector<ReviewFlag> flags;
  const auto region_name = [](std::size_t r) { return std::string(kFaceRegionNames[r]); };
  // What a viewer sees: the worst shape, named by its worst region, and how many more are over.
  const ShapeVisibility* worst = nullptr;
  int over = 0;
  for (const ShapeVisibility& s : f.visibility) {
    over += s.per_10k > q.max_visible_inside_out_per_10k;
    if (!worst || s.per_10k > worst->per_10k) worst = &s;
  }
  if (over > 0) {
    std::string where =
        std::string(kFaceRegionNames[static_cast<std::size_t>(worst->worst_region())]) + " on " + worst->shape;
    ReviewFlag flag = above("visible_inside_out", where, worst->per_10k, q.max_visible_inside_out_per_10k,
                            "inside-out skin per 10k pixels");
    if (over > 1)
      flag.text += " (" + std::to_string(over) + " of " + std::to_string(f.visibility.size()) + " shapes drawn over)";
    flags.push_back(std::move(flag));
  }
  // What the target lacks: the face core's worst-covered region.
  std::size_t worst_core = static_cast<std::size_t>(kFaceCore[0]);
  for (FaceRegion r : kFaceCore)
    if (f.coverage.coverage_by_region[static_cast<std::size_t>(r)] < f.coverage.coverage_by_region[worst_core])
      worst_core = static_cast<std::size_t>(r);
  if (f.coverage.coverage_by_region[worst_core] < q.min_core_coverage)
    flags.push_back(below("coverage", region_name(worst_core), f.coverage.coverage_by_region[worst_core],
                          q.min_core_coverage, "of the face's skin covered by the target"));
  const double iod = f.interocular > 0 ? f.interocular : 1;
  if (f.coverage.coverage > 0) {  // judged on what it has
    const double d = f.coverage.mean_distance / iod;
    if (d > q.max_mean_surface_distance_iod)
      flags.push_back(above("surface_distance", "", d, q.max_mean_surface_distance_iod,
                            "mean distance of the covered skin to the target, IOD"));
    if (f.coverage.on_surface < q.min_on_surface)
      flags.push_back(below("on_surface", "", f.coverage.on_surface, q.min_on_surface, "of the covered skin on the target"));
  }
  if (f.landmark_residual_median_iod > q.max_landmark_median_residual_iod)
    flags.push_back(above("landmark_residual", "", f.landmark_residual_median_iod, q.max_landmark_median_residual_iod,
                          "landmark residual median, IOD"));
  std::size_t worst_stretch = 0;
  for (std::size_t r = 0; r < f.stretch.size(); ++r)
    if (r != static_cast<std::size_t>(FaceRegion::EarsSide) && f.stretch[r] > f.stretch[worst_stretch]) worst_stretch = r;
  if (f.stretch[worst_stretch] > q.max_stretch)
    flags.push_back(above("stretch", region_name(worst_stretch), f.stretch[worst_stretch], q.max_stretch,
                          "skin stretched (90th percentile)"));
  if (f.roughness > q.max_roughness)
    flags.push_back(above("roughness", "", f.roughness, q.max_roughness, "fitted skin rougher than the template's, by"));
  if (f.folded_triangles > q.max_folded_triangles)
    flags.push_back(
        above("folded_triangles", "", f.folded_triangles, std::max(q.max_folded_triangles, 1), "folded triangles left"));
  std::stable_sort(flags.begin(), flags.end(),
                   [](const ReviewFlag& a, const ReviewFlag& b) { return a.severity > b.severity; });
  return flags;
}

double severity_of(const std::vector<ReviewFlag>& flags) {
  double worst = 0;
  for (const ReviewFlag& f : flags) worst = std::max(worst, f.severity);
  return worst;
}

std::string flags_text(const std::vector<ReviewFlag>& flags) {
  std::string out;
  for (const ReviewFlag& f : flags) {
    if (!out.empty()) out += "; ";
    out += f.text;
  }
  return out;
}

}  // namespace fx::pipeline
