#include "core/io/csv_rows.h"

#include "core/io/file_bytes.h"

#include <sstream>

namespace fx {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
}  // namespace

std::vector<CsvRow> read_csv_rows(const std::string& path) {
  std::istringstream in(read_file_bytes(path));
  std::vector<CsvRow> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    if (trim(line).empty()) continue;
    CsvRow row{number, {}};
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.cells.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') row.cells.emplace_back();  // a trailing empty cell
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string csv_quoted(const std::string& text) {
  std::string q = "\"";
  for (char c : text) {
    if (c == '"')
      q += "\"\"";
    else
      q += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return q + "\"";
}

}  // namespace fx
