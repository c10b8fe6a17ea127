#include "core/io/obj_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/text_scan.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace fx {

namespace {

using detail::Digits;
using detail::num;
using detail::parse_double;
using detail::parse_int64;
using detail::skip_blanks;
using detail::skip_token;
using detail::TextOut;

class ObjParser {
public:
  ObjParser(std::string_view text, const std::string& name, const ReadParams& params)
      : text_(text), name_(name), params_(params) {}

  Mesh run() {
    if (text_.empty()) throw ParseError(name_, "empty file", std::nullopt);
    if (const auto bad = detail::find_invalid_text_byte(text_); bad >= 0)
      throw ParseError(
          name_, "not OBJ text: byte 0x" + hex(static_cast<unsigned char>(text_[bad])) + " is binary data or invalid UTF-8",
          detail::line_of_offset(text_, bad), bad);
    const char* p = text_.data();
    const char* end = p + text_.size();
    while (p < end) {
      ++line_;
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', end - p));
      if (!eol) eol = end;
      parse_line(p, eol);
      p = eol + 1;
    }
    return finish();
  }

private:
  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(name_, problem, line_); }

  static std::string hex(unsigned char c) {
    const char* digits = "0123456789abcdef";
    return {digits[c >> 4], digits[c & 15]};
  }

  void check_count(std::size_t n, const char* what) const {
    if (static_cast<std::int64_t>(n) > params_.max_elements)
      fail(std::string("more ") + what + " than the limit of " + std::to_string(params_.max_elements));
  }

  const char* number(const char* p, const char* end, double& out, const char* what) const {
    const char* q = parse_double(p, end, out);
    if (!q) fail(std::string("expected a number for ") + what);
    if (!std::isfinite(out) && !params_.allow_non_finite) fail(std::string("non-finite coordinate (NaN or Inf) in ") + what);
    return q;
  }

  void parse_line(const char* p, const char* end) {
    p = skip_blanks(p, end);
    if (p == end || *p == '#') return;
    const char* kw_end = skip_token(p, end);
    const std::string_view kw(p, kw_end - p);
    p = kw_end;
    if (kw == "v") {
      double x, y, z;
      p = number(p, end, x, "vertex x");
      p = number(p, end, y, "vertex y");
      p = number(p, end, z, "vertex z");
      positions_.insert(positions_.end(), {x, y, z});
      check_count(positions_.size() / 3, "vertices");
      vertex_colour(p, end);
    } else if (kw == "vt") {
      double u, v = 0.0;
      p = number(p, end, u, "texture u");
      if (const char* q = parse_double(p, end, v)) p = q;
      if (!std::isfinite(v) && !params_.allow_non_finite) fail("non-finite texture coordinate");
      uvs_.insert(uvs_.end(), {u, v});
      check_count(uvs_.size() / 2, "texture coordinates");
    } else if (kw == "vn") {
      double x, y, z;
      p = number(p, end, x, "normal x");
      p = number(p, end, y, "normal y");
      p = number(p, end, z, "normal z");
      normals_.insert(normals_.end(), {x, y, z});
      check_count(normals_.size() / 3, "normals");
    } else if (kw == "f") {
      parse_face(p, end);
    } else if (kw == "o" || kw == "g" || kw == "usemtl") {
      std::string name = rest_of_line(p, end);
      FaceGroup next = current_;
      if (kw == "o")
        next.object = std::move(name);
      else if (kw == "g")
        next.group = std::move(name);
      else
        next.material = std::move(name);
      set_group(next);
    } else if (kw == "mtllib") {
      libraries_.push_back(rest_of_line(p, end));
    }
    // Everything else (s, l, p, vp, curves, custom statements) carries nothing we keep.
  }

  // The colour some writers (MeshLab, scanners) append to a `v` line: three more numbers, RGB in
  // [0, 1] (or 0–255 from some scanners: see finish). Kept only when every vertex has one; a 4th
  // number alone is a weight (w), no colour.
  void vertex_colour(const char* p, const char* end) {
    double rgb[3];
    int n = 0;
    for (; n < 3; ++n) {
      const char* q = parse_double(skip_blanks(p, end), end, rgb[n]);
      if (!q) break;
      p = q;
    }
    const std::size_t vertex = positions_.size() / 3 - 1;
    if (n == 3 && colours_.size() == 3 * vertex) {
      colours_.insert(colours_.end(), rgb, rgb + 3);
    } else {
      colours_.clear();
      colours_.shrink_to_fit();
      uncoloured_ = true;
    }
  }

  static std::string rest_of_line(const char* p, const char* end) {
    p = skip_blanks(p, end);
    while (end > p && detail::is_blank(end[-1])) --end;
    return std::string(p, end - p);
  }

