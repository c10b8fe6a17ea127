// facexfer — benchmarks of the core stages on real data (../shared). Run:
//   build/benchmarks/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "core/clean/clean_mesh.h"
#include "core/geometry/closest_point.h"
#include "core/geometry/mirror_symmetry.h"
#include "core/io/file_bytes.h"
#include "core/io/obj_io.h"
#include "core/io/ply_io.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

std::string shared(const std::string& rel) {
  std::filesystem::path dir = FACEXFER_SHARED_DIR;
  if (const char* env = std::getenv("FACEXFER_SHARED")) dir = env;
  return (dir / rel).string();
}

const std::string kIct = "data/ict-facekit/template/neutral.obj";

void BM_ReadObjIct(benchmark::State& state) {
  const std::string bytes = fx::read_file_bytes(shared(kIct));
  for (auto _ : state) benchmark::DoNotOptimize(fx::parse_obj(bytes, "ict"));
  state.SetBytesProcessed(state.iterations() * bytes.size());
}
BENCHMARK(BM_ReadObjIct)->Unit(benchmark::kMillisecond);

void BM_ReadObjIctFromDisk(benchmark::State& state) {
  const std::string path = shared(kIct);
  const auto size = std::filesystem::file_size(path);
  for (auto _ : state) benchmark::DoNotOptimize(fx::read_obj(path));
  state.SetBytesProcessed(state.iterations() * size);
}
BENCHMARK(BM_ReadObjIctFromDisk)->Unit(benchmark::kMillisecond);

void BM_ReadFileBytesIct(benchmark::State& state) {
  const std::string path = shared(kIct);
  for (auto _ : state) benchmark::DoNotOptimize(fx::read_file_bytes(path));
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(path));
}
BENCHMARK(BM_ReadFileBytesIct)->Unit(benchmark::kMillisecond);

void BM_FormatObjIct(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared(kIct));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = fx::format_obj(m);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_FormatObjIct)->Unit(benchmark::kMillisecond);

// What the pipeline does per expression: faces and UVs formatted once, positions with 9 digits.
void BM_FormatExpressionObjIct(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared(kIct));
  const fx::ObjFormatter formatter(m, {.significant_digits = 9});
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string s = formatter.format(m.V);
    bytes = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}
BENCHMARK(BM_FormatExpressionObjIct)->Unit(benchmark::kMillisecond);

// The same written atomically to disk (temporary file, rename), as the pipeline writes them.
void BM_WriteExpressionObjIct(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared(kIct));
  const fx::ObjFormatter formatter(m, {.significant_digits = 9});
  const std::string out = (std::filesystem::temp_directory_path() / "facexfer-bench-expression.obj").string();
  for (auto _ : state) formatter.write(m.V, out);
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(out));
  std::filesystem::remove(out);
}
BENCHMARK(BM_WriteExpressionObjIct)->Unit(benchmark::kMillisecond);

void BM_WriteObjIct(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared(kIct));
  const std::string out = (std::filesystem::temp_directory_path() / "facexfer-bench.obj").string();
  for (auto _ : state) fx::write_obj(m, out);
  state.SetBytesProcessed(state.iterations() * std::filesystem::file_size(out));
  std::filesystem::remove(out);
}
BENCHMARK(BM_WriteObjIct)->Unit(benchmark::kMillisecond);

void BM_ReadPlyIct02(benchmark::State& state) {
  const std::string bytes = fx::read_file_bytes(shared("bench/ict-dev/ict-02-pieces-mm/target.ply"));
  for (auto _ : state) benchmark::DoNotOptimize(fx::parse_ply(bytes, "ict-02"));
  state.SetBytesProcessed(state.iterations() * bytes.size());
}
BENCHMARK(BM_ReadPlyIct02)->Unit(benchmark::kMillisecond);

void BM_CleanIct05Soup(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared("bench/ict-dev/ict-05-soup/target.obj"));
  for (auto _ : state) benchmark::DoNotOptimize(fx::clean_mesh(m));
  state.counters["triangles"] = static_cast<double>(m.triangle_count());
}
BENCHMARK(BM_CleanIct05Soup)->Unit(benchmark::kMillisecond);

void BM_CleanIct02Pieces(benchmark::State& state) {
  const fx::Mesh m = fx::read_ply(shared("bench/ict-dev/ict-02-pieces-mm/target.ply"));
  for (auto _ : state) benchmark::DoNotOptimize(fx::clean_mesh(m));
}
BENCHMARK(BM_CleanIct02Pieces)->Unit(benchmark::kMillisecond);

// Exact closest points on a cleaned 49k-vertex scan target: the query pattern of projection,
// relaxation and smoothing (points near the surface, as after the warp).
void BM_ClosestPointIct01(benchmark::State& state) {
  const fx::Mesh m = fx::clean_mesh(fx::read_obj(shared("bench/ict-dev/ict-01-scan-cm/target.obj"))).mesh;
  const fx::SurfaceIndex index(m.V, m.F);
  std::vector<Eigen::Vector3d> queries;
  const Eigen::Vector3d size = m.V.colwise().maxCoeff() - m.V.colwise().minCoeff();
  for (Eigen::Index v = 0; v < m.V.rows(); v += 7)
    queries.push_back(m.V.row(v).transpose() +
                      0.003 * size.norm() * Eigen::Vector3d(std::sin(v), std::cos(3.0 * v), std::sin(5.0 * v)));
  for (auto _ : state)
    for (const Eigen::Vector3d& q : queries) benchmark::DoNotOptimize(index.closest(q));
  state.SetItemsProcessed(state.iterations() * queries.size());
}
BENCHMARK(BM_ClosestPointIct01)->Unit(benchmark::kMillisecond);

void BM_SurfaceIndexBuildIct01(benchmark::State& state) {
  const fx::Mesh m = fx::clean_mesh(fx::read_obj(shared("bench/ict-dev/ict-01-scan-cm/target.obj"))).mesh;
  for (auto _ : state) benchmark::DoNotOptimize(fx::SurfaceIndex(m.V, m.F));
}
BENCHMARK(BM_SurfaceIndexBuildIct01)->Unit(benchmark::kMillisecond);

// The template's mirror map as load_template builds it (template_mirror → mirror_map: the
// index, the plane, each vertex's partner) on the ICT neutral as read (26.7k vertices, inner
// pieces included), started from its x axis through the centre of its bounding box
// (template_mirror starts from the landmarks' midpoints, on the same mid-plane); 9 cm stands for
// the eye distance.
void BM_TemplateMirrorIct(benchmark::State& state) {
  const fx::Mesh m = fx::read_obj(shared(kIct));
  const Eigen::Vector3d centre = 0.5 * (m.V.colwise().maxCoeff() + m.V.colwise().minCoeff()).transpose();
  for (auto _ : state) benchmark::DoNotOptimize(fx::mirror_map(m.V, m.F, centre, Eigen::Vector3d::UnitX(), 9.0));
}
BENCHMARK(BM_TemplateMirrorIct)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
