// facexfer — Wavefront OBJ reader and writer.
#pragma once

#include "core/io/io_params.h"
#include "core/mesh.h"

#include <string>
#include <string_view>

namespace fx {

//! Reads an OBJ file: `v` (extra values such as w or vertex colours ignored), `vt`, `vn`, `f`
//! with `v`, `v/vt`, `v//vn`, `v/vt/vn` corners and negative (relative) indices, polygons of any
//! size, `o`/`g`/`usemtl` names, `mtllib`, comments, CRLF, a missing final newline. Other
//! statements (`s`, `l`, `p`, curves, ...) are ignored. Vertex order is preserved exactly.
//! Throws IoError when the file cannot be read and ParseError (file, line, problem) when its
//! content is not a valid mesh: empty, binary or non-UTF-8 bytes, missing or non-numeric
//! coordinates, NaN/Inf (unless allowed), index 0 or out of range, faces with < 3 corners.
Mesh read_obj(const std::string& path, const ReadParams& params = {});

//! Parses OBJ text already in memory; `name` is used in error messages. Throws ParseError as
//! read_obj does.
Mesh parse_obj(std::string_view text, const std::string& name, const ReadParams& params = {});

//! Serialises a mesh as OBJ text: numbers in their shortest exact form (so reading the text back
//! gives the same doubles) unless WriteParams::significant_digits > 0, polygons and groups as
//! stored, triangles (without UVs or normals) when there are no polygons. Throws nothing.
std::string format_obj(const Mesh& mesh, const WriteParams& params = {});

//! Formats many meshes of one topology (a template's expressions): everything but the vertex
//! positions (UVs, normals, groups, faces) is formatted once, so each mesh costs only its `v`
//! lines. `format(mesh.V)` equals `format_obj(mesh)`.
class ObjFormatter {
public:
  //! Formats everything of `mesh` but its positions (the mesh need not outlive the formatter).
  explicit ObjFormatter(const Mesh& mesh, const WriteParams& params = {});
  //! The OBJ text of the mesh with positions `V`. Throws InvalidInputError for another vertex count.
  std::string format(const Eigen::MatrixX3d& V) const;
  //! Writes `format(V)` to `path` atomically. Throws IoError, and InvalidInputError as format.
  void write(const Eigen::MatrixX3d& V, const std::string& path) const;

private:
  WriteParams params_;
  Eigen::Index vertex_count_ = 0;
  std::string head_, tail_;
};

//! Writes `format_obj(mesh)` to `path` atomically (temp file + rename). Throws IoError.
void write_obj(const Mesh& mesh, const std::string& path, const WriteParams& params = {});

}  // namespace fx
