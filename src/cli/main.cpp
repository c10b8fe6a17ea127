// facexfer — command-line entry point: parse, run one library call, map errors to exit codes.
#include "cli/exit_codes.h"
#include "cli/commands.h"
#include "core/errors.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

namespace {

// Options shared by fit, batch and compare: how the fit runs and what it writes.
void add_fit_options(CLI::App* cmd, fx::cli::FitOptions& fit) {
  cmd->add_option("--template", fit.template_dir, "Template folder (neutral.obj, expressions/; default: ICT-FaceKit)");
  cmd->add_option("--template-landmarks", fit.template_landmarks, "Template landmarks (vertex ids, JSON or .pp)");
  cmd->add_option("--projection", fit.projection, "closest (surface point) or vertex (seed paper)")->capture_default_str();
  cmd->add_option("--rbf-levels", fit.rbf_levels, "Dense RBF centres per level (0 for none; default 100,300,1000, or 100,300 with detected landmarks)")->delimiter(',');
  cmd->add_option("--icp-rounds", fit.icp_rounds, "Dense ICP rounds refining the similarity");
  cmd->add_option("--landmark-regularization", fit.landmark_regularization, "Landmark RBF regularisation (inter-ocular distances)");
  cmd->add_option("--landmark-kernel", fit.landmark_kernel, "Landmark RBF kernel: linear or gaussian");
  cmd->add_flag("--no-brows", fit.no_brows, "Leave the brow landmarks (iBUG 17-26) out of the fit");
  cmd->add_flag("--no-slide", fit.no_slide, "Skip sliding the projected skin along the target (even spacing)");
  cmd->add_flag("--no-relax", fit.no_relax, "Skip fold relaxation");
  cmd->add_flag("--no-smooth", fit.no_smooth, "Skip bilateral-normal smoothing");
  fx::cli::OutputOptions& out = fit.output;
  cmd->add_flag("--no-expressions", out.no_expressions, "Fit the neutral only (no expressions, no .glb morph targets)");
  cmd->add_flag("--ply", out.ply, "Also write neutral.ply and expressions/<name>.ply");
  cmd->add_flag("--no-glb", out.no_glb, "Do not write <target>.glb");
  cmd->add_option("--transfer", out.transfer, "Expression transfer: similarity (global) or local (per-vertex frames)")
      ->capture_default_str();
  cmd->add_option("--animation", out.animation, "Weights CSV (frame,name,weight) animated in the .glb");
  cmd->add_option("--sweep", out.sweep_frames, "Animate each expression 0->1->0 over N frames (no CSV)");
  cmd->add_option("--fps", out.fps, "Animation frames per second")->capture_default_str();
  cmd->add_flag("--frames", out.frames, "Also write frames/frame_NNNNN.obj for every animation frame");
  cmd->add_flag("--no-previews", out.no_preview, "Do not render preview.png");
  cmd->add_option("--backend", fit.backend,
                  "Automatic landmarks: dlib (68 points, default) or geometric (9 points, no learned landmark model)")
      ->capture_default_str();
  cmd->add_option("--cache-dir", fit.cache_dir,
                  "Where the template's detected landmarks are kept between runs (default: $FACEXFER_CACHE, "
                  "$XDG_CACHE_HOME/facexfer or ~/.cache/facexfer)");
  cmd->add_flag("--no-cache", fit.no_cache, "Detect the template's landmarks again and keep nothing");
  cmd->add_flag("-q,--quiet", fit.quiet, "Print nothing on success");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"facexfer — retarget facial expressions between face meshes of any topology"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "facexfer 0.1.0");

  fx::cli::InfoOptions info;
  auto* info_cmd = app.add_subcommand(
      "info", "Counts, bounding box, components and what cleaning would remove from MESH");
  info_cmd->add_option("MESH", info.mesh, "OBJ or PLY file (default: the ICT-FaceKit neutral)");
  info_cmd->add_flag("--json", info.json, "Print JSON instead of text");
  info_cmd->add_flag("--allow-nonfinite", info.allow_non_finite,
                     "Accept NaN/Inf coordinates (their faces are dropped) instead of rejecting");

  fx::cli::CleanOptions clean;
  auto* clean_cmd = app.add_subcommand(
      "clean", "Weld, drop degenerate faces and inner pieces; write the surface to fit");
  clean_cmd->add_option("MESH", clean.mesh, "OBJ or PLY file (default: the ICT-FaceKit neutral)");
  clean_cmd->add_option("-o,--out", clean.out, "Output mesh (.obj or .ply)")->required();
  clean_cmd->add_option("--report", clean.report, "Also write the cleaning report as JSON");
  clean_cmd->add_flag("--no-weld", clean.no_weld, "Do not merge coincident vertices");
  clean_cmd->add_flag("--keep-pieces", clean.keep_pieces, "Do not remove inner/dangling pieces");
  clean_cmd->add_flag("--allow-nonfinite", clean.allow_non_finite,
                      "Accept NaN/Inf coordinates (their faces are dropped)");
  clean_cmd->add_flag("-q,--quiet", clean.quiet, "Print nothing on success");

