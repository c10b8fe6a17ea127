#include "core/errors.h"

namespace fx {

IoError::IoError(const std::string& path, const std::string& problem) : Error(path + ": " + problem), path_(path) {}

namespace {
std::string where(const std::string& path, std::optional<std::int64_t> line, std::optional<std::int64_t> byte_offset) {
  // Built with append(): GCC 12 warns falsely (-Wrestrict) on chained operator+ here.
  std::string s = path;
  if (line) s.append(":").append(std::to_string(*line));
  if (byte_offset) s.append(" (byte ").append(std::to_string(*byte_offset)).append(")");
  return s;
}
}  // namespace

ParseError::ParseError(const std::string& path, const std::string& problem, std::optional<std::int64_t> line,
                       std::optional<std::int64_t> byte_offset)
    : Error(where(path, line, byte_offset) + ": " + problem), path_(path), line_(line), byte_offset_(byte_offset) {}

}  // namespace fx
