#include "core/io/gltf_io.h"
// The glTF readers: read_glb (our own .glb back), parse_gltf and read_gltf_images (any scene).

#include "core/errors.h"
#include "core/geometry/measures.h"
#include "core/io/file_bytes.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

namespace fx {

namespace {

// `count` elements of `components` values read from a buffer view, as doubles.
std::vector<double> view_values(const tinygltf::Model& m, int view_index, std::size_t offset, int component_type,
                                int components, std::size_t count, const std::string& path) {
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(component_type));
  if (size <= 0 || view_index < 0 || view_index >= static_cast<int>(m.bufferViews.size()))
    throw ParseError(path, "malformed accessor data (buffer view " + std::to_string(view_index) + ")", std::nullopt);
  const tinygltf::BufferView& view = m.bufferViews[view_index];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(m.buffers.size()))
    throw ParseError(path, "buffer view " + std::to_string(view_index) + " names no buffer", std::nullopt);
  const std::vector<unsigned char>& data = m.buffers[view.buffer].data;
  const std::size_t stride = view.byteStride ? view.byteStride : static_cast<std::size_t>(components) * size;
  const std::size_t begin = view.byteOffset + offset;
  if (count > 0 && begin + (count - 1) * stride + static_cast<std::size_t>(components) * size > data.size())
    throw ParseError(path, "accessor data runs past its buffer (view " + std::to_string(view_index) + ")", std::nullopt);
  std::vector<double> out(count * components);
  for (std::size_t i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = data.data() + begin + i * stride + static_cast<std::size_t>(c) * size;
      double v = 0;
      switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          v = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          std::uint32_t u;
          std::memcpy(&u, p, 4);
          v = u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          std::uint16_t u;
          std::memcpy(&u, p, 2);
          v = u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *p; break;
        default: throw ParseError(path, "unsupported component type " + std::to_string(component_type), std::nullopt);
      }
      out[i * components + c] = v;
    }
  return out;
}

// Accessor data as doubles, row-major (count × components), sparse substitution applied.
std::vector<double> accessor_values(const tinygltf::Model& m, int index, const std::string& path) {
  if (index < 0 || index >= static_cast<int>(m.accessors.size()))
    throw ParseError(path, "accessor out of range", std::nullopt);
  const tinygltf::Accessor& a = m.accessors[index];
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (components <= 0) throw ParseError(path, "malformed accessor " + std::to_string(index), std::nullopt);
  std::vector<double> out = a.bufferView >= 0
                                ? view_values(m, a.bufferView, a.byteOffset, a.componentType, components, a.count, path)
                                : std::vector<double>(a.count * components, 0.0);
  if (a.sparse.isSparse) {  // replace the listed elements
    const auto count = static_cast<std::size_t>(a.sparse.count);
    const std::vector<double> at = view_values(m, a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                                               a.sparse.indices.componentType, 1, count, path);
    const std::vector<double> values =
        view_values(m, a.sparse.values.bufferView, a.sparse.values.byteOffset, a.componentType, components, count, path);
    for (std::size_t j = 0; j < count; ++j) {
      const auto i = static_cast<std::size_t>(at[j]);
      if (i >= a.count)
        throw ParseError(path, "sparse index out of range in accessor " + std::to_string(index), std::nullopt);
      for (int c = 0; c < components; ++c) out[i * components + c] = values[j * components + c];
    }
  }
  return out;
}

template <class M>
M as_matrix(const std::vector<double>& values, int cols) {
  M out(static_cast<Eigen::Index>(values.size() / cols), cols);
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    for (int c = 0; c < cols; ++c) out(i, c) = static_cast<typename M::Scalar>(values[i * cols + c]);
  return out;
}

}  // namespace