  fx::cli::LandmarksOptions lm;
  auto* lm_cmd = app.add_subcommand(
      "landmarks", "Find 3D facial landmarks automatically (render, detect, back-project, fuse)");
  lm_cmd->add_option("MESH", lm.mesh, "OBJ or PLY file (default: the ICT-FaceKit neutral)");
  lm_cmd->add_option("-o,--out", lm.out, "Landmarks JSON to write")->required();
  lm_cmd->add_option("--overlay", lm.overlay, "Also write the frontal render with the points (PNG)");
  lm_cmd->add_option("--depth-png", lm.depth_png, "Also write the frontal depth image (PNG)");
  lm_cmd->add_option("--reference", lm.reference, "Landmarks to draw in red on the overlay (JSON, .pp, vertex ids)");
  lm_cmd->add_option("--backend", lm.backend, "Landmark backend: dlib (68 points, default) or geometric (9 points, no learned landmark model)")->capture_default_str();
  lm_cmd->add_option("--shape-predictor", lm.shape_predictor, "dlib 68-point model (.dat)");
  lm_cmd->add_option("--refine", lm.refine,
                     "fit: fit the template and write its own landmarks where the fit put them (default when a "
                     "template is found; more accurate); none: the detector's points")
      ->check(CLI::IsMember({"fit", "none"}));
  lm_cmd->add_option("--template", lm.template_dir, "Template folder for --refine fit (default: ICT-FaceKit)");
  lm_cmd->add_option("--cache-dir", lm.cache_dir, "Where the template's detected landmarks are kept between runs");
  lm_cmd->add_flag("--no-cache", lm.no_cache, "Detect the template's landmarks again and keep nothing");
  lm_cmd->add_flag("--no-clean", lm.no_clean, "Render the mesh as it is (keep inner pieces)");
  lm_cmd->add_flag("-q,--quiet", lm.quiet, "Print nothing on success");

  fx::cli::FitOptions fit;
  auto* fit_cmd = app.add_subcommand("fit", "Fit the template onto one target: template topology on the target's surface");
  fit_cmd->add_option("--target", fit.target, "Target mesh (OBJ or PLY)")->required();
  fit_cmd->add_option("--out", fit.out, "Output folder (replaced if it holds an earlier output)")->required();
  fit_cmd->add_option("--target-landmarks", fit.target_landmarks, "Target landmarks (JSON or .pp); default: detect");
  add_fit_options(fit_cmd, fit);

  fx::cli::BatchOptions batch;
  auto* batch_cmd = app.add_subcommand(
      "batch", "Fit and transfer every target of a folder or CSV list; resumable, in parallel, shardable");
  batch_cmd->add_option("--targets", batch.targets, "Folder of OBJ/PLY targets, or CSV: mesh[,landmarks[,name]]")->required();
  batch_cmd->add_option("--out", batch.out, "Output folder: OUT/<name>/..., OUT/summary.json, OUT/summary.csv")->required();
  batch_cmd->add_option("-j,--jobs", batch.threads, "Targets processed in parallel")->capture_default_str();
  batch_cmd->add_option("--shard", batch.shard, "K/N: process only shard K of N (stable split by target name)");
  batch_cmd->add_flag("--no-resume", batch.no_resume, "Redo targets whose output is already complete");
  add_fit_options(batch_cmd, batch.fit);

  fx::cli::CompareOptions compare;
  auto* compare_cmd = app.add_subcommand(
      "compare", "Fit with automatic and with manual landmarks; report how far apart landmarks, neutrals and expressions are");
  compare_cmd->add_option("--target", compare.target, "Target mesh (OBJ or PLY)");
  compare_cmd->add_option("--manual", compare.manual, "Manual landmarks of the target (JSON or MeshLab .pp)");
  compare_cmd->add_option("--targets", compare.targets, "Or a CSV list: mesh,manual_landmarks[,name]");
  compare_cmd->add_option("--out", compare.out, "Output folder: auto/, manual/, compare.json (per target)")->required();
  compare_cmd->add_option("--units", compare.units, "Target units (mm, cm, m): also report millimetres");
  add_fit_options(compare_cmd, compare.fit);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? fx::cli::kOk : fx::cli::kUsage;
  }

  try {
    if (*info_cmd) return fx::cli::run_info(info);
    if (*clean_cmd) return fx::cli::run_clean(clean);
    if (*lm_cmd) return fx::cli::run_landmarks(lm);
    if (*fit_cmd) return fx::cli::run_fit(fit);
    if (*batch_cmd) return fx::cli::run_batch(batch);
    if (*compare_cmd) return fx::cli::run_compare(compare);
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
  return fx::cli::kUsage;
}
