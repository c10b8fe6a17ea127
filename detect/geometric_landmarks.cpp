#include "detect/geometric_landmarks.h"

#include "core/errors.h"
#include "detect/face_geometry.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

namespace fx::detect {

namespace {

using render::Camera;
using render::OffscreenRenderer;
using render::Render;

struct Detector {
  cv::CascadeClassifier cascade;
  explicit Detector(const std::string& path) {
    if (!std::filesystem::exists(path) || !cascade.load(path))
      throw IoError(path, "OpenCV face cascade not found or unreadable (install Debian's opencv-data)");
  }
  // The most confident face: its box and the cascade's level weight (higher = surer).
  std::optional<std::pair<cv::Rect, double>> detect(const Render& r) {
    cv::Mat rgb(r.height, r.width, CV_8UC3, const_cast<std::uint8_t*>(r.rgb.data())), grey;
    cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
    std::vector<cv::Rect> faces;
    std::vector<int> levels;
    std::vector<double> weights;
    cascade.detectMultiScale(grey, faces, levels, weights, 1.1, 3, 0, cv::Size(r.width / 8, r.height / 8), cv::Size(), true);
    std::optional<std::pair<cv::Rect, double>> best;
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (!best || weights[i] > best->second) best = std::pair{faces[i], weights[i]};
    return best;
  }
};

// Depth at a pixel (inf outside the image or over background).
double depth(const Render& r, int x, int y) {
  if (x < 0 || y < 0 || x >= r.width || y >= r.height) return std::numeric_limits<double>::infinity();
  return r.depth_at(x, y);
}

// The face read off one frontal render, in pixels.
struct Points2D {
  using P = Eigen::Vector2d;
  P right_eye = P::Zero(), left_eye = P::Zero();  // socket centres (image left = subject's right)
  P right_outer = P::Zero(), right_inner = P::Zero(), left_inner = P::Zero(), left_outer = P::Zero();
  P nose = P::Zero(), subnasale = P::Zero(), stomion = P::Zero(), right_mouth = P::Zero(), left_mouth = P::Zero(),
    chin = P::Zero();
};

// The deepest pixel of `score` in a box (over the surface only): an eye socket.
Eigen::Vector2d deepest(const cv::Mat& smooth, const Render& r, cv::Rect box) {
  box &= cv::Rect(0, 0, smooth.cols, smooth.rows);
  double best = -1;
  Eigen::Vector2d at(box.x + box.width / 2.0, box.y + box.height / 2.0);
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (!std::isfinite(r.depth_at(x, y))) continue;  // background, not a socket
      const float d = smooth.at<float>(y, x);
      if (d > best) best = d, at = {x + 0.5, y + 0.5};
    }
  return at;
}

// How far each pixel lies behind its surroundings: the depth smoothed at `sigma` minus the
// depth smoothed at 4 sigma. Sockets and creases are positive; the sides of the head, which are
// far but no farther than their neighbours, are not.
cv::Mat pocket_depth(const Render& r, double sigma);

// Depth image with background replaced by the farthest face depth, smoothed.
cv::Mat smoothed_depth(const Render& r, double sigma) {
  cv::Mat d(r.height, r.width, CV_32F);
  float far = 0;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x)
      if (std::isfinite(r.depth_at(x, y))) far = std::max(far, r.depth_at(x, y));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) d.at<float>(y, x) = std::isfinite(r.depth_at(x, y)) ? r.depth_at(x, y) : far;
  cv::Mat s;
  cv::GaussianBlur(d, s, cv::Size(0, 0), std::max(0.5, sigma));
  return s;
}

cv::Mat pocket_depth(const Render& r, double sigma) {
  const cv::Mat fine = smoothed_depth(r, sigma), coarse = smoothed_depth(r, 4 * sigma);
  cv::Mat pockets = fine - coarse;
  // Near the silhouette the blur mixes in the background: no pocket can be read there.
  cv::Mat surface(r.height, r.width, CV_8U);
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) surface.at<unsigned char>(y, x) = std::isfinite(r.depth_at(x, y)) ? 255 : 0;
  const int k = 2 * static_cast<int>(std::ceil(4 * sigma)) + 1;
  cv::Mat interior;
  cv::erode(surface, interior, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  pockets.setTo(-std::numeric_limits<float>::infinity(), interior == 0);
  return pockets;
}