GlbContents read_glb(const std::string& path) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const std::string bytes = read_file_bytes(path);
  if (!loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned>(bytes.size())))
    throw ParseError(path, "not a readable glTF binary: " + err, std::nullopt);
  if (m.meshes.empty() || m.meshes[0].primitives.empty()) throw ParseError(path, "no mesh in the file", std::nullopt);
  const tinygltf::Primitive& prim = m.meshes[0].primitives[0];
  GlbContents out;
  const auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) throw ParseError(path, "mesh has no POSITION", std::nullopt);
  out.V = as_matrix<Eigen::MatrixX3d>(accessor_values(m, pos->second, path), 3);
  if (const auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end())
    out.N = as_matrix<Eigen::MatrixX3d>(accessor_values(m, n->second, path), 3);
  if (const auto uv = prim.attributes.find("TEXCOORD_0"); uv != prim.attributes.end())
    out.UV = as_matrix<Eigen::MatrixX2d>(accessor_values(m, uv->second, path), 2);
  std::vector<Eigen::MatrixX3i> parts;
  for (const tinygltf::Primitive& p : m.meshes[0].primitives) {
    GlbPrimitive info;
    if (p.material >= 0 && p.material < static_cast<int>(m.materials.size())) {
      const tinygltf::Material& mat = m.materials[p.material];
      info.material = mat.name;
      info.blend = mat.alphaMode == "BLEND";
      const std::vector<double>& c = mat.pbrMetallicRoughness.baseColorFactor;
      if (c.size() == 4) info.base_color = Eigen::Vector4d(c[0], c[1], c[2], c[3]);
      info.textured = mat.pbrMetallicRoughness.baseColorTexture.index >= 0;
    }
    info.targets = static_cast<int>(p.targets.size());
    const auto p_pos = p.attributes.find("POSITION");
    if (p_pos != p.attributes.end() && p_pos->second == pos->second) {
      parts.push_back(as_matrix<Eigen::MatrixX3i>(accessor_values(m, p.indices, path), 3));
      info.triangles = static_cast<int>(parts.back().rows());
    }
    out.primitives.push_back(std::move(info));
  }
  Eigen::Index rows = 0;
  for (const Eigen::MatrixX3i& part : parts) rows += part.rows();
  out.F.resize(rows, 3);
  rows = 0;
  for (const Eigen::MatrixX3i& part : parts) out.F.middleRows(rows, part.rows()) = part, rows += part.rows();
  for (const auto& target : prim.targets) {
    const auto p = target.find("POSITION");
    out.deltas.push_back(p == target.end() ? Eigen::MatrixX3d::Zero(out.V.rows(), 3)
                                           : as_matrix<Eigen::MatrixX3d>(accessor_values(m, p->second, path), 3));
  }
  const tinygltf::Value& extras = m.meshes[0].extras;
  if (extras.Has("targetNames"))
    for (std::size_t i = 0; i < extras.Get("targetNames").ArrayLen(); ++i)
      out.target_names.push_back(extras.Get("targetNames").Get(static_cast<int>(i)).Get<std::string>());
  if (extras.Has("sourceVertexCount")) out.source_vertex_count = extras.Get("sourceVertexCount").GetNumberAsInt();
  for (const tinygltf::Animation& a : m.animations)
    for (const tinygltf::AnimationChannel& ch : a.channels) {
      if (ch.target_path != "weights") continue;
      const tinygltf::AnimationSampler& s = a.samplers.at(ch.sampler);
      MorphAnimation anim;
      anim.name = a.name;
      anim.times = accessor_values(m, s.input, path);
      const std::vector<double> w = accessor_values(m, s.output, path);
      const std::size_t targets = out.deltas.size();
      if (targets == 0 || w.size() != anim.times.size() * targets)
        throw ParseError(path, "animation '" + a.name + "' does not match the morph targets", std::nullopt);
      anim.weights = as_matrix<Eigen::MatrixXd>(w, static_cast<int>(targets));
      out.animations.push_back(std::move(anim));
    }
  return out;
}

}  // namespace fx

