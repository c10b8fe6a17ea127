#include "core/io/ply_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/ply_header.h"
#include "core/io/text_scan.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace fx {

namespace {

using ply::Element;
using ply::Format;
using ply::Header;
using ply::is_integer;
using ply::parse_header;
using ply::Property;
using ply::Type;
using ply::type_size;

// Body readers share one interface so the element loop is written once.
class BinaryBody {
public:
  BinaryBody(std::string_view data, std::size_t offset, bool big_endian, const std::string& name)
      : data_(data), pos_(offset), swap_(big_endian != (std::endian::native == std::endian::big)), name_(name) {}

  double real(Type t) { return read_as<double>(t); }
  std::int64_t integer(Type t) {
    if (!is_integer(t)) return static_cast<std::int64_t>(read_as<double>(t));
    return read_as<std::int64_t>(t);
  }
  void skip(Type t, std::int64_t n) {
    const std::int64_t bytes = n * type_size(t);
    need(bytes);
    pos_ += static_cast<std::size_t>(bytes);
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw ParseError(name_, problem, std::nullopt, static_cast<std::int64_t>(pos_));
  }
  std::int64_t remaining() const { return static_cast<std::int64_t>(data_.size() - pos_); }
  void finish() {
    for (std::size_t i = pos_; i < data_.size(); ++i)
      if (!detail::is_blank(data_[i]) && data_[i] != '\n' && data_[i] != '\0')
        fail("data left over after the last element (" + std::to_string(data_.size() - pos_) +
             " bytes): the header's counts do not match the body");
  }

private:
  void need(std::int64_t n) const {
    if (n > remaining()) fail("truncated: data ends inside an element");
  }
  template <class Out>
  Out read_as(Type t) {
    const int n = type_size(t);
    need(n);
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_)
      for (int i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::Int8: {
        std::int8_t v;
        std::memcpy(&v, b, 1);
        return static_cast<Out>(v);
      }
      case Type::UInt8: return static_cast<Out>(b[0]);
      case Type::Int16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return static_cast<Out>(v);
      }
      case Type::UInt16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return static_cast<Out>(v);
      }
      case Type::Int32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return static_cast<Out>(v);
      }
      case Type::UInt32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return static_cast<Out>(v);
      }
      case Type::Float32: {
        float v;
        std::memcpy(&v, b, 4);
        return static_cast<Out>(v);
      }
      case Type::Float64: {
        double v;
        std::memcpy(&v, b, 8);
        return static_cast<Out>(v);
      }
    }
    return Out{};
  }

  std::string_view data_;
  std::size_t pos_;
  bool swap_;
  const std::string& name_;
};

class AsciiBody {
public:
  AsciiBody(std::string_view data, std::size_t offset, std::int64_t first_line, const std::string& name)
      : p_(data.data() + offset), end_(data.data() + data.size()), line_(first_line), name_(name) {
    if (detail::find_invalid_text_byte(data.substr(offset)) >= 0)
      throw ParseError(name, "ascii PLY body contains binary or non-UTF-8 bytes", std::nullopt);
  }

