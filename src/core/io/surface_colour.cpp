#include "core/io/surface_colour.h"

#include "core/errors.h"
#include "core/io/file_bytes.h"
#include "core/io/gltf_io.h"
#include "core/io/mtl_io.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

namespace fx {

namespace {

namespace fs = std::filesystem;

// `name` as a file written in `referrer`: relative names are beside it. Some exporters write
// Windows separators or absolute paths of the machine they ran on: the file name beside the
// referrer is tried when the path as written does not exist.
std::string beside(const std::string& referrer, std::string name) {
  std::replace(name.begin(), name.end(), '\\', '/');
  const fs::path dir = fs::path(referrer).parent_path();
  const fs::path as_written = fs::path(name).is_absolute() ? fs::path(name) : dir / name;
  if (fs::exists(as_written)) return as_written.string();
  return (dir / fs::path(name).filename()).string();
}

// The image at `file` (read once per file), or -1 with a line in `problems`.
int image_of(const std::string& file, const std::string& named_in, SurfaceColour& out, std::map<std::string, int>& seen) {
  if (const auto it = seen.find(file); it != seen.end()) return it->second;
  int index = -1;
  try {
    std::string bytes = read_file_bytes(file);
    if (bytes.empty()) throw IoError(file, "the file is empty");
    index = static_cast<int>(out.images.size());
    out.images.push_back({file, std::move(bytes)});
  } catch (const IoError& e) {
    out.problems.push_back(named_in + ": texture " + e.what());
  }
  seen.emplace(file, index);
  return index;
}

// Per face group: the image its OBJ material's map_Kd names, -1 without.
std::vector<int> obj_group_images(const Mesh& mesh, const std::string& path, SurfaceColour& out) {
  std::map<std::string, std::string> map_of;  // material → image file
  for (const std::string& library : mesh.material_libraries) {
    const std::string mtl = beside(path, library);
    try {
      for (const MtlMaterial& m : read_mtl(mtl))
        if (!m.diffuse_map.empty() && !map_of.count(m.name)) map_of[m.name] = beside(mtl, m.diffuse_map);
    } catch (const Error& e) {
      out.problems.push_back(path + ": material library " + e.what());
    }
  }
  std::map<std::string, int> seen;
  std::vector<int> group_image;
  for (const FaceGroup& g : mesh.groups) {
    const auto it = map_of.find(g.material);
    group_image.push_back(it == map_of.end() ? -1 : image_of(it->second, path, out, seen));
  }
  return group_image;
}

// MeshLab's PLY texture: `comment TextureFile <name>` in the header.
std::string ply_texture_file(const std::string& bytes) {
  const std::size_t header_end = std::min(bytes.find("end_header"), bytes.size());
  const std::string header = bytes.substr(0, header_end);
  const std::string key = "comment TextureFile ";
  const std::size_t at = header.find(key);
  if (at == std::string::npos) return "";
  std::size_t end = header.find_first_of("\r\n", at);
  if (end == std::string::npos) end = header.size();
  std::string name = header.substr(at + key.size(), end - at - key.size());
  while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
  return name;
}

// Triangles and corners painted by the groups' images: triangle_image and corner_uv from the
// mesh's per-corner UVs (a triangle without UVs on every corner takes no image).
void paint_triangles(const Mesh& mesh, const std::vector<int>& group_image, SurfaceColour& out) {
  const Eigen::Index nf = mesh.F.rows();
  out.triangle_image.assign(nf, -1);
  if (out.images.empty()) return;
  const Eigen::MatrixX3i uv = triangle_uv_corners(mesh);
  out.corner_uv = Eigen::MatrixX2d::Zero(3 * nf, 2);
  bool any = false;
  for (Eigen::Index t = 0; t < nf; ++t) {
    // Face groups are per polygon when the mesh has polygons, else per triangle.
    const int face = mesh.polygons.empty() ? static_cast<int>(t) : mesh.triangle_polygon[t];
    const int group = mesh.face_group.empty() ? (group_image.size() == 1 ? 0 : -1) : mesh.face_group[face];
    const int image = group >= 0 && group < static_cast<int>(group_image.size()) ? group_image[group] : -1;
    if (image < 0 || uv.row(t).minCoeff() < 0) continue;
    out.triangle_image[t] = image, any = true;
    for (int k = 0; k < 3; ++k) out.corner_uv.row(3 * t + k) = mesh.UV.row(uv(t, k));
  }
  if (!any) {
    out.problems.push_back("no triangle with texture coordinates uses the texture");
    out.images.clear(), out.triangle_image.assign(nf, -1), out.corner_uv.resize(0, 2);
  }
}

}  // namespace

SurfaceColour read_surface_colour(const Mesh& mesh, const std::string& path) {
  SurfaceColour out;
  out.vertex_colour = mesh.C;
  const std::string ext = lower_extension(path);
  std::vector<int> group_image;
  if (ext == ".obj") {
    group_image = obj_group_images(mesh, path, out);
  } else {
    const std::string bytes = read_file_bytes(path);
    if (bytes.compare(0, 4, "glTF") == 0 || ext == ".glb" || ext == ".gltf") {
      GltfImages g = read_gltf_images(bytes, path);
      for (auto& [source, image] : g.images) out.images.push_back({source, std::move(image)});
      for (std::string& p : g.problems) out.problems.push_back(p);  // named below
      group_image = std::move(g.group_image);
    } else if (const std::string file = ply_texture_file(bytes); !file.empty()) {
      std::map<std::string, int> seen;
      group_image = {image_of(beside(path, file), path, out, seen)};
    }
  }
  paint_triangles(mesh, group_image, out);
  for (std::string& p : out.problems)
    if (p.rfind(path, 0) != 0) p.insert(0, path + ": ");
  return out;
}

SurfaceColour cleaned_surface_colour(const SurfaceColour& colour, const Mesh& input, const CleanResult& cleaned) {
  const Mesh& m = cleaned.mesh;
  SurfaceColour out;
  out.images = colour.images;
  out.problems = colour.problems;
  if (colour.vertex_colour.rows() == input.V.rows()) {
    out.vertex_colour.resize(m.V.rows(), 3);
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      out.vertex_colour.row(v) = colour.vertex_colour.row(cleaned.vertex_origin[v]);
  }
  const Eigen::Index nf = m.F.rows();
  out.triangle_image.assign(nf, -1);
  if (colour.images.empty()) return out;
  out.corner_uv = Eigen::MatrixX2d::Zero(3 * nf, 2);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const int from = cleaned.triangle_origin[t];
    if (colour.triangle_image[from] < 0) continue;
    out.triangle_image[t] = colour.triangle_image[from];
    // Welding merges vertices and orientation may swap corners: each cleaned corner takes the
    // input corner nearest to it.
    for (int k = 0; k < 3; ++k) {
      int best = 0;
      double best_distance = std::numeric_limits<double>::infinity();
      for (int j = 0; j < 3; ++j) {
        const double d = (input.V.row(input.F(from, j)) - m.V.row(m.F(t, k))).squaredNorm();
        if (d < best_distance) best_distance = d, best = j;
      }
      out.corner_uv.row(3 * t + k) = colour.corner_uv.row(3 * from + best);
    }
  }
  return out;
}

}  // namespace fx