namespace fx {

namespace {

// Texture images are not needed to fit a surface: accept them undecoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

Eigen::Matrix4d node_transform(const tinygltf::Node& node) {
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) local(r, c) = node.matrix[c * 4 + r];  // glTF stores columns
    return local;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3)
    t.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  if (node.rotation.size() == 4)  // x, y, z, w
    t.rotate(Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]).normalized());
  if (node.scale.size() == 3) t.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  return t.matrix();
}

// Triangles of a primitive as vertex-id triples (indices absent: consecutive vertices).
std::vector<Eigen::Vector3i> primitive_triangles(const tinygltf::Model& m, const tinygltf::Primitive& prim, int vertices,
                                                 const std::string& path) {
  std::vector<int> ids;
  if (prim.indices >= 0) {
    for (double i : accessor_values(m, prim.indices, path)) ids.push_back(static_cast<int>(i));
  } else {
    for (int i = 0; i < vertices; ++i) ids.push_back(i);
  }
  for (int i : ids)
    if (i < 0 || i >= vertices) throw ParseError(path, "a primitive's index runs past its vertices", std::nullopt);
  std::vector<Eigen::Vector3i> out;
  const auto n = static_cast<int>(ids.size());
  if (prim.mode == TINYGLTF_MODE_TRIANGLES || prim.mode == -1) {
    for (int i = 0; i + 2 < n; i += 3) out.emplace_back(ids[i], ids[i + 1], ids[i + 2]);
  } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    for (int i = 0; i + 2 < n; ++i)
      out.emplace_back(i % 2 ? Eigen::Vector3i(ids[i + 1], ids[i], ids[i + 2])
                             : Eigen::Vector3i(ids[i], ids[i + 1], ids[i + 2]));
  } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
    for (int i = 1; i + 1 < n; ++i) out.emplace_back(ids[0], ids[i], ids[i + 1]);
  }
  return out;  // points and lines carry no surface
}

struct SceneMesh {
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector3d> C;  // COLOR_0, RGB (alpha dropped)
  bool all_colours = true;
  std::vector<Eigen::Vector2d> UV;
  std::vector<Eigen::Vector3i> F;
  std::vector<int> face_group;
  std::vector<FaceGroup> groups;
  std::vector<int> group_material;  // per group: the glTF material index, -1 none
  bool all_uvs = true;
};

void add_primitive(const tinygltf::Model& m, const tinygltf::Primitive& prim, const Eigen::Matrix4d& world,
                   const std::string& path, SceneMesh& out) {
  const auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) return;
  const auto P = as_matrix<Eigen::MatrixX3d>(accessor_values(m, pos->second, path), 3);
  const std::vector<Eigen::Vector3i> tris = primitive_triangles(m, prim, static_cast<int>(P.rows()), path);
  if (tris.empty()) return;
  const int base = static_cast<int>(out.V.size());
  for (Eigen::Index i = 0; i < P.rows(); ++i) out.V.push_back((world * P.row(i).transpose().homogeneous()).hnormalized());
  const auto colour = prim.attributes.find("COLOR_0");
  if (colour == prim.attributes.end() || colour->second < 0 || colour->second >= static_cast<int>(m.accessors.size())) {
    out.all_colours = false;
  } else {
    const tinygltf::Accessor& a = m.accessors[colour->second];
    const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
    // Integer colours are normalised (glTF allows unsigned byte and short); alpha is dropped.
    const double scale = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 255.0
                         : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 65535.0
                                                                                     : 1.0;
    const std::vector<double> values = accessor_values(m, colour->second, path);
    if ((components != 3 && components != 4) || values.size() != static_cast<std::size_t>(P.rows()) * components)
      throw ParseError(path, "COLOR_0 and POSITION differ in count", std::nullopt);
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      out.C.emplace_back(values[i * components] / scale, values[i * components + 1] / scale,
                         values[i * components + 2] / scale);
  }
  const auto uv = prim.attributes.find("TEXCOORD_0");
  if (uv == prim.attributes.end()) {
    out.all_uvs = false;
  } else {
    const auto T = as_matrix<Eigen::MatrixX2d>(accessor_values(m, uv->second, path), 2);
    if (T.rows() != P.rows()) throw ParseError(path, "TEXCOORD_0 and POSITION differ in count", std::nullopt);
    for (Eigen::Index i = 0; i < T.rows(); ++i) out.UV.emplace_back(T(i, 0), 1.0 - T(i, 1));  // glTF's v runs down
  }
  // A mirroring node transform turns the triangles' winding; undo it so outward stays outward.
  const bool mirrored = world.topLeftCorner<3, 3>().determinant() < 0;
  const std::string material = prim.material >= 0 && prim.material < static_cast<int>(m.materials.size())
                                   ? m.materials[prim.material].name
                                   : std::string();
  out.groups.push_back({.object = "", .group = "", .material = material});
  out.group_material.push_back(prim.material >= 0 && prim.material < static_cast<int>(m.materials.size()) ? prim.material
                                                                                                          : -1);
  for (const Eigen::Vector3i& t : tris) {
    out.F.push_back(mirrored ? Eigen::Vector3i(t(0), t(2), t(1)) + Eigen::Vector3i::Constant(base)
                             : t + Eigen::Vector3i::Constant(base));
    out.face_group.push_back(static_cast<int>(out.groups.size()) - 1);
  }
}