// The depth images the points are read from, and the eye distance in pixels and world units.
struct FaceImage {
  const Render& r;
  double iod;        // px
  double iod_world;  // mesh units
  cv::Mat smooth;    // depth smoothed at iod/40: the midline profile
  cv::Mat sharp;     // lightly smoothed: the narrow slit between the lips
  FaceImage(const Render& render, double iod_px, double iod_w)
      : r(render),
        iod(iod_px),
        iod_world(iod_w),
        smooth(smoothed_depth(render, iod_px / 40)),
        sharp(smoothed_depth(render, 1.0)) {}
  static double at(const cv::Mat& m, int x, int y) {
    return static_cast<double>(m.at<float>(std::clamp(y, 0, m.rows - 1), std::clamp(x, 0, m.cols - 1)));
  }
  // Concavity (depth minus the mean of the depth h above and h below: blind to the view's tilt).
  double concavity(const cv::Mat& m, int x, int y, int h) const {
    return at(m, x, y) - 0.5 * (at(m, x, y - h) + at(m, x, y + h));
  }
};

// The nearest pixel to the camera within `half` px of `c`; nullopt over background only.
std::optional<Eigen::Vector2d> nearest_pixel(const Render& r, const Eigen::Vector2d& c, int half) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d at = c;
  for (int y = static_cast<int>(c.y()) - half; y <= static_cast<int>(c.y()) + half; ++y)
    for (int x = static_cast<int>(c.x()) - half; x <= static_cast<int>(c.x()) + half; ++x)
      if (depth(r, x, y) < best) best = depth(r, x, y), at = {x + 0.5, y + 0.5};
  if (!std::isfinite(best)) return std::nullopt;
  return at;
}

// Eye corners: the socket's pocket, found by the shared eye-opening redraw from a small eye
// guessed around each socket centre (0.22 inter-ocular distances wide).
void read_eye_corners(const FaceImage& f, const LandmarkParams& lp, Points2D& p) {
  FaceDetection2D eyes;
  auto guess_eye = [&](const Eigen::Vector2d& c, int a, int up1, int up2, int b, int lo2, int lo1) {
    const double w = 0.11 * f.iod;
    eyes.points.row(a) = (c + Eigen::Vector2d(-w, 0)).transpose();
    eyes.points.row(b) = (c + Eigen::Vector2d(w, 0)).transpose();
    eyes.points.row(up1) = (c + Eigen::Vector2d(-w / 3, -w / 3)).transpose();
    eyes.points.row(up2) = (c + Eigen::Vector2d(w / 3, -w / 3)).transpose();
    eyes.points.row(lo1) = (c + Eigen::Vector2d(-w / 3, w / 3)).transpose();
    eyes.points.row(lo2) = (c + Eigen::Vector2d(w / 3, w / 3)).transpose();
  };
  guess_eye(p.right_eye, 36, 37, 38, 39, 40, 41);
  guess_eye(p.left_eye, 42, 43, 44, 45, 46, 47);
  LandmarkParams wide = lp;
  wide.corner_search = 0.8;  // the guess is rough: look further for the pocket's ends
  const double step = lp.opening_depth_iod * f.iod_world;
  internal::snap_eye_to_opening(f.r, eyes, {36, 37, 38, 39, 40, 41}, step, wide);
  internal::snap_eye_to_opening(f.r, eyes, {42, 43, 44, 45, 46, 47}, step, wide);
  p.right_outer = eyes.points.row(36).transpose();
  p.right_inner = eyes.points.row(39).transpose();
  p.left_inner = eyes.points.row(42).transpose();
  p.left_outer = eyes.points.row(45).transpose();
}

