#include "detect/face_landmarks.h"

#include "detect/face_geometry.h"

#include "core/errors.h"
#include "core/geometry/median.h"
#include "core/geometry/mirror_symmetry.h"
#include "core/geometry/ray_consensus.h"
#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>

namespace fx::detect {

namespace {

using internal::geometric_median;
using internal::onto_rim;
using internal::snap_eye_to_opening;
using render::Camera;
using render::Render;

constexpr double kDeg = std::numbers::pi / 180.0;
// Views after the search accept a weaker detection than the search's threshold: the face is known
// to be there.
constexpr double kWeakDetection = 0.5;
// Confidence falls to 1/e when the views spread by this many inter-ocular distances.
constexpr double kConfidenceSpreadIod = 0.02;
// Mirror symmetry (symmetric_frame): surface points closer to the plane than this (IOD) tell
// nothing of its direction.
constexpr double kSymmetryMidlineIod = 0.05;
// The six iBUG points of each eye: corners a, b, upper lid, lower lid (see snap_eye_to_opening).
constexpr std::array<int, 6> kRightEye = {36, 37, 38, 39, 40, 41}, kLeftEye = {42, 43, 44, 45, 46, 47};

constexpr int kFirstInnerPoint = 17;  // iBUG 0–16 are the jaw line

struct FaceFrame {
  Eigen::Matrix3d axes;  // left, up, out
  Eigen::Vector3d center;
  double iod;
};

struct ViewPoints {
  Eigen::Matrix<double, 68, 3> xyz;
  std::array<bool, 68> valid{};
};

// `hole_depth_spreads`: LandmarkParams::hole_depth_spreads.
ViewPoints back_project_points(const Render& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                               const FaceDetection2D& d, double hole_depth_spreads, int rim_radius = 0,
                               double rim_step = 0) {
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
  // A pixel in a scanner's hole (at an eye, a nostril, the mouth) shows the inside of the head
  // far behind the face: a point back-projected there is not on the face. Such points lie more
  // than the face's own size behind the median depth of the inner points (brows, nose, eyes,
  // mouth: their depth range is well within it). The jaw line is left alone: it is drawn on
  // the outline, which may lie far back on the cheeks.
  const Eigen::Vector3d forward = r.camera.axes().col(2);
  std::vector<int> on;
  for (int k = kFirstInnerPoint; k < 68; ++k)
    if (vp.valid[k]) on.push_back(k);
  if (hole_depth_spreads > 0 && on.size() >= 3) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int k : on) centroid += vp.xyz.row(k).transpose();
    centroid /= static_cast<double>(on.size());
    std::vector<double> depth, lateral;
    for (int k : on) {
      const Eigen::Vector3d offset = vp.xyz.row(k).transpose() - centroid;
      depth.push_back(offset.dot(forward));
      lateral.push_back((offset - forward * offset.dot(forward)).norm());
    }
    const double behind = median(depth) + hole_depth_spreads * median(lateral);
    for (std::size_t i = 0; i < on.size(); ++i)
      if (depth[i] > behind) vp.valid[on[i]] = false;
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
  // typical outer/centre ratio of human eyes.
  f.iod = (p.valid[36] && p.valid[45]) ? (p.xyz.row(45) - p.xyz.row(36)).norm()
                                       : internal::kOuterPerCentreEyeDistance * eye_distance;
  return f;
}

Camera face_camera(const FaceFrame& f, double yaw_deg, double pitch_deg, int size, const LandmarkParams& params) {
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(yaw_deg * kDeg, f.axes.col(1)) * Eigen::AngleAxisd(pitch_deg * kDeg, f.axes.col(0)))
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

namespace {

// 2. The face frame from the best search view, settled by frontal re-renders (each framed by the
// points of the one before).
FaceFrame settle_frame(const internal::DetectionScene& scene, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                       const DlibFaceModel& model, const ViewRecord& best, const LandmarkParams& params,
                       const std::string& what, LandmarkResult& result) {
  std::optional<FaceFrame> frame;
  {
    const Render r = scene.view(best, params.final_size);
    if (const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - kWeakDetection)) {
      frame = frame_from_points(back_project_points(r, V, F, *det, params.hole_depth_spreads));
      // Where an open socket shows behind every point of an eye (a template-like target seen
      // from the search's slant, before any rim is looked for), the points dropped as seen
      // through a hole are all an eye has: the frame is then built from them as they are, and
      // the frontal re-renders below settle it.
      if (!frame) frame = frame_from_points(back_project_points(r, V, F, *det, 0));
    }
  }
  if (!frame)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (a face was seen but its landmarks miss the surface)");
  for (int it = 0; it < params.frame_iterations; ++it) {
    const Camera cam = face_camera(*frame, 0, 0, params.final_size, params);
    const Render r = scene.renderer.render(cam, scene.painted());
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    const auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - kWeakDetection);
    if (!det) break;
    result.views.back().score = det->score;
    if (const auto next = frame_from_points(back_project_points(r, V, F, *det, params.hole_depth_spreads))) frame = next;
  }
  return *frame;
}

