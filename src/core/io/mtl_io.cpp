#include "core/io/mtl_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/text_scan.h"

#include <cmath>
#include <set>
#include <string_view>

namespace fx {

namespace {

using detail::parse_double;
using detail::skip_blanks;
using detail::skip_token;

class MtlParser {
public:
  MtlParser(const std::string& path) : path_(path) {}

  std::vector<MtlMaterial> parse(std::string_view text) {
    const char* p = text.data();
    const char* end = p + text.size();
    while (p < end) {
      const char* eol = p;
      while (eol < end && *eol != '\n') ++eol;
      ++line_;
      statement(p, eol);
      p = eol + (eol < end ? 1 : 0);
    }
    return std::move(out_);
  }

private:
  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(path_, problem, line_); }

  static std::string rest_of_line(const char* p, const char* end) {
    p = skip_blanks(p, end);
    while (end > p && detail::is_blank(end[-1])) --end;
    return std::string(p, end - p);
  }

  double number(const char*& p, const char* end, const char* what, double lo, double hi) const {
    double v = 0;
    const char* q = parse_double(p, end, v);
    if (!q) fail(std::string("expected a number for ") + what);
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(std::string(what) + " " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]");
    p = q;
    return v;
  }

  // "Kd r g b" (g and b default to r, as the format allows); "Kd spectral …" and "Kd xyz …" are not colours we read.
  Eigen::Vector3d colour(const char* p, const char* end, const char* what) const {
    const double r = number(p, end, what, 0.0, 1.0);
    Eigen::Vector3d c(r, r, r);
    if (skip_blanks(p, end) != end) {  // more than one value: all three
      c.y() = number(p, end, what, 0.0, 1.0);
      c.z() = number(p, end, what, 0.0, 1.0);
    }
    return c;
  }

  // A map statement's file name: what follows its options (Wavefront's: -o/-s/-t take up to
  // three numbers, -mm two, the others one), blanks within the name kept.
  std::string map_file(const char* p, const char* end) const {
    for (p = skip_blanks(p, end); p < end && *p == '-'; p = skip_blanks(p, end)) {
      const char* option_end = skip_token(p, end);
      const std::string_view option(p, option_end - p);
      p = option_end;
      if (option == "-o" || option == "-s" || option == "-t") {
        double ignored = 0;
        for (int k = 0; k < 3; ++k) {
          const char* q = parse_double(p, end, ignored);
          if (!q || (q < end && !detail::is_blank(*q))) break;
          p = q;
        }
      } else {
        const int arguments = option == "-mm" ? 2 : 1;
        for (int k = 0; k < arguments; ++k) p = skip_token(skip_blanks(p, end), end);
      }
    }
    std::string file = rest_of_line(p, end);
    if (file.empty()) fail("map_Kd without a file name");
    return file;
  }

  MtlMaterial& current(std::string_view kw) {
    if (out_.empty()) fail(std::string(kw) + " before any newmtl");
    return out_.back();
  }

  void statement(const char* p, const char* end) {
    p = skip_blanks(p, end);
    if (p == end || *p == '#') return;
    const char* kw_end = skip_token(p, end);
    const std::string_view kw(p, kw_end - p);
    p = kw_end;
    if (kw == "newmtl") {
      std::string name = rest_of_line(p, end);
      if (name.empty()) fail("newmtl without a name");
      if (!names_.insert(name).second) fail("material " + name + " defined twice");
      out_.push_back({.name = std::move(name)});
    } else if (kw == "Kd") {
      current(kw).diffuse = colour(p, end, "Kd");
    } else if (kw == "Ks") {
      current(kw).specular = colour(p, end, "Ks");
    } else if (kw == "Ns") {
      current(kw).shininess = number(p, end, "Ns", 0.0, 1e4);
    } else if (kw == "d") {
      const char* q = skip_blanks(p, end);
      if (std::string_view(q, skip_token(q, end) - q) == "-halo") q = skip_token(q, end);
      current(kw).opacity = number(q, end, "d", 0.0, 1.0);
    } else if (kw == "Tr") {
      current(kw).opacity = 1.0 - number(p, end, "Tr", 0.0, 1.0);
    } else if (kw == "map_Kd") {
      current(kw).diffuse_map = map_file(p, end);
    }
  }

  std::string path_;
  std::int64_t line_ = 0;
  std::vector<MtlMaterial> out_;
  std::set<std::string> names_;
};

}  // namespace

std::vector<MtlMaterial> parse_mtl(const std::string& text, const std::string& path) { return MtlParser(path).parse(text); }

std::vector<MtlMaterial> read_mtl(const std::string& path) { return parse_mtl(read_file_bytes(path), path); }

}  // namespace fx