// The midline below the nose, a profile of the smoothed depth down the tip's column. Its
// concavity peaks where the surface folds in: the subnasale (nose meets lip) and the stomion
// (the lips meet; where they part onto an opening, the step in depth). Below the lips the chin
// (menton) is where the midline turns away from the camera: the surface runs along the view ray
// (slope over 70°), or a step to the neck, or background.
void read_midline(const FaceImage& f, Points2D& p) {
  const Render& r = f.r;
  const double iod = f.iod;
  const int x_mid = static_cast<int>(p.nose.x());
  const int y_tip = static_cast<int>(p.nose.y());
  const int h = std::max(2, static_cast<int>(0.04 * iod));
  auto most_concave = [&](int from, int to) {
    int at = from;
    double best = -std::numeric_limits<double>::infinity();
    for (int y = std::max(0, from); y <= to && y < r.height; ++y)
      if (f.concavity(f.smooth, x_mid, y, h) > best) best = f.concavity(f.smooth, x_mid, y, h), at = y;
    return at;
  };
  const int y_sub = most_concave(y_tip + static_cast<int>(0.04 * iod), y_tip + static_cast<int>(0.3 * iod));
  int y_sto = -1;
  for (int y = y_sub + static_cast<int>(0.08 * iod); y <= y_sub + static_cast<int>(0.45 * iod) && y < r.height - 1; ++y)
    if (depth(r, x_mid, y + 1) - depth(r, x_mid, y) > 0.03 * f.iod_world) {
      y_sto = y;
      break;
    }
  if (y_sto < 0) y_sto = most_concave(y_sub + static_cast<int>(0.1 * iod), y_sub + static_cast<int>(0.3 * iod));
  const double world_per_px = f.iod_world / iod;
  int y_chin = y_sto;
  for (int y = y_sto + static_cast<int>(0.2 * iod); y < r.height - 1 && y < y_sto + static_cast<int>(1.0 * iod); ++y) {
    const double a = depth(r, x_mid, y), b = depth(r, x_mid, y + 1);
    y_chin = y;
    if (!std::isfinite(b) || b - a > 0.1 * f.iod_world) break;  // background or a step to the neck
    if (FaceImage::at(f.smooth, x_mid, y + 1) - FaceImage::at(f.smooth, x_mid, y) > 2.75 * world_per_px)
      break;  // along the view ray
  }
  p.subnasale = {x_mid + 0.5, y_sub + 0.5};
  p.stomion = {x_mid + 0.5, y_sto + 0.5};
  p.chin = {x_mid + 0.5, y_chin + 0.5};
}

// Mouth corners: follow the lips' fold sideways from the stomion (the most concave pixel near
// the previous row, at the slit's small scale, which stands out from the wider folds of the
// cheeks) until it fades below a quarter of its strength at the stomion for more than a few
// pixels (small gaps are bridged).
void read_mouth_corners(const FaceImage& f, Points2D& p) {
  const double iod = f.iod;
  const int x_mid = static_cast<int>(p.nose.x());
  const int y_sto = static_cast<int>(p.stomion.y());
  const int h_slit = std::max(2, static_cast<int>(0.015 * iod));
  auto slit_at = [&](int x, int y) { return f.concavity(f.sharp, x, y, h_slit); };
  const double strength = slit_at(x_mid, y_sto);
  const int max_gap = std::max(2, static_cast<int>(0.02 * iod));
  for (int side : {-1, +1}) {
    int y = y_sto, last_x = x_mid, last_y = y_sto, gap = 0;
    for (int k = 1; k <= static_cast<int>(0.45 * iod); ++k) {
      const int x = x_mid + side * k;
      if (x < 0 || x >= f.r.width) break;
      int best_y = y;
      double best = -std::numeric_limits<double>::infinity();
      for (int dy = -2; dy <= 2; ++dy)
        if (slit_at(x, y + dy) > best) best = slit_at(x, y + dy), best_y = y + dy;
      y = best_y;
      if (best < strength / 4) {
        if (++gap > max_gap) break;
        continue;
      }
      gap = 0, last_x = x, last_y = y;
    }
    // Mouths are 0.48–0.64 of the outer eye-corner distance wide: a fold that fades sooner or
    // runs on into the cheek is cut back to that range.
    const int reach = std::clamp(std::abs(last_x - x_mid), static_cast<int>(0.24 * iod), static_cast<int>(0.32 * iod));
    last_x = x_mid + side * reach;
    (side < 0 ? p.right_mouth : p.left_mouth) = Eigen::Vector2d(last_x + 0.5, last_y + 0.5);
  }
}

// Reads the points from a render where the face is upright and frontal, given rough pixel
// positions of the two eye sockets and the nose tip and the eye distance in pixels `iod`.
std::optional<Points2D> read_face(const Render& r, const Eigen::Vector2d& right_eye, const Eigen::Vector2d& left_eye,
                                  const Eigen::Vector2d& nose, double iod, double iod_world, const LandmarkParams& lp) {
  Points2D p;
  const cv::Mat pockets = pocket_depth(r, iod / 30);
  const int e = static_cast<int>(0.18 * iod);  // sockets: the deepest spots near the rough eyes
  p.right_eye =
      deepest(pockets, r, cv::Rect(static_cast<int>(right_eye.x()) - e, static_cast<int>(right_eye.y()) - e, 2 * e, 2 * e));
  p.left_eye =
      deepest(pockets, r, cv::Rect(static_cast<int>(left_eye.x()) - e, static_cast<int>(left_eye.y()) - e, 2 * e, 2 * e));
  const auto tip = nearest_pixel(r, nose, static_cast<int>(0.15 * iod));
  if (!tip) return std::nullopt;
  p.nose = *tip;
  const FaceImage face(r, iod, iod_world);
  read_eye_corners(face, lp, p);
  read_midline(face, p);
  read_mouth_corners(face, p);
  return p;
}

}  // namespace