void add_node(const tinygltf::Model& m, int index, const Eigen::Matrix4d& parent, int depth, const std::string& path,
              SceneMesh& out) {
  if (index < 0 || index >= static_cast<int>(m.nodes.size()) || depth > 64)
    throw ParseError(path, "the scene's node hierarchy is malformed", std::nullopt);
  const tinygltf::Node& node = m.nodes[index];
  const Eigen::Matrix4d world = parent * node_transform(node);
  if (node.mesh >= 0 && node.mesh < static_cast<int>(m.meshes.size()))
    for (const tinygltf::Primitive& prim : m.meshes[node.mesh].primitives) add_primitive(m, prim, world, path, out);
  for (int child : node.children) add_node(m, child, world, depth + 1, path, out);
}

// Keeps an image's bytes as they are stored (PNG, JPEG, …) in Image::image, undecoded: the
// module that reads images decodes them.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
  image->image.assign(bytes, bytes + size);
  return true;
}

tinygltf::Model load_model(const std::string& bytes, const std::string& path, bool keep_images) {
  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_images ? keep_image_bytes : skip_image, nullptr);
  std::string err, warn;
  const bool binary = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&m, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                           static_cast<unsigned>(bytes.size()), base_dir)
             : loader.LoadASCIIFromString(&m, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), base_dir);
  if (!ok) throw ParseError(path, "not a readable glTF file: " + (err.empty() ? warn : err), std::nullopt);
  return m;
}

// Every triangle primitive of the model's default scene (else its first; with no scene, of every
// mesh), in world coordinates: one group each.
SceneMesh scene_of(const tinygltf::Model& m, const std::string& path) {
  SceneMesh scene;
  const int s = m.defaultScene >= 0 && m.defaultScene < static_cast<int>(m.scenes.size()) ? m.defaultScene : 0;
  if (!m.scenes.empty()) {
    for (int node : m.scenes[s].nodes) add_node(m, node, Eigen::Matrix4d::Identity(), 0, path, scene);
  } else {  // no scene: every mesh as it stands
    for (const tinygltf::Mesh& mesh : m.meshes)
      for (const tinygltf::Primitive& prim : mesh.primitives)
        add_primitive(m, prim, Eigen::Matrix4d::Identity(), path, scene);
  }
  return scene;
}

}  // namespace