// The face frame turned onto the face's plane of left–right mirror symmetry: the detector's
// eye-to-eye axis moves with its points from view to view, the plane only with the surface. Up
// and out stay as close as they can to the detector's. A plane more than symmetry_max_turn_deg
// from the start is not trusted (a face that is not symmetric): the detector's frame is kept.
FaceFrame symmetric_frame(FaceFrame f, const Eigen::MatrixX3d& V, const TriangleBvh& bvh, const LandmarkParams& params) {
  const MirrorPlane plane = mirror_symmetry_plane(V, bvh, f.center, f.axes.col(0),
                                                  {.radius = params.symmetry_radius_iod * f.iod,
                                                   .gate = params.symmetry_gate_iod * f.iod,
                                                   .midline = kSymmetryMidlineIod * f.iod,
                                                   .rounds = params.symmetry_rounds});
  const Eigen::Vector3d& n = plane.normal;
  if (plane.rounds == 0 || n.dot(f.axes.col(0)) < std::cos(params.symmetry_max_turn_deg * kDeg)) return f;
  Eigen::Vector3d up = f.axes.col(1) - n * n.dot(f.axes.col(1));
  up.normalize();
  f.axes.col(0) = n;
  f.axes.col(1) = up;
  f.axes.col(2) = n.cross(up);
  f.center -= (n.dot(f.center) - plane.offset) * n;
  return f;
}

// One view's back-projection of a point: the surface point and the camera it was seen from.
struct ViewSample {
  Eigen::Vector3d point;
  Eigen::Vector3d eye;
};
using Samples = std::array<std::vector<ViewSample>, 68>;

// 3. Views around the frontal one (LandmarkParams::view_offsets_deg): every point's
// back-projections, eyes redrawn on the rims of their sockets first. The frontal render is kept
// in `result.frontal`.
Samples sample_views(const internal::DetectionScene& scene, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                     const DlibFaceModel& model, const FaceFrame& frame, const LandmarkParams& params,
                     LandmarkResult& result) {
  const double step = params.opening_depth_iod * frame.iod;
  Samples samples;
  for (const auto& [yaw, pitch] : params.view_offsets_deg) {
    const Camera cam = face_camera(frame, yaw, pitch, params.final_size, params);
    Render r = scene.renderer.render(cam, scene.painted());
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), false});
    auto det = model.detect(r.rgb.data(), r.width, r.height, params.min_score - kWeakDetection);
    if (det && params.snap_eyes) {
      snap_eye_to_opening(r, *det, kRightEye, step, params);
      snap_eye_to_opening(r, *det, kLeftEye, step, params);
    }
    const bool frontal = yaw == 0 && pitch == 0;
    if (det) {
      result.views.back().score = det->score;
      result.views.back().fused = true;
      const ViewPoints vp = back_project_points(r, V, F, *det, params.hole_depth_spreads, params.rim_radius_px, step);
      for (int k = 0; k < 68; ++k)
        if (vp.valid[k]) samples[k].push_back({vp.xyz.row(k).transpose(), cam.eye});
      // The jaw line as this camera saw it: rays through its pixels (the fit pairs them with the
      // template's own outline, fit/outline_pairs.h).
      for (int k = 0; k < kFirstInnerPoint; ++k) {
        OutlinePoint o;
        o.name = ibug_name(k);
        cam.pixel_ray(det->points(k, 0), det->points(k, 1), o.eye, o.direction);
        result.outline.push_back(std::move(o));
      }
    }
    if (frontal) result.frontal = std::move(r);
  }
  return samples;
}

