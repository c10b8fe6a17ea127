#include "detect/comparison.h"

#include "detect/overlay.h"
#include "render/offscreen_renderer.h"

namespace fx::detect {

void write_landmark_pairs_png(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::FaceView& view,
                              const std::vector<LandmarkPair>& pairs, const std::string& path, int size) {
  render::FramingParams framing;
  framing.width = framing.height = size;
  framing.fill = 0.95;
  const render::Camera camera = render::frame_view(view, V, framing);
  const render::OffscreenRenderer renderer(V, F);
  const render::Render image = renderer.render(camera);
  std::vector<OverlayPoint> points;
  for (const LandmarkPair& p : pairs) {
    points.push_back({camera.project(p.manual).head<2>(), "", {255, 60, 60}});
    points.push_back({camera.project(p.automatic).head<2>(), p.label, {255, 220, 0}});
  }
  write_overlay_png(image, points, path);
}

}  // namespace fx::detect
