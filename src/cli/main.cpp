// facexfer — command-line entry point: parse, run one command, map errors to exit codes.
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "core/config.h"
#include "core/errors.h"
#include "pipeline/batch.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>

#ifdef __GLIBC__
#include <malloc.h>
#include <unistd.h>
#endif

namespace {

using fx::detect::LandmarkBackend;

CLI::Option* add_backend(CLI::App* cmd, LandmarkBackend& backend) {
  std::map<std::string, LandmarkBackend> backends;
  for (const auto& n : fx::detect::kLandmarkBackendNames) backends.emplace(n.name, n.backend);
  return cmd
      ->add_option("--backend", backend,
                   "Automatic landmarks: dlib (68 points, default) or geometric (9 points, no learned landmark model)")
      ->transform(CLI::CheckedTransformer(backends))
      ->default_str("dlib");
}

// K/N with 1 <= K <= N.
const CLI::Validator kShard(
    [](std::string& s) {
      return fx::pipeline::parse_shard(s) ? std::string() : std::string("use K/N with 1 <= K <= N, e.g. 2/8");
    },
    "K/N");

// How the fit runs: options of fit, batch and compare.
void add_fit_stage_options(CLI::App* cmd, fx::cli::FitOptions& fit) {
  cmd->add_option("--template", fit.template_dir, "Template folder (neutral.obj, expressions/; default: ICT-FaceKit)");
  cmd->add_option("--template-landmarks", fit.template_landmarks, "Template landmarks (vertex ids, JSON or .pp)");
  cmd->add_option("--mtl", fit.template_mtl,
                  "The template's material library (default: its mtllib, found beside it, above it or in a folder "
                  "beside that)");
  cmd->add_option("--materials", fit.template_look,
                  "Look file naming the template's see-through shells, their opacity and display colours (default: "
                  "materials.json in the template folder, else the built-in one)");
  cmd->add_option("--shells", fit.shells, "The template's see-through shells in the .glb: transparent, drop or opaque")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, fx::pipeline::ShellMode>{{"transparent", fx::pipeline::ShellMode::Transparent},
                                                         {"drop", fx::pipeline::ShellMode::Drop},
                                                         {"opaque", fx::pipeline::ShellMode::Opaque}}))
      ->default_str("transparent");
  cmd->add_option("--projection", fit.projection, "closest (surface point) or vertex (seed paper)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, fx::ProjectionMode>{
          {"closest", fx::ProjectionMode::ClosestPoint}, {"vertex", fx::ProjectionMode::NearestVertex}}))
      ->default_str("closest");
  cmd->add_option_function<std::vector<int>>(
         "--rbf-levels", [&fit](const std::vector<int>& v) { fit.rbf_levels = v; },
         "Dense RBF centres per level (0 for none; default 100,300,1000, or 100,300 with detected landmarks)")
      ->delimiter(',');
  cmd->add_option_function<int>(
         "--icp-rounds", [&fit](int n) { fit.icp_rounds = n; }, "Dense ICP rounds refining the similarity (at most)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option_function<double>(
         "--landmark-regularization", [&fit](double r) { fit.landmark_regularization = r; },
         "Landmark RBF regularisation (inter-ocular distances; switches the landmark RBF on for detected landmarks)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option_function<fx::RbfKernel>(
         "--landmark-kernel", [&fit](fx::RbfKernel k) { fit.landmark_kernel = k; },
         "Landmark RBF kernel: linear or gaussian (switches the landmark RBF on for detected landmarks)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, fx::RbfKernel>{{"linear", fx::RbfKernel::Linear}, {"gaussian", fx::RbfKernel::Gaussian}}));
  cmd->add_flag("--no-brows", fit.no_brows, "Leave the brow landmarks (iBUG 17-26) out of the fit");
  cmd->add_flag("--no-slide", fit.no_slide, "Skip sliding the projected skin along the target (even spacing)");
  cmd->add_flag("--no-relax", fit.no_relax, "Skip fold relaxation");
  cmd->add_flag("--no-smooth", fit.no_smooth, "Skip bilateral-normal smoothing");
  cmd->add_flag("--no-tuck", fit.no_tuck, "Leave triangles lying on the target inside-out where they are");
  cmd->add_flag("--no-seat-lids", fit.no_seat_lids,
                "Leave the lid margins where the slide put them on a scan whose eyes are closed over by the eyeball");
  cmd->add_flag("--no-lid-contacts", fit.no_lid_contacts,
                "Transfer expressions as they are, without keeping the template's lid contacts (a blink then stays "
                "open where the fitted lids stand wider apart)");
  cmd->add_flag("--no-outline", fit.no_outline,
                "Leave the detected jaw line out of the fit (by default its points are paired with the template's "
                "own silhouette in each view)");
  cmd->add_flag("--no-repair", fit.no_repair,
                "Leave skin a viewer would see inside-out where the fit and the transfer put it (by default it is "
                "rebuilt in the template's own shape there, on the neutral and on every expression)");
  cmd->add_flag("--no-paint", fit.no_paint,
                "Detect landmarks on the shaded geometry, not on renders painted with the target's texture or "
                "vertex colours");
  cmd->add_flag("--snap-hidden-parts", fit.snap_hidden_parts,
                "Fit the template's hidden walls (nostrils, inner lips, lid margins) to the target even where it has none");
  add_backend(cmd, fit.backend);
  cmd->add_option(
      "--cache-dir", fit.cache_dir,
      "Where the template's detected landmarks and hidden parts are kept between runs (default: $FACEXFER_CACHE, "
      "$XDG_CACHE_HOME/facexfer or ~/.cache/facexfer)");
  cmd->add_flag("--no-cache", fit.no_cache, "Detect the template's landmarks and hidden parts again and keep nothing");
  cmd->add_flag("-q,--quiet", fit.quiet, "Print nothing on success");
}