// Puts `l` on the surface where the line through `p` along `axis` meets it nearest `p`, within a
// quarter inter-ocular distance either side; false (l unchanged) when it meets nothing there.
// The nearest meeting, not the first from outside: below the nose a ray from in front meets the
// columella before the subnasale behind it.
bool drop_onto_surface(const TriangleBvh& bvh, double iod, Landmark& l, const Eigen::Vector3d& p,
                       const Eigen::Vector3d& axis) {
  std::optional<RayHit> nearest;
  Eigen::Vector3d along = axis;
  for (const double sign : {1.0, -1.0}) {
    const auto hit = bvh.intersect(p, sign * axis, 0, nearest ? nearest->t : 0.25 * iod);
    if (hit) nearest = hit, along = sign * axis;
  }
  if (!nearest) return false;
  l.xyz = p + along * nearest->t;
  l.triangle = nearest->triangle;
  l.barycentric = nearest->barycentric;
  return true;
}

// The fused points, if enough views saw them and they agree, put back onto the surface along the
// face axis (a median of surface points is a hair off it), with a confidence from the agreement:
//  - a brow, nose, eye or mouth point (LandmarkParams::fusion Rays): the point nearest to the
//    rays its views saw it along, outlier rays dropped (nearest_to_rays);
//  - a jaw-line point (drawn on the outline, where rays graze the surface and meet nowhere), or
//    every point with Fusion::Median: the geometric median of the surface points.
void fuse_samples(const Samples& samples, int fused_views, const FaceFrame& frame, const TriangleBvh& bvh,
                  const LandmarkParams& params, LandmarkResult& result) {
  const int min_views = fused_views >= 3 ? 2 : 1;
  for (int k = 0; k < 68; ++k) {
    if (static_cast<int>(samples[k].size()) < min_views) {
      ++result.rejected;
      continue;
    }
    std::vector<Eigen::Vector3d> points;
    for (const ViewSample& s : samples[k]) points.push_back(s.point);
    Eigen::Vector3d m = geometric_median(points);
    double spread = 0;
    if (params.fusion == Fusion::Rays && k >= kFirstInnerPoint) {
      std::vector<Ray> rays;
      for (const ViewSample& s : samples[k]) rays.push_back({s.eye, (s.point - s.eye).normalized()});
      const RayConsensus c = nearest_to_rays(
          rays, m, {.outlier_distance = params.ray_outlier_iod * frame.iod, .min_rays = std::min(min_views, 2)});
      if (!c.found || c.inliers < min_views) {
        ++result.rejected;
        continue;
      }
      m = c.point, spread = c.rms;
    } else {
      std::vector<double> d;
      d.reserve(points.size());
      for (const auto& p : points) d.push_back((p - m).norm());
      spread = median(d);
    }
    if (spread > params.max_spread_iod * frame.iod) {
      ++result.rejected;
      continue;
    }
    Landmark l;
    l.name = ibug_name(k);
    l.confidence = std::exp(-spread / (kConfidenceSpreadIod * frame.iod));
    if (!drop_onto_surface(bvh, frame.iod, l, m, frame.axes.col(2))) {
      // Silhouette points (jaw line) seen edge-on: keep the nearest view sample, on the surface.
      l.xyz = *std::min_element(points.begin(), points.end(),
                                [&](const auto& a, const auto& b) { return (a - m).norm() < (b - m).norm(); });
    }
    result.landmarks.points.push_back(std::move(l));
  }
}

// 4. The nose tip is an extremum of the surface: the centroid of the cap of vertices within
// `nose_cap_iod` of the top along the tilted face axis, near dlib's tip, put back on the surface.
// Robust to scan noise. (The chin as the mid-line extremum 45° between down and forward was
// tried and measured worse than dlib's: the head frame is not known well enough for so steep a
// surface; docs/algorithms.md.)
void refine_nose_tip(Landmark& l, const Eigen::MatrixX3d& V, const FaceFrame& frame, const TriangleBvh& bvh,
                     const LandmarkParams& params) {
  const Eigen::Vector3d axis = Eigen::AngleAxisd(params.nose_axis_tilt_deg * kDeg, frame.axes.col(0)) * frame.axes.col(2);
  const double r2 = std::pow(params.nose_search_iod * frame.iod, 2);
  std::vector<int> near;
  double top = -std::numeric_limits<double>::infinity();
  for (int v = 0; v < V.rows(); ++v) {
    const Eigen::Vector3d p = V.row(v).transpose();
    if ((p - l.xyz).squaredNorm() > r2) continue;
    near.push_back(v);
    top = std::max(top, p.dot(axis));
  }
  Eigen::Vector3d cap = Eigen::Vector3d::Zero();
  int n = 0;
  for (int v : near)
    if (V.row(v).dot(axis) >= top - params.nose_cap_iod * frame.iod) cap += V.row(v).transpose(), ++n;
  if (n == 0) return;
  drop_onto_surface(bvh, frame.iod, l, cap / n, axis);
}

}  // namespace

