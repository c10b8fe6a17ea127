#include "detect/face_landmarks.h"

#include "detect/face_geometry.h"

#include "core/errors.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <cstdio>
#include <cstdlib>

namespace fx::detect {

namespace {

using internal::geometric_median;
using internal::median;
using internal::onto_rim;
using internal::search_directions;
using internal::snap_eye_to_opening;
using internal::up_vectors;
using render::Camera;
using render::OffscreenRenderer;
using render::Render;

constexpr double kDeg = std::numbers::pi / 180.0;

struct FaceFrame {
  Eigen::Matrix3d axes;  // left, up, out
  Eigen::Vector3d center;
  double iod;
};

struct ViewPoints {
  Eigen::Matrix<double, 68, 3> xyz;
  std::array<bool, 68> valid{};
};

ViewPoints back_project_points(const Render& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                               const FaceDetection2D& d, int rim_radius = 0, double rim_step = 0) {
  ViewPoints vp;
  for (int k = 0; k < 68; ++k) {
    Eigen::Vector2d p = d.points.row(k).transpose();
    // Only points that sit on the rim of an opening: eye contours, mouth corners, inner lips.
    const bool rim_point = (k >= 36 && k <= 47) || k == 48 || k == 54 || k >= 60;
    if (rim_radius > 0 && rim_point) p = onto_rim(r, p, rim_radius, rim_step);
    const auto sp = render::back_project(r, V, F, p.x(), p.y());
    vp.valid[k] = sp.has_value();
    vp.xyz.row(k) = sp ? Eigen::RowVector3d(sp->position.transpose()) : Eigen::RowVector3d::Zero();
  }
  return vp;
}

std::optional<Eigen::Vector3d> mean_of(const ViewPoints& p, int first, int last) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = first; k <= last; ++k)
    if (p.valid[k]) s += p.xyz.row(k).transpose(), ++n;
  if (n == 0) return std::nullopt;
  return s / n;
}

// Face frame from back-projected iBUG points: eyes give left-right, eyes-to-mouth gives up.
std::optional<FaceFrame> frame_from_points(const ViewPoints& p) {
  const auto right_eye = mean_of(p, 36, 41), left_eye = mean_of(p, 42, 47), mouth = mean_of(p, 48, 59);
  const auto inner = mean_of(p, 17, 67);
  if (!right_eye || !left_eye || !mouth || !inner) return std::nullopt;
  Eigen::Vector3d left = *left_eye - *right_eye;
  const double eye_distance = left.norm();
  if (eye_distance <= 0) return std::nullopt;
  left /= eye_distance;
  Eigen::Vector3d up = 0.5 * (*left_eye + *right_eye) - *mouth;
  up -= left * left.dot(up);
  if (up.norm() <= 0) return std::nullopt;
  up.normalize();
  FaceFrame f;
  f.axes.col(0) = left;
  f.axes.col(1) = up;
  f.axes.col(2) = left.cross(up);
  f.center = *inner;
  // Outer corners when both are on the surface; else the eye-centre distance scaled by the
  // typical outer/centre ratio of human eyes (≈ 1.45).
  f.iod = (p.valid[36] && p.valid[45]) ? (p.xyz.row(45) - p.xyz.row(36)).norm() : 1.45 * eye_distance;
  return f;
}

Camera face_camera(const FaceFrame& f, double yaw_deg, double pitch_deg, int size, const LandmarkParams& params) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(yaw_deg * kDeg, f.axes.col(1)) *
                             Eigen::AngleAxisd(pitch_deg * kDeg, f.axes.col(0)))
                                .toRotationMatrix();
  return render::frame_sphere(f.center, params.face_radius_iod * f.iod, R * (-f.axes.col(2)), R * f.axes.col(1),
                              {.fill = params.face_fill, .width = size, .height = size});
}

}  // namespace

Eigen::MatrixX2d project_landmarks(const LandmarkSet& set, const Camera& camera) {
  Eigen::MatrixX2d P(set.points.size(), 2);
  for (std::size_t i = 0; i < set.points.size(); ++i) P.row(i) = camera.project(set.points[i].xyz).head<2>().transpose();
  return P;
}