namespace {

// 2. Rough eyes and nose in the face box of the best view at full size: the nose tip first (the
// nearest point in the box's middle), then a socket on each side of it (the box of a turned face
// is not centred on the nose).
struct RoughFace {
  Eigen::Vector2d right_eye, left_eye, nose;
};

RoughFace rough_face(Detector& detector, const Render& r, const std::string& what, std::size_t views) {
  const auto face = detector.detect(r);
  if (!face) throw NoFaceError("no face found in " + what + " after " + std::to_string(views + 1) + " views");
  const cv::Rect fb = face->first;
  RoughFace f;
  f.nose = Eigen::Vector2d(fb.x + fb.width / 2.0, fb.y + 0.6 * fb.height);
  double nearest = std::numeric_limits<double>::infinity();
  for (int y = fb.y + fb.height * 35 / 100; y < fb.y + fb.height * 80 / 100; ++y)
    for (int x = fb.x + fb.width * 3 / 10; x < fb.x + fb.width * 7 / 10; ++x)
      if (depth(r, x, y) < nearest) nearest = depth(r, x, y), f.nose = {x + 0.5, y + 0.5};
  const cv::Mat pockets = pocket_depth(r, fb.width / 40.0);
  const int nx = static_cast<int>(f.nose.x()), band_y = fb.y + fb.height * 3 / 10, band_h = fb.height * 3 / 10;
  f.right_eye = deepest(pockets, r, cv::Rect(nx - fb.width * 45 / 100, band_y, fb.width * 4 / 10, band_h));
  f.left_eye = deepest(pockets, r, cv::Rect(nx + fb.width * 5 / 100, band_y, fb.width * 4 / 10, band_h));
  if ((f.left_eye - f.right_eye).norm() < 0.2 * fb.width)
    throw NoFaceError("no face found in " + what + ": no eye sockets on both sides of the nose");
  return f;
}

// The face's frame from one view's eyes: left along the eyes; out of the face the camera's
// forward axis with its component along the eyes' axis removed (that is the yaw between view and
// face); up completes it. The nose tip and the mouth stand too far out of the eye plane to help.
struct FaceAxes {
  Eigen::Vector3d left = Eigen::Vector3d::UnitX(), up = Eigen::Vector3d::UnitY(), out = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double iod = 0;
};

// 3. Frontal views in the face's frame (eyes level, nose below), each read and reframed by the
// points of the one before.
struct Frontal {
  Render render;
  Camera camera;
  Points2D points;
  FaceAxes axes;
};

Frontal read_frontal_views(const OffscreenRenderer& renderer, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Render r,
                           Camera cam, const RoughFace& rough, const GeometricParams& params, const LandmarkParams& lp,
                           const std::string& what, LandmarkResult& result) {
  std::optional<Points2D> points;
  FaceAxes a;
  for (int pass = 0; pass <= params.refinements; ++pass) {
    auto to3d = [&](const Eigen::Vector2d& q) { return render::back_project(r, V, F, q.x(), q.y()); };
    const auto re = to3d(pass == 0 ? rough.right_eye : points->right_eye);
    const auto le = to3d(pass == 0 ? rough.left_eye : points->left_eye);
    const auto no = to3d(pass == 0 ? rough.nose : points->nose);
    if (!re || !le || !no) throw NoFaceError("no face found in " + what + ": the eyes or the nose miss the surface");
    a.left = (le->position - re->position);
    const double eye_distance = a.left.norm();
    if (eye_distance <= 0) throw NoFaceError("no face found in " + what + ": degenerate eyes");
    a.left /= eye_distance;
    const Eigen::Vector3d eyes_mid = 0.5 * (re->position + le->position);
    a.out = -cam.axes().col(2);
    a.out -= a.left * a.left.dot(a.out);
    a.out.normalize();
    a.up = a.out.cross(a.left);
    // Sockets sit about 0.69 of the outer corner distance apart; once the corners are read (and
    // plausible), they give the distance.
    a.iod = internal::kOuterPerCentreEyeDistance * eye_distance;
    if (pass > 0)
      if (auto ro = to3d(points->right_outer), lo = to3d(points->left_outer); ro && lo) {
        const double corners = (lo->position - ro->position).norm();
        if (corners > 1.2 * eye_distance && corners < 1.8 * eye_distance) a.iod = corners;
      }
    a.centre = 0.5 * (eyes_mid + no->position);
    cam =
        render::frame_sphere(a.centre, 1.2 * a.iod, -a.out, a.up, {.width = params.final_size, .height = params.final_size});
    r = renderer.render(cam);
    result.views.push_back({cam.axes().col(2), cam.axes().col(1), std::nan(""), true});
    const Eigen::Vector3d pr = cam.project(re->position), pl = cam.project(le->position), pn = cam.project(no->position);
    const double iod_px = internal::kOuterPerCentreEyeDistance * (pl - pr).head<2>().norm();
    points = read_face(r, pr.head<2>(), pl.head<2>(), pn.head<2>(), iod_px, a.iod, lp);
    if (!points) throw NoFaceError("no face found in " + what + ": the nose misses the surface");
  }
  return {std::move(r), cam, *points, a};
}

// 4. Back onto the surface; eye and mouth corners from the rim, not the socket behind.
void back_project_named(const Frontal& f, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const LandmarkParams& lp,
                        LandmarkResult& result) {
  const double step = lp.opening_depth_iod * f.axes.iod;
  const Points2D& p = f.points;
  const std::pair<const char*, Eigen::Vector2d> named[] = {{"right_eye_outer", p.right_outer},
                                                           {"right_eye_inner", p.right_inner},
                                                           {"left_eye_inner", p.left_inner},
                                                           {"left_eye_outer", p.left_outer},
                                                           {"nose_tip", p.nose},
                                                           {"subnasale", p.subnasale},
                                                           {"right_mouth_corner", p.right_mouth},
                                                           {"left_mouth_corner", p.left_mouth},
                                                           {"chin", p.chin}};
  for (const auto& [name, q] : named) {
    const std::string n = name;
    const bool rim = n.find("eye") != std::string::npos || n.find("mouth") != std::string::npos;
    const Eigen::Vector2d at = rim ? internal::onto_rim(f.render, q, lp.rim_radius_px, step) : q;
    const auto sp = render::back_project(f.render, V, F, at.x(), at.y());
    if (!sp) {
      ++result.rejected;
      continue;
    }
    Landmark l;
    l.name = n;
    l.xyz = sp->position;
    l.triangle = sp->triangle;
    l.barycentric = sp->barycentric;
    result.landmarks.points.push_back(std::move(l));
  }
}

}  // namespace

