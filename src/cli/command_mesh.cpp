// facexfer CLI — `info` and `clean`.
#include "cli/commands.h"
#include "cli/environment.h"
#include "cli/exit_codes.h"
#include "cli/mesh_summary.h"
#include "core/clean/clean_mesh.h"
#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/mesh_io.h"

#include <iostream>

namespace fx::cli {

int run_info(const InfoOptions& o) {
  const std::string path = mesh_or_default(o.mesh);
  const Mesh mesh = read_mesh(path, {.allow_non_finite = o.allow_non_finite});
  const CleanResult cleaned = clean_mesh(mesh, {}, path);
  std::cout << (o.json ? summary_json(path, mesh, cleaned) : summary_text(path, mesh, cleaned));
  return kOk;
}

int run_clean(const CleanOptions& o) {
  const std::string path = mesh_or_default(o.mesh);
  if (!is_mesh_path(o.out)) throw InvalidInputError(o.out + ": output must end in .obj or .ply");
  const Mesh mesh = read_mesh(path, {.allow_non_finite = o.allow_non_finite});
  CleanParams params;
  params.weld = !o.no_weld;
  params.remove_pieces = !o.keep_pieces;
  const CleanResult cleaned = clean_mesh(mesh, params, path);
  write_mesh(cleaned.mesh, o.out);
  if (!o.report.empty()) write_file_atomic(o.report, summary_json(path, mesh, cleaned));
  if (!o.quiet) std::cout << summary_text(path, mesh, cleaned) << "  wrote " << o.out << "\n";
  return kOk;
}

}  // namespace fx::cli