  void set_group(const FaceGroup& g) {
    named_ = true;
    if (g == current_) return;
    current_ = g;
    std::string key = g.object + '\n' + g.group + '\n' + g.material;
    auto [it, inserted] = group_ids_.try_emplace(std::move(key), static_cast<int>(groups_.size()));
    if (inserted) groups_.push_back(g);
    current_id_ = it->second;
  }

  int resolve(std::int64_t index, std::size_t count, const char* what) const {
    if (index == 0) fail(std::string(what) + " index 0 (OBJ indices start at 1)");
    const std::int64_t n = static_cast<std::int64_t>(count);
    const std::int64_t i = index > 0 ? index - 1 : n + index;
    if (i < 0 || i >= n)
      fail(std::string(what) + " index " + std::to_string(index) + " out of range (" + std::to_string(n) +
           " defined so far)");
    return static_cast<int>(i);
  }

  void parse_face(const char* p, const char* end) {
    const std::size_t first = corner_v_.size();
    const std::size_t nv = positions_.size() / 3, nt = uvs_.size() / 2, nn = normals_.size() / 3;
    for (;;) {
      p = skip_blanks(p, end);
      if (p == end || *p == '#') break;
      std::int64_t idx;
      const char* q = parse_int64(p, end, idx);
      if (!q) fail("expected a vertex index in face, found '" + std::string(p, skip_token(p, end)) + "'");
      p = q;
      corner_v_.push_back(resolve(idx, nv, "vertex"));
      int t = -1, n = -1;
      if (p < end && *p == '/') {
        ++p;
        if (p < end && *p != '/') {
          q = parse_int64(p, end, idx);
          if (!q) fail("expected a texture index after '/' in face");
          p = q;
          t = resolve(idx, nt, "texture coordinate");
        }
        if (p < end && *p == '/') {
          ++p;
          q = parse_int64(p, end, idx);
          if (!q) fail("expected a normal index after '//' in face");
          p = q;
          n = resolve(idx, nn, "normal");
        }
      }
      if (p < end && !detail::is_blank(*p) && *p != '#') fail(std::string("unexpected character '") + *p + "' in face");
      corner_t_.push_back(t);
      corner_n_.push_back(n);
      any_uv_ = any_uv_ || t >= 0;
      any_normal_ = any_normal_ || n >= 0;
    }
    const std::size_t corners = corner_v_.size() - first;
    if (corners < 3) fail("face with " + std::to_string(corners) + " vertices (needs at least 3)");
    check_count(corner_v_.size(), "face corners");
    offsets_.push_back(static_cast<int>(corner_v_.size()));
    face_group_.push_back(current_id_);
  }

  Mesh finish() {
    Mesh m;
    if (positions_.empty()) throw ParseError(name_, "no vertices ('v' lines) in the file", std::nullopt);
    m.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
        positions_.data(), static_cast<Eigen::Index>(positions_.size() / 3), 3);
    if (!uvs_.empty())
      m.UV = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
          uvs_.data(), static_cast<Eigen::Index>(uvs_.size() / 2), 2);
    if (!normals_.empty())
      m.N = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
          normals_.data(), static_cast<Eigen::Index>(normals_.size() / 3), 3);
    if (!uncoloured_ && colours_.size() == positions_.size()) {
      m.C = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(
          colours_.data(), static_cast<Eigen::Index>(colours_.size() / 3), 3);
      // Colours are not worth refusing a mesh for: 0–255 values are scaled, others dropped.
      const double top = m.C.maxCoeff(), bottom = m.C.minCoeff();
      if (!(bottom >= 0.0 && top <= 255.0))
        m.C.resize(0, 3);
      else if (top > 1.0)
        m.C /= 255.0;
    }
    m.polygons.offsets = std::move(offsets_);
    m.polygons.vertices = std::move(corner_v_);
    if (any_uv_) m.polygons.uvs = std::move(corner_t_);
    if (any_normal_) m.polygons.normals = std::move(corner_n_);
    if (named_) {
      // Keep only the groups faces use, numbered by first use.
      std::vector<int> renumber(groups_.size(), -1);
      for (int& g : face_group_) {
        if (renumber[g] < 0) {
          renumber[g] = static_cast<int>(m.groups.size());
          m.groups.push_back(groups_[g]);
        }
        g = renumber[g];
      }
      m.face_group = std::move(face_group_);
    }
    m.material_libraries = std::move(libraries_);
    triangulate_polygons(m);
    return m;
  }

  std::string_view text_;
  const std::string& name_;
  const ReadParams& params_;
  std::int64_t line_ = 0;
  std::vector<double> positions_, uvs_, normals_, colours_;
  bool uncoloured_ = false;  // a vertex without a colour: the file has none
  std::vector<int> offsets_{0}, corner_v_, corner_t_, corner_n_, face_group_;
  bool any_uv_ = false, any_normal_ = false, named_ = false;
  FaceGroup current_;
  int current_id_ = 0;
  std::vector<FaceGroup> groups_{FaceGroup{}};
  std::unordered_map<std::string, int> group_ids_{{"\n\n", 0}};
  std::vector<std::string> libraries_;
};

}  // namespace

