#include "detect/comparison.h"

#include "detect/overlay.h"
#include "render/offscreen_renderer.h"

namespace fx::detect {

void write_landmark_pairs_png(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const render::FaceView& view,
                              const std::vector<LandmarkPair>& pairs, const std::string& path, int size,
                              const std::string& label_note) {
  render::FramingParams framing;
  framing.width = framing.height = size;
  framing.fill = 0.95;
  const render::Camera camera = render::frame_view(view, V, framing);
  const render::OffscreenRenderer renderer(V, F);
  const render::Render image = renderer.render(camera);
  std::vector<OverlayPoint> points;
  bool refined = false;
  for (const LandmarkPair& p : pairs) {
    points.push_back({camera.project(p.manual).head<2>(), "", kManualColour});
    if (p.refined) points.push_back({camera.project(*p.refined).head<2>(), "", kRefinedColour}), refined = true;
    points.push_back({camera.project(p.automatic).head<2>(), p.label, kAutomaticColour});
  }
  std::vector<LegendEntry> legend{{"manual: the given points", kManualColour},
                                  {"automatic: detected on the target", kAutomaticColour}};
  if (refined) legend.push_back({"refined: the automatic fit's template landmarks", kRefinedColour});
  if (!label_note.empty()) legend.push_back({label_note, {235, 235, 235}});
  write_overlay_png(image, points, path, legend);
}

}  // namespace fx::detect