GltfImages read_gltf_images(const std::string& bytes, const std::string& path) {
  const tinygltf::Model m = load_model(bytes, path, /*keep_images=*/true);
  const SceneMesh scene = scene_of(m, path);
  GltfImages out;
  std::vector<int> kept(m.images.size(), -1);  // glTF image → entry of out.images
  for (const int material : scene.group_material) {
    int image = -1;
    if (material >= 0 && material < static_cast<int>(m.materials.size())) {
      const tinygltf::TextureInfo& info = m.materials[material].pbrMetallicRoughness.baseColorTexture;
      const int source =
          info.index >= 0 && info.index < static_cast<int>(m.textures.size()) ? m.textures[info.index].source : -1;
      const std::string name = "material '" + m.materials[material].name + "'";
      if (info.index >= 0 && info.texCoord != 0) {
        out.problems.push_back(name + ": its base colour texture uses TEXCOORD_" + std::to_string(info.texCoord) +
                               " (only TEXCOORD_0 is read)");
      } else if (source >= 0 && source < static_cast<int>(m.images.size())) {
        const tinygltf::Image& img = m.images[source];
        if (img.image.empty()) {
          out.problems.push_back(name + ": its base colour image " + (img.uri.empty() ? "" : "'" + img.uri + "' ") +
                                 "could not be read");
        } else {
          if (kept[source] < 0) {
            kept[source] = static_cast<int>(out.images.size());
            out.images.push_back({img.uri.empty() ? path + "#image" + std::to_string(source) : img.uri,
                                  std::string(img.image.begin(), img.image.end())});
          }
          image = kept[source];
        }
      }
    }
    out.group_image.push_back(image);
  }
  return out;
}

Mesh parse_gltf(const std::string& bytes, const std::string& path, const ReadParams& params) {
  const tinygltf::Model m = load_model(bytes, path, /*keep_images=*/false);
  SceneMesh scene = scene_of(m, path);
  if (scene.F.empty()) throw ParseError(path, "no triangles in the file's scene", std::nullopt);
  if (static_cast<std::int64_t>(scene.V.size()) > params.max_elements)
    throw ParseError(path, "more vertices than the reader accepts", std::nullopt);
  Mesh out;
  out.V.resize(static_cast<Eigen::Index>(scene.V.size()), 3);
  for (std::size_t i = 0; i < scene.V.size(); ++i) {
    out.V.row(static_cast<Eigen::Index>(i)) = scene.V[i].transpose();
    if (!params.allow_non_finite && !scene.V[i].allFinite())
      throw ParseError(path, "vertex " + std::to_string(i) + " has a non-finite coordinate", std::nullopt);
  }
  out.F.resize(static_cast<Eigen::Index>(scene.F.size()), 3);
  for (std::size_t t = 0; t < scene.F.size(); ++t) out.F.row(static_cast<Eigen::Index>(t)) = scene.F[t].transpose();
  // One triangle polygon each, so the UVs (one per glTF vertex) have their corners.
  const bool uvs = scene.all_uvs && scene.UV.size() == scene.V.size();
  if (uvs) {
    out.UV.resize(static_cast<Eigen::Index>(scene.UV.size()), 2);
    for (std::size_t i = 0; i < scene.UV.size(); ++i) out.UV.row(static_cast<Eigen::Index>(i)) = scene.UV[i].transpose();
  }
  for (std::size_t t = 0; t < scene.F.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      out.polygons.vertices.push_back(scene.F[t](k));
      if (uvs) out.polygons.uvs.push_back(scene.F[t](k));
    }
    out.polygons.offsets.push_back(static_cast<int>(out.polygons.vertices.size()));
    out.triangle_polygon.push_back(static_cast<int>(t));
  }
  if (scene.all_colours && scene.C.size() == scene.V.size()) {
    out.C.resize(static_cast<Eigen::Index>(scene.C.size()), 3);
    for (std::size_t i = 0; i < scene.C.size(); ++i) out.C.row(static_cast<Eigen::Index>(i)) = scene.C[i].transpose();
    if (!(out.C.minCoeff() >= 0.0 && out.C.maxCoeff() <= 1.0)) out.C.resize(0, 3);  // not worth refusing a mesh for
  }
  out.face_group = std::move(scene.face_group);
  out.groups = std::move(scene.groups);
  return out;
}

}  // namespace fx
