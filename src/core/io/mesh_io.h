// facexfer — format-independent mesh reading and writing.
#pragma once

#include "core/io/io_params.h"
#include "core/mesh.h"

#include <string>

namespace fx {

//! Reads OBJ, PLY or glTF (.glb/.gltf: parse_gltf), chosen by the file's content ("ply" or
//! "glTF" magic) or else its extension.
//! Throws IoError / ParseError (see read_obj, read_ply); ParseError for an unknown format.
//! Returns the mesh with V, F and what the file carries (polygons, UVs, normals, groups).
Mesh read_mesh(const std::string& path, const ReadParams& params = {});

//! Writes OBJ or PLY by the extension of `path` (case-insensitive), atomically, with `params`.
//! Throws InvalidInputError for an unsupported extension, IoError when writing fails.
void write_mesh(const Mesh& mesh, const std::string& path, const WriteParams& params = {});

//! True when `path` has an extension read_mesh understands (.obj, .ply, .glb, .gltf; case-insensitive).
bool is_mesh_path(const std::string& path);

}  // namespace fx
