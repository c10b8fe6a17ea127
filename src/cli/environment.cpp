#include "cli/environment.h"

#include "core/errors.h"

#include <cstdlib>
#include <system_error>
#include <vector>

namespace fx::cli {

namespace fs = std::filesystem;

namespace {

bool has_ict(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "ict-facekit" / "template" / "neutral.obj", ec);
}

const char* environment(const char* name) {
  const char* value = std::getenv(name);
  return value && *value ? value : nullptr;
}

}  // namespace

std::optional<fs::path> find_shared_data_dir() {
  if (const char* env = environment("FACEXFER_DATA"); env && has_ict(env)) return fs::path(env);
  std::error_code ec;
  std::vector<fs::path> bases{fs::current_path(ec)};
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) bases.push_back(exe.parent_path());
  for (fs::path base : bases) {
    for (int up = 0; up < 5 && !base.empty(); ++up) {
      const fs::path candidate = base / ".." / "shared" / "data";
      if (has_ict(candidate)) return fs::weakly_canonical(candidate, ec);
      if (!base.has_parent_path() || base.parent_path() == base) break;
      base = base.parent_path();
    }
  }
  return std::nullopt;
}

std::optional<fs::path> find_default_template() {
  if (auto d = find_shared_data_dir()) return *d / "ict-facekit" / "template";
  return std::nullopt;
}

std::string template_or_default(const std::string& dir) {
  if (!dir.empty()) return dir;
  if (auto t = find_default_template()) return t->string();
  throw IoError("../shared/data/ict-facekit/template",
                "no --template given and the default ICT-FaceKit template was not found (set FACEXFER_DATA)");
}

std::string mesh_or_default(const std::string& mesh) {
  if (!mesh.empty()) return mesh;
  if (auto t = find_default_template()) return (*t / "neutral.obj").string();
  throw IoError("../shared/data/ict-facekit/template/neutral.obj",
                "no MESH given and the default ICT-FaceKit template was not found (set FACEXFER_DATA or pass a mesh)");
}

std::string cache_dir_or_default(const std::string& dir) {
  if (!dir.empty()) return dir;
  if (const char* c = environment("FACEXFER_CACHE")) return c;
  if (const char* x = environment("XDG_CACHE_HOME")) return (fs::path(x) / "facexfer").string();
  if (const char* home = environment("HOME")) return (fs::path(home) / ".cache" / "facexfer").string();
  return {};
}

}  // namespace fx::cli
