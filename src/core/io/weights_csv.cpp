#include "core/io/weights_csv.h"

#include "core/errors.h"
#include "core/io/csv_rows.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace fx {

MorphAnimation read_weights_csv(const std::string& path, const std::vector<std::string>& names, double fps) {
  if (!(fps > 0)) throw InvalidInputError(path + ": frames per second must be positive");
  std::map<std::string, int> index;
  for (std::size_t k = 0; k < names.size(); ++k) index[names[k]] = static_cast<int>(k);
  std::vector<std::tuple<int, int, double>> rows;
  int last_frame = -1;
  for (const CsvRow& row : read_csv_rows(path)) {
    const std::vector<std::string>& cells = row.cells;
    const int number = row.line;
    if (cells.size() != 3)
      throw ParseError(path, "expected 'frame,name,weight', got " + std::to_string(cells.size()) + " fields", number);
    if (rows.empty() && last_frame < 0 && cells[0] == "frame") continue;  // header
    int frame = -1;
    double weight = 0;
    const auto fr = std::from_chars(cells[0].data(), cells[0].data() + cells[0].size(), frame);
    if (fr.ec != std::errc() || fr.ptr != cells[0].data() + cells[0].size() || frame < 0)
      throw ParseError(path, "frame '" + cells[0] + "' is not an integer >= 0", number);
    const auto wr = std::from_chars(cells[2].data(), cells[2].data() + cells[2].size(), weight);
    if (wr.ec != std::errc() || wr.ptr != cells[2].data() + cells[2].size() || !std::isfinite(weight))
      throw ParseError(path, "weight '" + cells[2] + "' is not a number", number);
    const auto it = index.find(cells[1]);
    if (it == index.end()) throw ParseError(path, "no expression named '" + cells[1] + "' in the template", number);
    rows.emplace_back(frame, it->second, weight);
    last_frame = std::max(last_frame, frame);
  }
  if (rows.empty()) throw ParseError(path, "no weights in the file", std::nullopt);
  MorphAnimation anim;
  anim.name = std::filesystem::path(path).stem().string();
  anim.weights = Eigen::MatrixXd::Zero(last_frame + 1, static_cast<Eigen::Index>(names.size()));
  for (int f = 0; f <= last_frame; ++f) anim.times.push_back(f / fps);
  for (const auto& [frame, k, weight] : rows) anim.weights(frame, k) = weight;
  return anim;
}

MorphAnimation expression_sweep(const std::vector<std::string>& names, int frames_per_expression, double fps) {
  if (frames_per_expression < 2) throw InvalidInputError("an expression sweep needs at least 2 frames per expression");
  if (!(fps > 0)) throw InvalidInputError("frames per second must be positive");
  MorphAnimation anim;
  anim.name = "expressions";
  const int n = static_cast<int>(names.size());
  anim.weights = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n) * frames_per_expression + 1, n);
  for (Eigen::Index f = 0; f < anim.weights.rows(); ++f) anim.times.push_back(static_cast<double>(f) / fps);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < frames_per_expression; ++i) {
      // 0 → 1 → 0: a triangle wave over the expression's frames.
      const double phase = static_cast<double>(i) / frames_per_expression;
      anim.weights(static_cast<Eigen::Index>(k) * frames_per_expression + i, k) = 1.0 - std::abs(2.0 * phase - 1.0);
    }
  return anim;
}

}  // namespace fx