LandmarkResult detect_landmarks(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const DlibFaceModel& model,
                                const LandmarkParams& params, const std::string& what) {
  LandmarkResult result;
  const OffscreenRenderer renderer(V, F);
  const BoundingBox box = bounding_box(V);
  const double radius = std::max(box.diagonal() / 2, 1e-12);

  // 1. Orientation: the candidate view the face detector trusts most (on a coarse stand-in of a
  // dense mesh, colour only: nothing is back-projected from these views).
  const auto proxy = internal::search_stand_in(V, F, params.search_proxy_triangles);
  const OffscreenRenderer& search_renderer = proxy ? *proxy : renderer;
  auto try_view = [&](const Eigen::Vector3d& dir, const Eigen::Vector3d& up) {
    const Camera cam = render::frame_sphere(box.center(), radius, dir, up,
                                            {.width = params.search_size, .height = params.search_size});
    const Render r = search_renderer.render(cam, {.ids = false});
    const auto score = model.face_score(r.rgb.data(), r.width, r.height, params.min_score);
    result.views.push_back({dir, up, score ? *score : std::nan(""), false});
  };
  for (const auto& d : search_directions(true))
    for (const auto& u : up_vectors(d, 4)) try_view(d, u);
  auto best_view = [&]() {
    const ViewRecord* best = nullptr;
    for (const auto& v : result.views)
      if (!std::isnan(v.score) && (!best || v.score > best->score)) best = &v;
    return best;
  };
  if (!best_view()) {
    const std::size_t first_stage = result.views.size();
    for (const auto& d : search_directions(false))
      for (const auto& u : up_vectors(d, 8)) {
        bool seen = false;
        for (std::size_t i = 0; i < first_stage; ++i)
          seen = seen || ((result.views[i].view_direction - d).norm() < 1e-9 && (result.views[i].up - u).norm() < 1e-9);
        if (!seen) try_view(d, u);
      }
  }
  const ViewRecord* best = best_view();
  if (!best)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) + " views");

  // 2. Face frame from the best view, then settled by frontal re-renders.
  std::optional<FaceFrame> frame;
  {
    const Camera cam = render::frame_sphere(box.center(), radius, best->view_direction, best->up,
                                            {.width = params.final_size, .height = params.final_size});
    const Render r = renderer.render(cam);
    if (const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5))
      frame = frame_from_points(back_project_points(r, V, F, *det));
  }
  if (!frame)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (a face was seen but its landmarks miss the surface)");
  for (int it = 0; it < params.frame_iterations; ++it) {
    const Camera cam = face_camera(*frame, 0, 0, params.final_size, params);
    const Render r = renderer.render(cam);
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5);
    if (!det) break;
    result.views.back().score = det->score;
    if (const auto next = frame_from_points(back_project_points(r, V, F, *det))) frame = next;
  }

  // 3. Views around the frontal one; per-point geometric median of their back-projections.
  const std::array<std::pair<double, double>, 5> offsets = {
      std::pair{0.0, 0.0}, {params.yaw_offset_deg, 0.0}, {-params.yaw_offset_deg, 0.0},
      {0.0, params.pitch_offset_deg}, {0.0, -params.pitch_offset_deg}};
  std::array<std::vector<Eigen::Vector3d>, 68> samples;
  for (const auto& [yaw, pitch] : offsets) {
    const Camera cam = face_camera(*frame, yaw, pitch, params.final_size, params);
    Render r = renderer.render(cam);
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - 0.5);
    if (det && params.snap_eyes) {
      const double step = params.opening_depth_iod * frame->iod;
      snap_eye_to_opening(r, *det, {36, 37, 38, 39, 40, 41}, step, params);
      snap_eye_to_opening(r, *det, {42, 43, 44, 45, 46, 47}, step, params);
    }
    if (yaw == 0 && pitch == 0) result.frontal = std::move(r);
    if (!det) continue;
    const Render& used = (yaw == 0 && pitch == 0) ? result.frontal : r;
    result.views.back().score = det->score;
    result.views.back().fused = true;
    const ViewPoints vp = back_project_points(used, V, F, *det, params.rim_radius_px, params.opening_depth_iod * frame->iod);
    for (int k = 0; k < 68; ++k)
      if (vp.valid[k]) samples[k].push_back(vp.xyz.row(k).transpose());
  }
  int fused_views = 0;
  for (const auto& v : result.views) fused_views += v.fused;
  if (fused_views == 0)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (lost in the frontal views)");

  // Report the head's frame: the eye–mouth frame leans back with the face.
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(params.frame_pitch_deg * kDeg, frame->axes.col(0)).toRotationMatrix();
  result.face_frame = lean * frame->axes;
  result.face_center = frame->center;
  result.interocular = frame->iod;
  const Eigen::Vector3d out = frame->axes.col(2);
  const TriangleBvh bvh(V, F);
  const int min_views = fused_views >= 3 ? 2 : 1;
  // Puts `l` on the surface where a ray from a quarter inter-ocular distance above `p` down
  // `axis` first meets it; false (l unchanged) when it meets nothing within half that distance.
  auto drop_onto_surface = [&](Landmark& l, const Eigen::Vector3d& p, const Eigen::Vector3d& axis) {
    const Eigen::Vector3d origin = p + axis * (0.25 * frame->iod);
    const auto hit = bvh.intersect(origin, -axis, 0, 0.5 * frame->iod);
    if (!hit) return false;
    l.xyz = origin - axis * hit->t;
    l.triangle = hit->triangle;
    l.barycentric = hit->barycentric;
    return true;
  };
  for (int k = 0; k < 68; ++k) {
    if (static_cast<int>(samples[k].size()) < min_views) {
      ++result.rejected;
      continue;
    }
    const Eigen::Vector3d m = geometric_median(samples[k]);
    std::vector<double> d;
    for (const auto& p : samples[k]) d.push_back((p - m).norm());
    const double spread = median(d);
    if (spread > params.max_spread_iod * frame->iod) {
      ++result.rejected;
      continue;
    }
    Landmark l;
    l.name = ibug_name(k);
    l.confidence = std::exp(-spread / (0.02 * frame->iod));
    // Back onto the surface along the face axis (the median of surface points is a hair off it).
    if (!drop_onto_surface(l, m, out)) {
      // Silhouette points (jaw line) seen edge-on: keep the nearest view sample, on the surface.
      l.xyz = *std::min_element(samples[k].begin(), samples[k].end(), [&](const auto& a, const auto& b) {
        return (a - m).norm() < (b - m).norm();
      });
    }
    result.landmarks.points.push_back(std::move(l));
  }

  // 4. Points that are extrema of the surface: the centroid of the cap of vertices within
  //    `nose_cap_iod` of the top along `axis`, near the detected point (and, with a band, near
  //    the face's mid-plane), put back on the surface. Robust to scan noise. (The chin as the
  //    mid-line extremum 45° between down and forward was tried: 4.0 mm mean against dlib's 3.6 —
  //    the head frame is not known well enough for so steep a surface.)
  auto snap_to_extremum = [&](Landmark& l, const Eigen::Vector3d& axis, double search_iod, double band_iod) {
    const double r2 = std::pow(search_iod * frame->iod, 2);
    const Eigen::Vector3d left = frame->axes.col(0);
    std::vector<int> near;
    double top = -std::numeric_limits<double>::infinity();
    for (int v = 0; v < V.rows(); ++v) {
      const Eigen::Vector3d p = V.row(v).transpose();
      if ((p - l.xyz).squaredNorm() > r2) continue;
      if (band_iod > 0 && std::abs((p - l.xyz).dot(left)) > band_iod * frame->iod) continue;
      near.push_back(v);
      top = std::max(top, p.dot(axis));
    }
    Eigen::Vector3d cap = Eigen::Vector3d::Zero();
    int n = 0;
    for (int v : near)
      if (V.row(v).dot(axis) >= top - params.nose_cap_iod * frame->iod) cap += V.row(v).transpose(), ++n;
    if (n == 0) return;
    cap /= n;
    drop_onto_surface(l, cap, axis);
  };
  for (Landmark& l : result.landmarks.points) {
    if (l.name == "nose_tip" && params.refine_nose_tip)
      snap_to_extremum(l, Eigen::AngleAxisd(params.nose_axis_tilt_deg * kDeg, frame->axes.col(0)) * out,
                       params.nose_search_iod, 0.0);
  }
  return result;
}

}  // namespace fx::detect