  double real(Type t) {
    next();
    double v;
    const char* q = detail::parse_double(p_, end_, v);
    if (!q || (q < end_ && !space(*q))) fail("expected a number");
    p_ = q;
    return v;
  }
  std::int64_t integer(Type t) {
    if (!is_integer(t)) return static_cast<std::int64_t>(real(t));
    next();
    std::int64_t v;
    const char* q = detail::parse_int64(p_, end_, v);
    if (!q || (q < end_ && !space(*q))) fail("expected an integer");
    p_ = q;
    return v;
  }
  void skip(Type t, std::int64_t n) {
    for (std::int64_t i = 0; i < n; ++i) real(t);
  }
  [[noreturn]] void fail(const std::string& problem) const { throw ParseError(name_, problem, line_); }
  std::int64_t remaining() const { return end_ - p_; }
  void finish() {
    skip_space();
    if (p_ < end_) fail("data left over after the last element: the header's counts do not match the body");
  }

private:
  static bool space(char c) { return detail::is_blank(c) || c == '\n'; }
  void skip_space() {
    while (p_ < end_ && space(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  void next() {
    skip_space();
    if (p_ == end_) fail("truncated: file ends inside an element");
  }
  const char* p_;
  const char* end_;
  std::int64_t line_;
  const std::string& name_;
};

struct VertexSlots {
  int x = -1, y = -1, z = -1, u = -1, v = -1;
  std::array<int, 3> rgb{-1, -1, -1};
};

// The largest value of an integer colour channel (255 for uchar), 1 for real-valued channels.
double channel_scale(Type t) {
  switch (t) {
    case Type::UInt8: return 255.0;
    case Type::UInt16: return 65535.0;
    case Type::Float32:
    case Type::Float64: return 1.0;
    default: return 0.0;  // signed or 32-bit integers: no colour anyone writes
  }
}

VertexSlots vertex_slots(const Element& e) {
  VertexSlots s;
  for (int i = 0; i < static_cast<int>(e.properties.size()); ++i) {
    const auto& n = e.properties[i].name;
    if (e.properties[i].is_list) continue;
    if (n == "x")
      s.x = i;
    else if (n == "y")
      s.y = i;
    else if (n == "z")
      s.z = i;
    else if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s")
      s.u = i;
    else if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t")
      s.v = i;
    else if (n == "red" || n == "r" || n == "diffuse_red")
      s.rgb[0] = i;
    else if (n == "green" || n == "g" || n == "diffuse_green")
      s.rgb[1] = i;
    else if (n == "blue" || n == "b" || n == "diffuse_blue")
      s.rgb[2] = i;
  }
  for (int c : s.rgb)
    if (c < 0 || channel_scale(e.properties[c].type) == 0) s.rgb = {-1, -1, -1};
  return s;
}

// What the elements of a body hold, gathered before the mesh is built.
struct BodyData {
  std::vector<double> positions, vertex_uv, corner_uv, colours;
  Polygons polygons;
  bool have_vertices = false;
};

// A list property not wanted: its count, then its items skipped.
template <class Body>
void skip_list(Body& body, const Property& p) {
  const std::int64_t n = body.integer(p.count_type);
  if (n < 0 || n > body.remaining()) body.fail("invalid list length");
  body.skip(p.type, n);
}

template <class Body>
void skip_element(Body& body, const Element& e) {
  for (std::int64_t i = 0; i < e.count; ++i)
    for (const Property& p : e.properties) {
      if (p.is_list)
        skip_list(body, p);
      else
        body.real(p.type);
    }
}

template <class Body>
void read_vertices(Body& body, const Element& e, const ReadParams& params, BodyData& d) {
  if (d.have_vertices) body.fail("more than one vertex element");
  d.have_vertices = true;
  const VertexSlots s = vertex_slots(e);
  if (s.x < 0 || s.y < 0 || s.z < 0) body.fail("vertex element lacks x, y or z");
  const bool uv = s.u >= 0 && s.v >= 0, rgb = s.rgb[0] >= 0;
  d.positions.resize(static_cast<std::size_t>(e.count) * 3);
  if (uv) d.vertex_uv.resize(static_cast<std::size_t>(e.count) * 2);
  if (rgb) d.colours.resize(static_cast<std::size_t>(e.count) * 3);
  for (std::int64_t i = 0; i < e.count; ++i)
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const Property& p = e.properties[k];
      if (p.is_list) {
        skip_list(body, p);
        continue;
      }
      const double value = body.real(p.type);
      if (k == s.x || k == s.y || k == s.z) {
        if (!std::isfinite(value) && !params.allow_non_finite)
          body.fail("non-finite coordinate (NaN or Inf) in vertex " + std::to_string(i));
        d.positions[i * 3 + (k == s.x ? 0 : k == s.y ? 1 : 2)] = value;
      } else if (uv && (k == s.u || k == s.v)) {
        d.vertex_uv[i * 2 + (k == s.u ? 0 : 1)] = value;
      } else if (rgb && (k == s.rgb[0] || k == s.rgb[1] || k == s.rgb[2])) {
        d.colours[i * 3 + (k == s.rgb[0] ? 0 : k == s.rgb[1] ? 1 : 2)] = value / channel_scale(p.type);
      }
    }
}

// One face's vertex index list; returns its corner count.
template <class Body>
std::int64_t read_face_corners(Body& body, const Property& p, std::int64_t n, std::int64_t f, std::int64_t max_corners,
                               Polygons& P) {
  if (n < 3) body.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices (needs at least 3)");
  for (std::int64_t c = 0; c < n; ++c) {
    const std::int64_t v = body.integer(p.type);
    if (v < 0 || v > std::numeric_limits<int>::max())
      body.fail("face " + std::to_string(f) + " has vertex index " + std::to_string(v));
    P.vertices.push_back(static_cast<int>(v));
  }
  if (static_cast<std::int64_t>(P.vertices.size()) > max_corners) body.fail("more face corners than the limit");
  return n;
}

template <class Body>
void read_faces(Body& body, const Element& e, const ReadParams& params, BodyData& d) {
  int indices = -1, texcoord = -1;
  for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
    const Property& p = e.properties[k];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) indices = k;
    if (p.is_list && p.name == "texcoord") texcoord = k;
  }
  if (indices < 0 && e.count > 0) body.fail("face element has no vertex_indices list");
  const std::int64_t max_corners = params.max_elements;
  Polygons& P = d.polygons;
  if (texcoord >= 0) P.uvs.reserve(std::min<std::int64_t>(e.count * 3, max_corners));
  P.vertices.reserve(std::min<std::int64_t>(e.count * 3, max_corners));
  P.offsets.reserve(e.count + 1);
  for (std::int64_t f = 0; f < e.count; ++f) {
    std::int64_t corners = -1, uv_values = -1;
    std::size_t uv_base = 0;
    for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
      const Property& p = e.properties[k];
      if (!p.is_list) {
        body.real(p.type);
        continue;
      }
      const std::int64_t n = body.integer(p.count_type);
      if (n < 0 || n > body.remaining()) body.fail("invalid list length " + std::to_string(n));
      if (k == indices) {
        corners = read_face_corners(body, p, n, f, max_corners, P);
      } else if (k == texcoord) {
        uv_values = n;
        uv_base = d.corner_uv.size() / 2;
        for (std::int64_t c = 0; c < n; ++c) d.corner_uv.push_back(body.real(p.type));
      } else {
        body.skip(p.type, n);
      }
    }
    if (texcoord >= 0) {
      if (uv_values != 2 * corners)
        body.fail("face " + std::to_string(f) + " texcoord list has " + std::to_string(uv_values) + " values for " +
                  std::to_string(corners) + " corners");
      for (std::int64_t c = 0; c < corners; ++c) P.uvs.push_back(static_cast<int>(uv_base + c));
    }
    P.offsets.push_back(static_cast<int>(P.vertices.size()));
  }
}

