// facexfer — the small CSV files facexfer reads (target lists, animation weights) and writes
// (batch summaries, comparison tables).
#pragma once

#include <string>
#include <vector>

namespace fx {

struct CsvRow {
  int line = 0;                    //!< 1-based line number in the file
  std::vector<std::string> cells;  //!< comma-separated, blanks trimmed (no quoting)
};

//! Rows of a simple CSV file: `#` starts a comment, blank lines are skipped, cells are split at
//! commas and trimmed (a trailing comma gives an empty last cell). Throws IoError when the file
//! cannot be read.
std::vector<CsvRow> read_csv_rows(const std::string& path);

//! One text cell of a CSV file facexfer writes (RFC 4180): in double quotes, inner quotes
//! doubled, line breaks turned into spaces (one row stays one line).
std::string csv_quoted(const std::string& text);

}  // namespace fx