// What the fit writes.
void add_output_options(CLI::App* cmd, fx::cli::OutputOptions& out) {
  cmd->add_flag("--no-expressions", out.no_expressions, "Fit the neutral only (no expressions, no .glb morph targets)");
  cmd->add_option("--outputs", out.formats,
                  "Files to write per target, comma-separated, of: obj (neutral.obj, expressions/*.obj), ply, glb "
                  "(<target>.glb, overlay/), preview (preview.png); default obj,glb,preview. report.json and the "
                  "landmarks are always written")
      ->delimiter(',')
      ->check(CLI::IsMember({"obj", "ply", "glb", "preview"}));
  cmd->add_flag("--ply", out.ply, "Also write neutral.ply and expressions/<name>.ply (adds ply to --outputs)");
  cmd->add_flag("--no-glb", out.no_glb, "Do not write <target>.glb (takes glb from --outputs)");
  cmd->add_option("--transfer", out.transfer, "Expression transfer: similarity (global) or local (per-vertex frames)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, fx::TransferMode>{
          {"similarity", fx::TransferMode::Similarity}, {"local", fx::TransferMode::LocalFrames}}))
      ->default_str("similarity");
  cmd->add_option("--animation", out.animation, "Weights CSV (frame,name,weight) animated in the .glb");
  cmd->add_option("--sweep", out.sweep_frames, "Animate each expression 0->1->0 over N frames (no CSV; N >= 2)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--fps", out.fps, "Animation frames per second")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--frames", out.frames, "Also write frames/frame_NNNNN.obj for every animation frame");
  cmd->add_flag("--no-previews", out.no_preview, "Do not render preview.png (takes preview from --outputs)");
}

void add_fit_options(CLI::App* cmd, fx::cli::FitOptions& fit) {
  add_fit_stage_options(cmd, fit);
  add_output_options(cmd, fit.output);
}