LandmarkResult detect_landmarks_geometric(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                          const GeometricParams& params, const std::string& what, const SearchMesh* search) {
  LandmarkResult result;
  Detector detector(params.cascade);
  // 1. Orientation: the candidate view the cascade trusts most, on a coarse stand-in of a dense mesh.
  const internal::DetectionScene scene(V, F, params.search_proxy_triangles, search);
  const ViewRecord best = scene.search(
      params.search_size,
      [&](const Render& r) -> std::optional<double> {
        const auto face = detector.detect(r);
        return face ? std::optional<double>(face->second) : std::nullopt;
      },
      // Not refined: the cascade's score does not peak at the frontal view (refining turned the
      // Z-up template away from it: chin 16 mm off, against under 12 without).
      what, result.views, /*refine=*/false);
  Render r = scene.view(best, params.final_size);
  const Camera cam = r.camera;
  const RoughFace rough = rough_face(detector, r, what, result.views.size());
  const LandmarkParams lp;
  Frontal frontal = read_frontal_views(scene.renderer, V, F, std::move(r), cam, rough, params, lp, what, result);
  back_project_named(frontal, V, F, lp, result);
  result.face_frame.col(0) = frontal.axes.left;
  result.face_frame.col(1) = frontal.axes.up;
  result.face_frame.col(2) = frontal.axes.out;
  result.face_center = frontal.axes.centre;
  result.interocular = frontal.axes.iod;
  result.frontal = std::move(frontal.render);
  return result;
}

}  // namespace fx::detect
