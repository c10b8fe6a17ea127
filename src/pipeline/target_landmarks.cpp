#include "pipeline/target_landmarks.h"

#include "core/io/landmark_io.h"
#include "core/io/mesh_io.h"
#include "detect/overlay.h"

#include <numeric>

namespace fx::pipeline {

namespace {

// The mesh as it is, as if cleaning had kept everything.
CleanResult uncleaned(Mesh mesh) {
  CleanResult r;
  r.vertex_origin.resize(mesh.vertex_count());
  std::iota(r.vertex_origin.begin(), r.vertex_origin.end(), 0);
  r.triangle_origin.resize(mesh.triangle_count());
  std::iota(r.triangle_origin.begin(), r.triangle_origin.end(), 0);
  r.mesh = std::move(mesh);
  return r;
}

}  // namespace

TargetLandmarks detect_target_landmarks(const std::string& mesh_path, const FaceTemplate* tmpl,
                                        const detect::DlibFaceModel* model, const TargetLandmarksParams& params) {
  TargetLandmarks out;
  PreparedTarget target;
  target.name = mesh_path;
  target.mesh_path = mesh_path;
  detect::DecodedLook look;
  {
    const Mesh mesh = read_mesh(mesh_path);
    if (!params.reference_file.empty()) out.reference = read_landmarks(params.reference_file, &mesh);
    target.cleaned = params.clean ? clean_mesh(mesh, {}, mesh_path) : uncleaned(mesh);
    if (params.fit.paint_detection) look = surface_look_of(mesh, mesh_path, target.cleaned, out.colour_problems);
  }
  const Mesh& surface = target.cleaned.mesh;
  const render::SurfaceLook* painted = look.look.empty() ? nullptr : &look.look;
  out.detection = detect::detect_landmarks_with(params.fit.backend, surface.V, surface.F, model, mesh_path, {}, painted);
  out.detection_look = detection_look_name(out.detection, painted);
  for (Landmark& l : out.detection.landmarks.points)  // triangle ids of the file's triangles
    if (l.triangle >= 0) l.triangle = target.cleaned.triangle_origin[l.triangle];
  if (!tmpl) {
    out.landmarks = out.detection.landmarks;
    return out;
  }
  target.landmarks = out.detection.landmarks;
  target.landmark_source = LandmarkSource::Detected;
  target.detection_look = out.detection_look;
  target.outline = out.detection.outline;
  TargetParams fit_only = params.fit;
  fit_only.review = false;  // only the fitted landmarks are wanted
  out.landmarks = fit_prepared_target(*tmpl, std::move(target), fit_only).fitted_landmarks;
  for (Landmark& l : out.landmarks.points) l.triangle = -1, l.barycentric.setZero();  // they referred to the template
  out.refined = true;
  return out;
}

void write_landmark_overlay(const TargetLandmarks& t, const std::string& path) {
  const render::Camera& camera = t.detection.frontal.camera;
  std::vector<detect::OverlayPoint> points;
  for (const Landmark& l : t.landmarks.points) {
    const bool named = is_named_landmark(l.name);
    points.push_back({camera.project(l.xyz).head<2>(), named ? l.name : "",
                      named ? Eigen::Vector3i(255, 255, 0) : Eigen::Vector3i(0, 255, 0)});
  }
  for (const Landmark& l : t.reference.points)
    points.push_back({camera.project(l.xyz).head<2>(), "", Eigen::Vector3i(255, 40, 40)});
  detect::write_overlay_png(t.detection.frontal, points, path);
}

}  // namespace fx::pipeline
