#include "core/io/landmark_csv.h"

#include "core/errors.h"
#include "core/io/csv_rows.h"

#include <charconv>
#include <cmath>

namespace fx {

namespace {

bool number(const std::string& cell, double& out) {
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

}  // namespace

LandmarkSet read_landmarks_csv(const std::string& path) {
  LandmarkSet set;
  bool first = true;
  for (const CsvRow& row : read_csv_rows(path)) {
    const bool header = first && row.cells.size() == 4 && row.cells[0] == "name" && row.cells[1] == "x";
    first = false;
    if (header) continue;
    if (row.cells.size() != 4) throw ParseError(path, "expected name,x,y,z", row.line);
    Eigen::Vector3d xyz;
    for (std::size_t a = 0; a < 3; ++a)
      if (!number(row.cells[a + 1], xyz[static_cast<Eigen::Index>(a)]))
        throw ParseError(path, "'" + row.cells[a + 1] + "' is not a finite number", row.line);
    if (row.cells[0].empty()) throw ParseError(path, "a landmark without a name", row.line);
    set.points.push_back({row.cells[0], xyz, -1, Eigen::Vector3d::Zero(), -1});
  }
  if (set.points.empty()) throw ParseError(path, "no landmark", std::nullopt);
  return set;
}

}  // namespace fx
