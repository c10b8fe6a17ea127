#include "core/io/mesh_io.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/obj_io.h"
#include "core/io/ply_io.h"

#include <algorithm>
#include <filesystem>

namespace fx {

bool is_mesh_path(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".obj" || ext == ".ply" || ext == ".glb" || ext == ".gltf";
}

Mesh read_mesh(const std::string& path, const ReadParams& params) {
  const std::string bytes = read_file_bytes(path);
  const std::string ext = lower_extension(path);
  if (bytes.size() >= 4 && bytes.compare(0, 3, "ply") == 0 && (bytes[3] == '\n' || bytes[3] == '\r'))
    return parse_ply(bytes, path, params);
  if (ext == ".ply") return parse_ply(bytes, path, params);
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) return parse_gltf(bytes, path, params);
  if (ext == ".obj") return parse_obj(bytes, path, params);
  if (ext == ".glb" || ext == ".gltf") return parse_gltf(bytes, path, params);
  throw ParseError(path, "unsupported mesh format '" + ext + "' (facexfer reads .obj, .ply, .glb and .gltf)", std::nullopt);
}

void write_mesh(const Mesh& mesh, const std::string& path, const WriteParams& params) {
  const std::string ext = lower_extension(path);
  if (ext == ".obj") return write_obj(mesh, path, params);
  if (ext == ".ply") return write_ply(mesh, path, params);
  throw InvalidInputError(path + ": cannot write '" + ext + "' (facexfer writes .obj and .ply)");
}

}  // namespace fx