Mesh parse_obj(std::string_view text, const std::string& name, const ReadParams& params) {
  return ObjParser(text, name, params).run();
}

Mesh read_obj(const std::string& path, const ReadParams& params) {
  const std::string bytes = read_file_bytes(path);
  return parse_obj(bytes, path, params);
}

namespace {

// Appends `M`'s rows as "tag x y z" lines.
template <class M>
void append_rows(detail::TextOut& out, std::string_view tag, const M& m, const WriteParams& params) {
  // n significant digits of the largest magnitude, as a fixed number of decimal places for every
  // value: the same absolute precision throughout, written from integers (several times faster
  // than formatting each value's own digits).
  if (params.significant_digits > 0 && m.size() > 0 && m.allFinite()) {
    const double largest = m.cwiseAbs().maxCoeff();
    const int places = largest > 0 ? params.significant_digits - 1 - static_cast<int>(std::floor(std::log10(largest))) : 0;
    if (places >= 0 && places <= 15 && largest * std::pow(10.0, places) < 1e15) {
      const double unit = std::pow(10.0, places);
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        out << tag;
        for (Eigen::Index k = 0; k < m.cols(); ++k)
          out << ' ' << detail::FixedPoint{std::llround(static_cast<double>(m(r, k)) * unit), places};
        out << '\n';
      }
      return;
    }
  }
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out << tag;
    for (Eigen::Index k = 0; k < m.cols(); ++k) {
      out << ' ';
      if (params.significant_digits > 0)
        out << Digits{static_cast<double>(m(r, k)), params.significant_digits};
      else
        out << num(m(r, k));
    }
    out << '\n';
  }
}

}  // namespace

ObjFormatter::ObjFormatter(const Mesh& mesh, const WriteParams& params)
    : params_(params), vertex_count_(mesh.vertex_count()) {
  const Polygons& P = mesh.polygons;
  TextOut head(64);
  head << "# written by facexfer\n";
  for (const auto& lib : mesh.material_libraries) head << "mtllib " << lib << '\n';
  head_ = head.take();

  TextOut out(mesh.UV.rows() * 24 + P.vertices.size() * 14 + mesh.F.rows() * 24 + 64);
  const bool uvs = params.write_uvs && P.has_uvs() && mesh.UV.rows() > 0;
  const bool normals = params.write_normals && P.has_normals() && mesh.N.rows() > 0;
  if (uvs) append_rows(out, "vt", mesh.UV, params);
  if (normals) append_rows(out, "vn", mesh.N, params);

  FaceGroup current;
  auto switch_group = [&](int face) {
    if (mesh.face_group.empty()) return;
    const FaceGroup& g = mesh.groups[mesh.face_group[face]];
    if (g.object != current.object) out << "o " << g.object << '\n';
    if (g.group != current.group) out << "g " << g.group << '\n';
    if (g.material != current.material) out << "usemtl " << g.material << '\n';
    current = g;
  };
  if (P.empty()) {
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      switch_group(t);
      out << 'f' << ' ' << num(mesh.F(t, 0) + 1) << ' ' << num(mesh.F(t, 1) + 1) << ' ' << num(mesh.F(t, 2) + 1) << '\n';
    }
  } else {
    for (int p = 0; p < P.count(); ++p) {
      switch_group(p);
      out << 'f';
      for (int c = P.offsets[p]; c < P.offsets[p + 1]; ++c) {
        out << ' ' << num(P.vertices[c] + 1);
        const int t = uvs ? P.uvs[c] : -1;
        const int n = normals ? P.normals[c] : -1;
        if (t >= 0 || n >= 0) {
          out << '/';
          if (t >= 0) out << num(t + 1);
          if (n >= 0) out << '/' << num(n + 1);
        }
      }
      out << '\n';
    }
  }
  tail_ = out.take();
}

std::string ObjFormatter::format(const Eigen::MatrixX3d& V) const {
  if (V.rows() != vertex_count_)
    throw InvalidInputError("OBJ: " + std::to_string(V.rows()) + " positions for a mesh of " +
                            std::to_string(vertex_count_) + " vertices");
  TextOut out(head_.size() + static_cast<std::size_t>(V.rows()) * 36 + tail_.size());
  out << std::string_view(head_);
  append_rows(out, "v", V, params_);
  out << std::string_view(tail_);
  return out.take();
}

void ObjFormatter::write(const Eigen::MatrixX3d& V, const std::string& path) const { write_file_atomic(path, format(V)); }

std::string format_obj(const Mesh& mesh, const WriteParams& params) { return ObjFormatter(mesh, params).format(mesh.V); }

void write_obj(const Mesh& mesh, const std::string& path, const WriteParams& params) {
  write_file_atomic(path, format_obj(mesh, params));
}

}  // namespace fx
