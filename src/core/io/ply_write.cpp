// The PLY writer: format_ply, write_ply.
#include "core/io/ply_io.h"

#include "core/io/file_bytes.h"
#include "core/io/text_scan.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <string>

namespace fx {

namespace {

template <class T>
void put(std::string& out, T v, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big))
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace

std::string format_ply(const Mesh& mesh, const WriteParams& params) {
  const bool ascii = params.ply_encoding == PlyEncoding::Ascii;
  const bool be = params.ply_encoding == PlyEncoding::BinaryBigEndian;
  const bool dbl = params.ply_double;
  const Polygons* P = mesh.polygons.empty() ? nullptr : &mesh.polygons;
  const int faces = P ? P->count() : mesh.triangle_count();
  int max_corners = 3;
  if (P)
    for (int p = 0; p < P->count(); ++p) max_corners = std::max(max_corners, P->size(p));
  const bool uvs = params.write_uvs && P && P->has_uvs() && mesh.UV.rows() > 0;
  const char* count_type = max_corners > 255 ? "int" : "uchar";

  std::string out;
  out.reserve(256 + mesh.vertex_count() * (dbl ? 24 : 12) + faces * (uvs ? 80 : 20));
  out += "ply\nformat ";
  out += ascii ? "ascii" : be ? "binary_big_endian" : "binary_little_endian";
  out += " 1.0\ncomment written by facexfer\nelement vertex " + std::to_string(mesh.vertex_count()) + "\n";
  for (const char* axis : {"x", "y", "z"}) out += std::string("property ") + (dbl ? "double " : "float ") + axis + "\n";
  out += "element face " + std::to_string(faces) + "\n";
  out += std::string("property list ") + count_type + " int vertex_indices\n";
  if (uvs) out += std::string("property list ") + count_type + (dbl ? " double" : " float") + " texcoord\n";
  out += "end_header\n";

  detail::TextOut text(ascii ? mesh.vertex_count() * 40 + faces * 40 : 0);
  auto real = [&](double v) {
    if (ascii)
      text << detail::num(dbl ? v : static_cast<double>(static_cast<float>(v)));
    else if (dbl)
      put<double>(out, v, be);
    else
      put<float>(out, static_cast<float>(v), be);
  };
  auto count = [&](int n) {
    if (ascii)
      text << detail::num(n);
    else if (max_corners > 255)
      put<std::int32_t>(out, n, be);
    else
      put<std::uint8_t>(out, static_cast<std::uint8_t>(n), be);
  };
  auto index = [&](int v) {
    if (ascii)
      text << detail::num(v);
    else
      put<std::int32_t>(out, v, be);
  };
  auto sep = [&](char c) {
    if (ascii) text << c;
  };
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    real(mesh.V(v, 0)), sep(' '), real(mesh.V(v, 1)), sep(' '), real(mesh.V(v, 2)), sep('\n');
  }
  for (int f = 0; f < faces; ++f) {
    const int n = P ? P->size(f) : 3;
    count(n);
    for (int c = 0; c < n; ++c) sep(' '), index(P ? P->vertices[P->offsets[f] + c] : mesh.F(f, c));
    if (uvs) {
      sep(' '), count(2 * n);
      for (int c = 0; c < n; ++c) {
        const int t = P->uvs[P->offsets[f] + c];
        sep(' '), real(t >= 0 ? mesh.UV(t, 0) : 0.0), sep(' '), real(t >= 0 ? mesh.UV(t, 1) : 0.0);
      }
    }
    sep('\n');
  }
  if (ascii) out += text.take();
  return out;
}

void write_ply(const Mesh& mesh, const std::string& path, const WriteParams& params) {
  write_file_atomic(path, format_ply(mesh, params));
}

}  // namespace fx