// One function per command: its options into its options struct.
CLI::App* add_info(CLI::App& app, fx::cli::InfoOptions& info) {
  auto* cmd = app.add_subcommand("info", "Counts, bounding box, components and what cleaning would remove from MESH");
  cmd->add_option("MESH", info.mesh, "OBJ, PLY or glTF (.glb/.gltf) file (default: the ICT-FaceKit neutral)");
  cmd->add_flag("--json", info.json, "Print JSON instead of text");
  cmd->add_flag("--allow-nonfinite", info.allow_non_finite,
                "Accept NaN/Inf coordinates (their faces are dropped) instead of rejecting");
  return cmd;
}

CLI::App* add_clean(CLI::App& app, fx::cli::CleanOptions& clean) {
  auto* cmd = app.add_subcommand("clean", "Weld, drop degenerate faces and inner pieces; write the surface to fit");
  cmd->add_option("MESH", clean.mesh, "OBJ, PLY or glTF (.glb/.gltf) file (default: the ICT-FaceKit neutral)");
  cmd->add_option("-o,--out", clean.out, "Output mesh (.obj or .ply)")->required();
  cmd->add_option("--report", clean.report, "Also write the cleaning report as JSON");
  cmd->add_flag("--no-weld", clean.no_weld, "Do not merge coincident vertices");
  cmd->add_flag("--keep-pieces", clean.keep_pieces, "Do not remove inner/dangling pieces");
  cmd->add_flag("--allow-nonfinite", clean.allow_non_finite, "Accept NaN/Inf coordinates (their faces are dropped)");
  cmd->add_flag("-q,--quiet", clean.quiet, "Print nothing on success");
  return cmd;
}

CLI::App* add_landmarks(CLI::App& app, fx::cli::LandmarksOptions& lm) {
  auto* cmd = app.add_subcommand("landmarks", "Find 3D facial landmarks automatically (render, detect, back-project, fuse)");
  cmd->add_option("MESH", lm.mesh, "OBJ, PLY or glTF (.glb/.gltf) file (default: the ICT-FaceKit neutral)");
  cmd->add_option("-o,--out", lm.out, "Landmarks to write: JSON, or menpo LJSON when it ends in .ljson")->required();
  cmd->add_option("--overlay", lm.overlay, "Also write the frontal render with the points (PNG)");
  cmd->add_option("--depth-png", lm.depth_png, "Also write the frontal depth image (PNG)");
  cmd->add_option("--reference", lm.reference, "Landmarks to draw in red on the overlay (JSON, .pp, vertex ids)");
  add_backend(cmd, lm.backend);
  cmd->add_option("--shape-predictor", lm.shape_predictor, "dlib 68-point model (.dat)");
  cmd->add_option("--refine", lm.refine,
                  "fit: fit the template and write its own landmarks where the fit put them (default when a "
                  "template is found; more accurate); none: the detector's points")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, fx::cli::Refine>{{"fit", fx::cli::Refine::Fit}, {"none", fx::cli::Refine::None}}));
  cmd->add_option("--template", lm.template_dir, "Template folder for --refine fit (default: ICT-FaceKit)");
  cmd->add_option("--cache-dir", lm.cache_dir, "Where the template's detected landmarks are kept between runs");
  cmd->add_flag("--no-cache", lm.no_cache, "Detect the template's landmarks again and keep nothing");
  cmd->add_flag("--no-clean", lm.no_clean, "Detect on the mesh as it is (keep inner pieces)");
  cmd->add_flag("--no-paint", lm.no_paint, "Detect on the shaded geometry, not painted with the mesh's texture or colours");
  cmd->add_flag("-q,--quiet", lm.quiet, "Print nothing on success");
  return cmd;
}

CLI::App* add_fit(CLI::App& app, fx::cli::FitOptions& fit) {
  auto* cmd = app.add_subcommand("fit", "Fit the template onto one target: template topology on the target's surface");
  cmd->add_option("--target", fit.target, "Target mesh (OBJ, PLY, .glb or .gltf)")->required();
  cmd->add_option("--out", fit.out, "Output folder (replaced if it holds an earlier output)")->required();
  cmd->add_option("--target-landmarks", fit.target_landmarks, "Target landmarks (JSON or .pp); default: detect");
  add_fit_options(cmd, fit);
  return cmd;
}

