#include "core/io/ply_header.h"

#include "core/errors.h"
#include "core/io/text_scan.h"

#include <algorithm>
#include <charconv>
#include <limits>

namespace fx::ply {

int type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8: return 1;
    case Type::Int16:
    case Type::UInt16: return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

namespace {

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},       {"uchar", Type::UInt8},    {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},     {"ushort", Type::UInt16},  {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},     {"uint", Type::UInt32},    {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
  for (const auto& [name, type] : names)
    if (s == name) {
      t = type;
      return true;
    }
  return false;
}

}  // namespace

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> w;
  const char* p = line.data();
  const char* end = p + line.size();
  for (;;) {
    p = detail::skip_blanks(p, end);
    if (p == end) break;
    const char* q = detail::skip_token(p, end);
    w.emplace_back(p, q - p);
    p = q;
  }
  return w;
}

Header parse_header(std::string_view data, const std::string& name, const ReadParams& params) {
  if (data.empty()) throw ParseError(name, "empty file", std::nullopt);
  Header h;
  std::size_t pos = 0;
  std::int64_t line = 0;
  bool have_format = false;
  auto fail = [&](const std::string& problem) -> void { throw ParseError(name, problem, line); };
  for (;;) {
    ++line;
    if (pos >= data.size()) fail("header has no end_header line");
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    std::string_view l = data.substr(pos, eol - pos);
    pos = eol + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (line == 1) {
      if (l != "ply") fail("not a PLY file (first line must be 'ply')");
      continue;
    }
    if (detail::find_invalid_text_byte(l) >= 0) fail("header contains binary or non-UTF-8 bytes");
    const auto w = split_words(l);
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (!have_format) fail("header has no format line");
      h.body_offset = std::min(pos, data.size());
      return h;
    }
    if (w[0] == "format") {
      if (w.size() < 2) fail("format line without a format");
      if (w[1] == "ascii")
        h.format = Format::Ascii;
      else if (w[1] == "binary_little_endian")
        h.format = Format::BinaryLE;
      else if (w[1] == "binary_big_endian")
        h.format = Format::BinaryBE;
      else
        fail("unknown PLY format '" + std::string(w[1]) + "'");
      if (w.size() >= 3 && w[2] != "1.0") fail("unsupported PLY version '" + std::string(w[2]) + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) fail("element line must be 'element NAME COUNT'");
      Element e;
      e.name = std::string(w[1]);
      std::int64_t count = -1;
      const auto* end = w[2].data() + w[2].size();
      auto r = std::from_chars(w[2].data(), end, count);
      if (r.ec != std::errc() || r.ptr != end || count < 0) fail("invalid element count '" + std::string(w[2]) + "'");
      if (count > params.max_elements)
        fail("element " + e.name + " claims " + std::string(w[2]) + " entries, above the limit of " +
             std::to_string(params.max_elements));
      e.count = count;
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) fail("property before any element");
      Property p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) fail("list property must be 'property list COUNT_TYPE ITEM_TYPE NAME'");
        if (!parse_type(w[2], p.count_type) || !is_integer(p.count_type))
          fail("invalid list count type '" + std::string(w[2]) + "'");
        if (!parse_type(w[3], p.type)) fail("unknown property type '" + std::string(w[3]) + "'");
        p.is_list = true;
        p.name = std::string(w[4]);
      } else {
        if (w.size() != 3) fail("property line must be 'property TYPE NAME'");
        if (!parse_type(w[1], p.type)) fail("unknown property type '" + std::string(w[1]) + "'");
        p.name = std::string(w[2]);
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail("unknown header line '" + std::string(w[0]) + "'");
    }
  }
}

}  // namespace fx::ply
