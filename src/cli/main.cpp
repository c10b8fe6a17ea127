// facexfer — command-line entry point: parse, run one library call, map errors to exit codes.
#include "cli/exit_codes.h"
#include "cli/mesh_summary.h"
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/data_paths.h"
#include "core/io/file_bytes.h"
#include "core/io/mesh_io.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

namespace {

using namespace fx;

std::string default_mesh_or_throw() {
  if (auto t = find_default_template()) return (*t / "neutral.obj").string();
  throw IoError("../shared/data/ict-facekit/template/neutral.obj",
                "no MESH given and the default ICT-FaceKit template was not found (set "
                "FACEXFER_DATA or pass a mesh)");
}

struct InfoOptions {
  std::string mesh;
  bool json = false;
  bool allow_non_finite = false;
};

struct CleanOptions {
  std::string mesh;
  std::string out;
  std::string report;
  bool no_weld = false;
  bool keep_pieces = false;
  bool allow_non_finite = false;
  bool quiet = false;
};

int run_info(const InfoOptions& o) {
  const std::string path = o.mesh.empty() ? default_mesh_or_throw() : o.mesh;
  const Mesh mesh = read_mesh(path, {.allow_non_finite = o.allow_non_finite});
  const CleanResult cleaned = clean_mesh(mesh, {}, path);
  std::cout << (o.json ? cli::summary_json(path, mesh, cleaned) : cli::summary_text(path, mesh, cleaned));
  return cli::kOk;
}

int run_clean(const CleanOptions& o) {
  const std::string path = o.mesh.empty() ? default_mesh_or_throw() : o.mesh;
  if (!is_mesh_path(o.out))
    throw InvalidInputError(o.out + ": output must end in .obj or .ply");
  const Mesh mesh = read_mesh(path, {.allow_non_finite = o.allow_non_finite});
  CleanParams params;
  params.weld = !o.no_weld;
  params.remove_pieces = !o.keep_pieces;
  const CleanResult cleaned = clean_mesh(mesh, params, path);
  write_mesh(cleaned.mesh, o.out);
  if (!o.report.empty()) write_file_atomic(o.report, cli::summary_json(path, mesh, cleaned));
  if (!o.quiet) std::cout << cli::summary_text(path, mesh, cleaned) << "  wrote " << o.out << "\n";
  return cli::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"facexfer — retarget facial expressions between face meshes of any topology"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "facexfer 0.1.0");

  InfoOptions info;
  auto* info_cmd = app.add_subcommand(
      "info", "Counts, bounding box, components and what cleaning would remove from MESH");
  info_cmd->add_option("MESH", info.mesh, "OBJ or PLY file (default: the ICT-FaceKit neutral)");
  info_cmd->add_flag("--json", info.json, "Print JSON instead of text");
  info_cmd->add_flag("--allow-nonfinite", info.allow_non_finite,
                     "Accept NaN/Inf coordinates (their faces are dropped) instead of rejecting");

  CleanOptions clean;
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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? fx::cli::kOk : fx::cli::kUsage;
  }

  try {
    if (*info_cmd) return run_info(info);
    if (*clean_cmd) return run_clean(clean);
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
