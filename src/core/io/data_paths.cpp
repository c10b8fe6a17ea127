#include "core/io/data_paths.h"

#include <cstdlib>
#include <system_error>
#include <vector>

namespace fx {

namespace fs = std::filesystem;

namespace {
bool has_ict(const fs::path& dir) {
  std::error_code ec;
  return fs::exists(dir / "ict-facekit" / "template" / "neutral.obj", ec);
}
}  // namespace

std::optional<fs::path> find_shared_data_dir() {
  if (const char* env = std::getenv("FACEXFER_DATA"); env && *env) {
    if (has_ict(env)) return fs::path(env);
  }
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

}  // namespace fx