CLI::App* add_batch(CLI::App& app, fx::cli::BatchOptions& batch) {
  auto* cmd = app.add_subcommand("batch",
                                 "Fit and transfer every target of a folder or CSV list; resumable, in parallel, shardable");
  cmd->add_option("--targets", batch.targets, "Folder of OBJ/PLY/glTF targets, or CSV: mesh[,landmarks[,name]]")->required();
  cmd->add_option("--out", batch.out, "Output folder: OUT/<name>/..., OUT/summary.json, OUT/summary.csv")->required();
  cmd->add_option("-j,--jobs", batch.threads, "Targets processed in parallel")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--target-threads", batch.target_threads,
                  "Threads within each target (expression repairs, dense targets' indices, the preview beside the "
                  "files): jobs x this many run at once; the outputs are the same for any count")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cmd->add_option("--shard", batch.shard, "K/N: process only shard K of N (stable split by target name)")->check(kShard);
  cmd->add_flag("--no-resume", batch.no_resume, "Redo targets whose output is already complete");
  add_fit_options(cmd, batch.fit);
  return cmd;
}

CLI::App* add_compare(CLI::App& app, fx::cli::CompareOptions& compare) {
  auto* cmd = app.add_subcommand(
      "compare",
      "Fit with automatic and with manual landmarks; report how far apart landmarks, neutrals and expressions are");
  cmd->add_option("--target", compare.target, "Target mesh (OBJ, PLY, .glb or .gltf)");
  cmd->add_option("--manual", compare.manual, "Manual landmarks of the target (JSON or MeshLab .pp)");
  cmd->add_option("--targets", compare.targets, "Or a CSV list: mesh,manual_landmarks[,name]");
  cmd->add_option("--out", compare.out, "Output folder: auto/, manual/, compare.json (per target)")->required();
  cmd->add_option("--units", compare.mm_per_unit, "Target units (mm, cm, m): also report millimetres")
      ->transform(CLI::CheckedTransformer(std::map<std::string, double>{{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}}));
  add_fit_options(cmd, compare.fit);
  return cmd;
}

CLI::App* add_report(CLI::App& app, fx::cli::ReportOptions& report) {
  auto* cmd = app.add_subcommand(
      "report", "Merge the shard summaries in OUT (batch --shard K/N) into OUT/summary.json, summary.csv and report.html");
  cmd->add_option("OUT", report.out, "Batch output folder the shards wrote into")->required();
  cmd->add_flag("-q,--quiet", report.quiet, "Print nothing on success");
  return cmd;
}

// Runs the command; a library error becomes its exit code (README, "Exit codes").
int run_mapping_errors(const std::function<int()>& run) {
  try {
    return run();
  } catch (const fx::ParseError& e) {
    std::cerr << "facexfer: error: " << e.what() << "\n";
    return fx::cli::kInvalidInput;
  } catch (const fx::InvalidInputError& e) {
    std::cerr << "facexfer: error: " << e.what() << "\n";
    return fx::cli::kInvalidInput;
  } catch (const fx::IoError& e) {
    std::cerr << "facexfer: error: " << e.what() << "\n";
    return fx::cli::kIoError;
  } catch (const fx::Error& e) {
    std::cerr << "facexfer: error: " << e.what() << "\n";
    return fx::cli::kProcessingFailed;
  } catch (const std::bad_alloc&) {
    std::cerr << "facexfer: error: out of memory\n";
    return fx::cli::kInternalError;
  } catch (const std::exception& e) {
    std::cerr << "facexfer: internal error: " << e.what() << "\n";
    return fx::cli::kInternalError;
  }
}

// What --version says of the memory set-up (use_huge_pages): whether large arrays are advised into
// huge pages.
std::string memory_setup() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool on = tunables && std::string(tunables).find("glibc.malloc.hugetlb=1") != std::string::npos;
  return on ? "transparent huge pages advised (glibc.malloc.hugetlb=1)" : "4 KiB pages (glibc.malloc.hugetlb not 1)";
}

