// facexfer — benchmarks of the CPU drawings of render/ on real data (../shared). Run:
//   build/benchmarks/bench_render --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "core/io/obj_io.h"
#include "render/offscreen_renderer.h"
#include "render/visible_inside_out.h"
#include "render/zbuffer.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

namespace {

std::string shared(const std::string& rel) {
  std::filesystem::path dir = FACEXFER_SHARED_DIR;
  if (const char* env = std::getenv("FACEXFER_SHARED")) dir = env;
  return (dir / rel).string();
}

// The ICT template as the visible repair draws it: every triangle, its face seen from the
// front (cm: the mean of its 68 landmarks, 1.05 × its 8.92 cm outer eye-corner distance).
struct Ict {
  fx::Mesh neutral = fx::read_obj(shared("data/ict-facekit/template/neutral.obj"));
  fx::render::FaceView face;
  Ict() {
    face.center = Eigen::Vector3d(0, -0.26, 9.44);
    face.radius = 1.05 * 8.92;
  }
  fx::render::VisibleInsideOutInput input(const Eigen::MatrixX3d& V) const {
    fx::render::VisibleInsideOutInput in;
    in.V = &V;
    in.F = &neutral.F;
    in.face = face;
    return in;
  }
};

const Ict& ict() {
  static const Ict data;
  return data;
}

// The seven views of the neutral, all drawn.
void BM_VisibleInsideOutIctNeutral(benchmark::State& state) {
  const Ict& d = ict();
  const fx::render::VisibleInsideOutInput in = d.input(d.neutral.V);
  for (auto _ : state) benchmark::DoNotOptimize(fx::render::visible_inside_out(in));
}
BENCHMARK(BM_VisibleInsideOutIctNeutral)->Unit(benchmark::kMillisecond);

// One expression drawn against the neutral's drawing, as the repair draws each of the 53: what
// moved more than a twentieth of a 256 px pixel is drawn again.
void expression_against_neutral(benchmark::State& state, const std::string& name) {
  const Ict& d = ict();
  fx::render::VisibleInsideOutParams keep;
  keep.keep_ids = true;
  const fx::render::VisibleInsideOut base = fx::render::visible_inside_out(d.input(d.neutral.V), keep);
  const Eigen::MatrixX3d E = fx::read_obj(shared("data/ict-facekit/template/expressions/" + name + ".obj")).V;
  const double still = 0.05 * keep.span * d.face.radius / keep.size;
  std::vector<char> moved(static_cast<std::size_t>(E.rows()));
  for (Eigen::Index v = 0; v < E.rows(); ++v)
    moved[static_cast<std::size_t>(v)] = (E.row(v) - d.neutral.V.row(v)).norm() > still;
  fx::render::VisibleInsideOutInput in = d.input(E);
  in.baseline = &base;
  in.moved = &moved;
  fx::render::VisibleInsideOutParams params;
  params.per_triangle = true;
  for (auto _ : state) benchmark::DoNotOptimize(fx::render::visible_inside_out(in, params));
}
void BM_VisibleInsideOutIctEyeBlink(benchmark::State& state) { expression_against_neutral(state, "eyeBlink_L"); }
void BM_VisibleInsideOutIctSmile(benchmark::State& state) { expression_against_neutral(state, "mouthSmile_L"); }
void BM_VisibleInsideOutIctJawOpen(benchmark::State& state) { expression_against_neutral(state, "jawOpen"); }
BENCHMARK(BM_VisibleInsideOutIctEyeBlink)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VisibleInsideOutIctSmile)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VisibleInsideOutIctJawOpen)->Unit(benchmark::kMillisecond);

// OSMesa renders of the ICT template (52.8k triangles) from the front: a preview's expression
// thumbnail (128 px, colour only) and a detection view (512 px, colour, ids and depth); and a
// 12-triangle mesh at 128 px, what a render costs whatever the mesh.
fx::render::Camera front(int size) {
  return fx::render::frame_sphere(ict().face.center, ict().face.radius, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                  {.width = size, .height = size});
}
void BM_OsmesaIctThumbnail(benchmark::State& state) {
  const fx::render::OffscreenRenderer renderer(ict().neutral.V, ict().neutral.F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(front(128), {.ids = false}));
}
void BM_OsmesaIctThumbnailNewRenderer(benchmark::State& state) {
  for (auto _ : state) {
    const fx::render::OffscreenRenderer renderer(ict().neutral.V, ict().neutral.F);
    benchmark::DoNotOptimize(renderer.render(front(128), {.ids = false}));
  }
}
void BM_OsmesaIctDetectionView(benchmark::State& state) {
  const fx::render::OffscreenRenderer renderer(ict().neutral.V, ict().neutral.F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(front(512)));
}
void BM_OsmesaIctDetectionViewColourOnly(benchmark::State& state) {
  const fx::render::OffscreenRenderer renderer(ict().neutral.V, ict().neutral.F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(front(512), {.ids = false}));
}
void BM_OsmesaBoxThumbnail(benchmark::State& state) {
  Eigen::MatrixX3d V(8, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  V = (V.array() - 0.5) * 10;
  V.col(2).array() += 9;
  Eigen::MatrixX3i F(12, 3);
  F << 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3;
  const fx::render::OffscreenRenderer renderer(V, F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(front(128), {.ids = false}));
}
// A detection view of the 49k-vertex ict-01 scan (98k triangles), 512 px: its id and depth
// images by OSMesa (an id pass and an exact ray per pixel) and by the CPU z-buffer
// (render/zbuffer), and its colour image by OSMesa.
struct Ict01View {
  fx::Mesh m = fx::read_obj(shared("bench/ict-dev/ict-01-scan-cm/target.obj"));
  fx::render::Camera camera =
      fx::render::frame_points(m.V, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), {.width = 512, .height = 512});
};
void BM_IdImagesIct01DetectionView(benchmark::State& state) {
  const Ict01View v;
  const fx::render::OffscreenRenderer renderer(v.m.V, v.m.F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(v.camera, {.shaded = false}));
}
void BM_ZBufferIct01DetectionView(benchmark::State& state) {
  const Ict01View v;
  for (auto _ : state)
    benchmark::DoNotOptimize(fx::render::draw_zbuffer(fx::render::project_vertices(v.m.V, v.camera), v.m.F, v.camera));
}
void BM_OsmesaIct01DetectionViewColour(benchmark::State& state) {
  const Ict01View v;
  const fx::render::OffscreenRenderer renderer(v.m.V, v.m.F);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(v.camera, {.ids = false}));
}
BENCHMARK(BM_IdImagesIct01DetectionView)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZBufferIct01DetectionView)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaIct01DetectionViewColour)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaIctThumbnail)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaIctThumbnailNewRenderer)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaIctDetectionView)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaIctDetectionViewColourOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OsmesaBoxThumbnail)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