namespace {

// 2.–4. Settles the face frame from the best search view, samples the views around it and fuses
// their points into `result`, each view drawn as `scene` paints it.
void detect_in_views(const internal::DetectionScene& scene, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                     const TriangleBvh& bvh, const DlibFaceModel& model, const ViewRecord& best,
                     const LandmarkParams& params, const std::string& what, LandmarkResult& result) {
  FaceFrame frame = settle_frame(scene, V, F, model, best, params, what, result);
  if (params.symmetric_frame) frame = symmetric_frame(frame, V, bvh, params);
  const std::size_t first_view = result.views.size();
  const auto samples = sample_views(scene, V, F, model, frame, params, result);
  int fused_views = 0;
  for (std::size_t v = first_view; v < result.views.size(); ++v) fused_views += result.views[v].fused;
  if (fused_views == 0)
    throw NoFaceError("no face found in " + what + " after " + std::to_string(result.views.size()) +
                      " views (lost in the frontal views)");
  // Report the head's frame: the eye–mouth frame leans back with the face.
  const Eigen::Matrix3d lean = Eigen::AngleAxisd(params.frame_pitch_deg * kDeg, frame.axes.col(0)).toRotationMatrix();
  result.face_frame = lean * frame.axes;
  result.face_center = frame.center;
  result.interocular = frame.iod;
  fuse_samples(samples, fused_views, frame, bvh, params, result);
  if (params.refine_nose_tip)
    for (Landmark& l : result.landmarks.points)
      if (l.name == "nose_tip") refine_nose_tip(l, V, frame, bvh, params);
}

}  // namespace

LandmarkResult detect_landmarks(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const DlibFaceModel& model,
                                const LandmarkParams& params, const std::string& what, const render::SurfaceLook* look,
                                const SearchMesh* search, const TriangleBvh* surface) {
  LandmarkResult result;
  // 1. Orientation: the candidate view dlib's face detector trusts most (on a coarse stand-in of
  // a dense mesh: nothing is back-projected from these views), on the shaded geometry.
  internal::DetectionScene scene(V, F, params.search_proxy_triangles, search);
  const ViewRecord best = scene.search(
      params.search_size,
      [&](const Render& r) { return model.face_score(r.rgb.data(), r.width, r.height, params.min_score); }, what,
      result.views, /*refine=*/true);
  std::optional<TriangleBvh> own;
  const TriangleBvh& bvh = surface ? *surface : own.emplace(V, F);
  // The views after the search painted with the surface's own colours when it has them (a
  // scan's photograph shows the eyes, brows and lips the shape hardly does); where the detector
  // does not find the face in them, on the shaded geometry.
  render::SurfaceLook flipped;
  if (params.paint && look && !look->empty()) {
    scene.look = look;
    // Some exporters write texture coordinates with v running down the image (glTF's convention
    // in an OBJ; the real scan in ../shared is one): the texture then paints the beard where the
    // nose is. Of the look as written and turned, the one whose best view the detector trusts
    // more paints the views.
    if (!look->textures.empty()) {
      flipped = *look;
      flipped.corner_uv.col(1) = Eigen::VectorXf::Ones(flipped.corner_uv.rows()) - flipped.corner_uv.col(1);
      auto score = [&](const render::SurfaceLook* l) {
        scene.look = l;
        const Render r =
            scene.renderer.render(render::frame_sphere(scene.center, scene.radius, best.view_direction, best.up,
                                                       {.width = params.search_size, .height = params.search_size}),
                                  {.look = l, .ids = false});
        return model.face_score(r.rgb.data(), r.width, r.height, params.min_score - kWeakDetection)
            .value_or(-std::numeric_limits<double>::infinity());
      };
      const double as_written = score(look), turned = score(&flipped);
      scene.look = turned > as_written ? &flipped : look;
      result.texture_v_flipped = turned > as_written;
    }
    try {
      detect_in_views(scene, V, F, bvh, model, best, params, what, result);
      result.painted = true;
      return result;
    } catch (const NoFaceError&) {
      scene.look = nullptr;
      result.landmarks.points.clear();
      result.outline.clear();
      result.rejected = 0;
      result.texture_v_flipped = false;
    }
  }
  detect_in_views(scene, V, F, bvh, model, best, params, what, result);
  return result;
}

}  // namespace fx::detect
