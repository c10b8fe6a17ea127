#include "detect/landmark_backend.h"

#include "core/errors.h"
#include "core/geometry/loop_subdivision.h"
#include "core/geometry/triangle_bvh.h"
#include "core/geometry/vertex_clustering.h"
#include "detect/geometric_landmarks.h"
#include "detect/surface_look.h"

namespace fx::detect {

const char* to_string(LandmarkBackend b) {
  for (const auto& n : kLandmarkBackendNames)
    if (n.backend == b) return n.name;
  return "unknown";
}

std::optional<LandmarkBackend> parse_landmark_backend(const std::string& name) {
  for (const auto& n : kLandmarkBackendNames)
    if (name == n.name) return n.backend;
  return std::nullopt;
}

namespace {

LandmarkResult run_backend(LandmarkBackend backend, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                           const DlibFaceModel* model, const std::string& what, const render::SurfaceLook* look,
                           const SearchMesh* search = nullptr, const TriangleBvh* surface = nullptr) {
  if (backend == LandmarkBackend::Geometric) return detect_landmarks_geometric(V, F, {}, what, search);
  if (!model) throw InvalidInputError(what + ": the dlib landmark backend needs its model loaded");
  return detect_landmarks(V, F, *model, {}, what, look, search, surface);
}

}  // namespace

namespace {

// Moves every landmark of `r`, found on a stand-in of the mesh (V, F), to the closest point of
// the mesh itself (`given`: its hierarchy, when the caller has one).
void onto_mesh(LandmarkResult& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const TriangleBvh* given) {
  std::optional<TriangleBvh> own;
  const TriangleBvh& surface = given ? *given : own.emplace(V, F);
  for (Landmark& l : r.landmarks.points) {
    const ClosestPoint c = surface.closest(l.xyz);
    if (c.triangle < 0) continue;
    l.xyz = c.point;
    l.triangle = c.triangle;
    l.barycentric = c.barycentric;
  }
}

}  // namespace

LandmarkResult detect_landmarks_with(LandmarkBackend backend, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                     const DlibFaceModel* model, const std::string& what, const BackendParams& params,
                                     const render::SurfaceLook* look, const TriangleBvh* surface) {
  if (F.rows() > params.max_triangles) {
    // Every view rasterises every triangle: a dense scan is detected on a clustered stand-in of
    // it, and each point then moved to the closest point of the mesh itself.
    const ClusteredMesh coarse = cluster_vertices(V, F, {.target_triangles = params.max_triangles});
    LandmarkResult r = run_backend(backend, coarse.V, coarse.F, model, what, nullptr);
    onto_mesh(r, V, F, surface);
    return r;
  }
  if (F.rows() == 0 || F.rows() >= params.min_triangles)
    return run_backend(backend, V, F, model, what, look, nullptr, surface);
  // A coarse mesh: detected on its Loop subdivision, painted alike.
  Subdivision s = loop_subdivide(V, F);
  render::SurfaceLook finer = look ? subdivided_look(*look, F, s) : render::SurfaceLook{};
  for (int level = 1; level < 3 && s.F.rows() < params.min_triangles; ++level) {
    Subdivision next = loop_subdivide(s.V, s.F);
    if (look) finer = subdivided_look(finer, s.F, next);
    s = std::move(next);
  }
  // The orientation search only needs a face, and renders the mesh as it is, at a quarter of
  // the triangles or less.
  const SearchMesh as_it_is{&V, &F};
  try {
    LandmarkResult r = run_backend(backend, s.V, s.F, model, what, look ? &finer : nullptr, &as_it_is);
    onto_mesh(r, V, F, surface);
    return r;
  } catch (const NoFaceError&) {
    // dlib's face detector is near its threshold on some coarse heads, and a millimetre of
    // smoothing can tip it either way: the mesh as it is gets its chance too.
    return run_backend(backend, V, F, model, what, look);
  }
}

}  // namespace fx::detect