// The command line: parse, run the command it names.
int run(int argc, char** argv) {
  CLI::App app{"facexfer — retarget facial expressions between face meshes of any topology"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("facexfer ") + fx::config::kVersion + "\nmemory: " + memory_setup());
  fx::cli::InfoOptions info;
  fx::cli::CleanOptions clean;
  fx::cli::LandmarksOptions landmarks;
  fx::cli::FitOptions fit;
  fx::cli::BatchOptions batch;
  fx::cli::CompareOptions compare;
  fx::cli::ReportOptions report;
  const std::vector<std::pair<CLI::App*, std::function<int()>>> commands = {
      {add_info(app, info), [&] { return fx::cli::run_info(info); }},
      {add_clean(app, clean), [&] { return fx::cli::run_clean(clean); }},
      {add_landmarks(app, landmarks), [&] { return fx::cli::run_landmarks(landmarks); }},
      {add_fit(app, fit), [&] { return fx::cli::run_fit(fit); }},
      {add_batch(app, batch), [&] { return fx::cli::run_batch(batch); }},
      {add_compare(app, compare), [&] { return fx::cli::run_compare(compare); }},
      {add_report(app, report), [&] { return fx::cli::run_report(report); }},
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? fx::cli::kOk : fx::cli::kUsage;
  }
  for (const auto& [cmd, run] : commands)
    if (*cmd) return run_mapping_errors(run);
  return fx::cli::kUsage;
}

// A target allocates and frees large arrays many times over (a dense scan's edge lists,
// hierarchies, z-buffers): kept in the heap below 32 MiB (glibc's largest mmap threshold) and not
// trimmed at each free, they are reused instead of handed back and faulted in afresh (on a
// 1M-vertex scan the cleaning took 7.4 s, 5.4 s with this; peak memory +6 %). A batch still hands
// memory back after each target (malloc_trim).
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
}

// `batch` with more than one job (-j N, -jN, --jobs N, --jobs=N), read off the raw arguments
// before they are parsed.
bool batch_with_several_jobs(int argc, char** argv) {
  bool batch = false;
  int jobs = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    batch = batch || a == "batch";
    if ((a == "-j" || a == "--jobs") && i + 1 < argc)
      jobs = std::atoi(argv[i + 1]);
    else if (a.rfind("--jobs=", 0) == 0)
      jobs = std::atoi(a.c_str() + 7);
    else if (a.rfind("-j", 0) == 0 && a.size() > 2 && a[2] != '-')
      jobs = std::atoi(a.c_str() + 2);
  }
  return batch && jobs > 1;
}

// The arrays of a dense target in transparent huge pages (glibc's `glibc.malloc.hugetlb=1`
// tunable: malloc advises MADV_HUGEPAGE on what it maps). On this kind of virtual machine a fault
// per 4 KiB page was a fifth of a 1M-vertex fit (526k faults, 2.5 s of system time building one
// hierarchy; 15k with huge pages); `fit` on a 50k head took 5.1 s instead of 5.8. Not for a
// batch of several jobs: its workers' 2 MiB page faults contend (14 heads at -j 2: 39.0 s, 35.9 s
// without). Tunables are read only at start-up, so the process restarts itself once with the
// tunable added. Set GLIBC_TUNABLES=glibc.malloc.hugetlb=0 to run without (e.g. under valgrind,
// which would not follow the restart).
void use_huge_pages(int argc, char** argv) {
#if defined(__GLIBC__) && defined(__linux__)
  if (batch_with_several_jobs(argc, argv)) return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string before = tunables ? tunables : "";
  if (before.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set: by the restart or the user
  const std::string with = before.empty() ? "glibc.malloc.hugetlb=1" : before + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", with.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only when it fails: go on as we are
  if (tunables)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argc, (void)argv;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  use_huge_pages(argc, argv);
  keep_freed_memory();
  try {
    return run(argc, argv);
  } catch (...) {  // only setting the options up can throw here (out of memory): a bug or worse
    std::fputs("facexfer: internal error while reading the command line\n", stderr);
    return fx::cli::kInternalError;
  }
}
