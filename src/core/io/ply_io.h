// facexfer — Stanford PLY reader and writer.
#pragma once

#include "core/io/io_params.h"
#include "core/mesh.h"

#include <string>
#include <string_view>

namespace fx {

//! Reads a PLY file: ascii, binary_little_endian or binary_big_endian; vertex x/y/z of any
//! numeric type; faces from a `vertex_indices` (or `vertex_index`) list with any integer count
//! and index types; per-vertex u/v (or s/t, texture_u/texture_v) and per-face `texcoord` lists as
//! UVs. Other elements and properties are skipped. Vertex order is preserved exactly.
//! Throws IoError when unreadable and ParseError (file, line or byte offset, problem) when the
//! header or body is invalid: unknown format or type, counts the data cannot hold (checked before
//! anything is allocated), truncated data, data left over after the last element, faces with < 3
//! vertices, indices out of range, NaN/Inf coordinates (unless allowed).
Mesh read_ply(const std::string& path, const ReadParams& params = {});

//! Parses PLY bytes already in memory; `name` is used in error messages. Throws ParseError as
//! read_ply does.
Mesh parse_ply(std::string_view bytes, const std::string& name, const ReadParams& params = {});

//! Serialises as PLY (encoding and precision from params). Polygons are written as polygons;
//! corner UVs as a per-face `texcoord` list (only with polygons); no normals. Throws nothing.
std::string format_ply(const Mesh& mesh, const WriteParams& params = {});

//! Writes `format_ply(mesh)` to `path` atomically. Throws IoError.
void write_ply(const Mesh& mesh, const std::string& path, const WriteParams& params = {});

}  // namespace fx