// The mesh from what was read: positions, faces checked against the vertex count, UVs per
// corner (texcoord lists) or per vertex.
Mesh assemble_mesh(BodyData& d, const std::string& name) {
  if (!d.have_vertices || d.positions.empty())
    throw ParseError(name, "no vertices (vertex element missing or empty)", std::nullopt);
  Mesh m;
  m.polygons = std::move(d.polygons);
  const Eigen::Index nv = static_cast<Eigen::Index>(d.positions.size() / 3);
  m.V = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(d.positions.data(), nv, 3);
  for (std::size_t c = 0; c < m.polygons.vertices.size(); ++c)
    if (m.polygons.vertices[c] >= nv) {
      std::size_t f = 0;
      while (static_cast<std::size_t>(m.polygons.offsets[f + 1]) <= c) ++f;
      throw ParseError(name,
                       "face " + std::to_string(f) + " uses vertex " + std::to_string(m.polygons.vertices[c]) +
                           " but there are only " + std::to_string(nv) + " vertices",
                       std::nullopt);
    }
  if (!d.corner_uv.empty()) {
    m.UV = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(
        d.corner_uv.data(), static_cast<Eigen::Index>(d.corner_uv.size() / 2), 2);
  } else if (!d.vertex_uv.empty()) {
    m.UV = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(d.vertex_uv.data(), nv, 2);
    m.polygons.uvs = m.polygons.vertices;
  }
  if (!d.colours.empty()) {
    m.C = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(d.colours.data(), nv, 3);
    // Real-valued colours outside [0, 1] (or NaN) are not worth refusing a mesh for: dropped.
    if (!(m.C.minCoeff() >= 0.0 && m.C.maxCoeff() <= 1.0)) m.C.resize(0, 3);
  }
  triangulate_polygons(m);
  return m;
}

template <class Body>
Mesh read_body(Body& body, const Header& h, const std::string& name, const ReadParams& params) {
  BodyData d;
  for (const Element& e : h.elements) {
    if (e.name == "vertex")
      read_vertices(body, e, params, d);
    else if (e.name == "face")
      read_faces(body, e, params, d);
    else
      skip_element(body, e);
  }
  body.finish();
  return assemble_mesh(d, name);
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& name, const ReadParams& params) {
  const Header h = parse_header(bytes, name, params);
  // Refuse counts the body cannot hold before allocating anything for them.
  const std::int64_t body_bytes = static_cast<std::int64_t>(bytes.size() - h.body_offset);
  long double needed = 0;
  for (const Element& e : h.elements) {
    std::int64_t per = 0;
    for (const Property& p : e.properties)
      per += h.format == Format::Ascii ? 2 : type_size(p.is_list ? p.count_type : p.type);
    needed += static_cast<long double>(per) * e.count;
    if (needed > static_cast<long double>(body_bytes) + 1)
      throw ParseError(name,
                       "header claims " + std::to_string(e.count) + " " + e.name + " elements but the file holds only " +
                           std::to_string(body_bytes) + " bytes of data (truncated or lying header)",
                       std::nullopt, static_cast<std::int64_t>(h.body_offset));
  }
  if (h.format == Format::Ascii) {
    const std::int64_t header_lines = detail::line_of_offset(bytes, h.body_offset);
    AsciiBody body(bytes, h.body_offset, header_lines, name);
    return read_body(body, h, name, params);
  }
  BinaryBody body(bytes, h.body_offset, h.format == Format::BinaryBE, name);
  return read_body(body, h, name, params);
}

Mesh read_ply(const std::string& path, const ReadParams& params) {
  const std::string bytes = read_file_bytes(path);
  return parse_ply(bytes, path, params);
}

}  // namespace fx
