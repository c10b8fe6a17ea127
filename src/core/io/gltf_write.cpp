#include "core/io/gltf_io.h"
// The glTF writer: write_glb.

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

constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// Appends raw values to the buffer as a new view; returns the view id.
template <class T>
int add_view(tinygltf::Model& m, const std::vector<T>& values, int target) {
  tinygltf::Buffer& buffer = m.buffers[0];
  const std::size_t offset = buffer.data.size();
  buffer.data.resize(offset + values.size() * sizeof(T));
  std::memcpy(buffer.data.data() + offset, values.data(), values.size() * sizeof(T));
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = values.size() * sizeof(T);
  if (target) view.target = target;
  m.bufferViews.push_back(view);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

// min/max per component (glTF requires them on POSITION and animation inputs).
template <class T>
void set_bounds(tinygltf::Accessor& a, const std::vector<T>& values, int count, int components) {
  a.minValues.assign(components, std::numeric_limits<double>::infinity());
  a.maxValues.assign(components, -std::numeric_limits<double>::infinity());
  for (int i = 0; i < count; ++i)
    for (int c = 0; c < components; ++c) {
      const double v = static_cast<double>(values[static_cast<std::size_t>(i) * components + c]);
      a.minValues[c] = std::min(a.minValues[c], v);
      a.maxValues[c] = std::max(a.maxValues[c], v);
    }
  if (count == 0) a.minValues.assign(components, 0.0), a.maxValues.assign(components, 0.0);
}

// Appends raw values as a new buffer view + accessor; returns the accessor id.
template <class T>
int add_accessor(tinygltf::Model& m, const std::vector<T>& values, int component_type, int type, int count, int target,
                 bool with_bounds, int components) {
  tinygltf::Accessor a;
  a.bufferView = add_view(m, values, target);
  a.componentType = component_type;
  a.type = type;
  a.count = static_cast<std::size_t>(count);
  if (with_bounds) set_bounds(a, values, count, components);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

std::vector<float> rows_as_floats(const Eigen::MatrixXd& M, const std::vector<int>& source_row) {
  std::vector<float> out(source_row.size() * M.cols());
  for (std::size_t i = 0; i < source_row.size(); ++i)
    for (Eigen::Index c = 0; c < M.cols(); ++c) out[i * M.cols() + c] = static_cast<float>(M(source_row[i], c));
  return out;
}

// A morph target's offsets: sparse (only the moving vertices, over implicit zeros) when fewer
// than half the vertices move, as most blendshapes do; dense otherwise.
int add_morph_accessor(tinygltf::Model& m, const std::vector<float>& offsets, int count) {
  std::vector<std::uint32_t> moving;
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i)
    if (offsets[3 * i] != 0.f || offsets[3 * i + 1] != 0.f || offsets[3 * i + 2] != 0.f)
      moving.push_back(static_cast<std::uint32_t>(i));
  if (moving.empty() || 2 * moving.size() >= static_cast<std::size_t>(count))
    return add_accessor(m, offsets, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, count, kArrayBuffer, true, 3);
  std::vector<float> values(moving.size() * 3);
  for (std::size_t j = 0; j < moving.size(); ++j)
    for (int c = 0; c < 3; ++c) values[3 * j + c] = offsets[3 * moving[j] + c];
  tinygltf::Accessor a;
  a.bufferView = -1;  // all zeros, then the sparse values
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = static_cast<std::size_t>(count);
  set_bounds(a, offsets, count, 3);  // over every vertex: the moving ones and the zeros
  a.sparse.isSparse = true;
  a.sparse.count = static_cast<int>(moving.size());
  a.sparse.indices.bufferView = add_view(m, moving, 0);
  a.sparse.indices.byteOffset = 0;
  a.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.sparse.values.bufferView = add_view(m, values, 0);
  a.sparse.values.byteOffset = 0;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

void check_morphs(const std::string& path, int nv, const std::vector<std::string>& names,
                  const std::vector<Eigen::MatrixX3d>& deltas, const MorphAnimation* animation) {
  if (names.size() != deltas.size())
    throw InvalidInputError(path + ": " + std::to_string(names.size()) + " morph target names for " +
                            std::to_string(deltas.size()) + " targets");
  for (std::size_t k = 0; k < deltas.size(); ++k)
    if (deltas[k].rows() != nv)
      throw InvalidInputError(path + ": morph target " + names[k] + " has " + std::to_string(deltas[k].rows()) +
                              " vertices, the mesh " + std::to_string(nv));
  if (animation && (animation->weights.cols() != static_cast<Eigen::Index>(deltas.size()) ||
                    animation->weights.rows() != static_cast<Eigen::Index>(animation->times.size())))
    throw InvalidInputError(path + ": animation weights do not match its frames and morph targets");
}

// glTF vertices: the mesh's own first, then one copy per further (vertex, UV) pair on UV seams.
struct GlbVertices {
  std::vector<int> source;             // per glTF vertex: the mesh vertex it copies
  std::vector<int> uv_of;              // per glTF vertex: its UV id (-1 without UVs)
  std::vector<std::uint32_t> indices;  // triangle corners, glTF vertex ids
  bool has_uv = false;
};

GlbVertices split_uv_seams(const Mesh& base) {
  const int nv = base.vertex_count();
  const Eigen::MatrixX3i uv_corner = triangle_uv_corners(base);
  GlbVertices g;
  g.has_uv = uv_corner.size() > 0 && uv_corner.minCoeff() >= 0;
  g.source.resize(nv);
  g.uv_of.assign(nv, -1);
  for (int v = 0; v < nv; ++v) g.source[v] = v;
  std::map<std::pair<int, int>, int> seam_copy;
  g.indices.resize(static_cast<std::size_t>(base.F.rows()) * 3);
  for (Eigen::Index t = 0; t < base.F.rows(); ++t)
    for (int j = 0; j < 3; ++j) {
      int v = base.F(t, j);
      if (g.has_uv) {
        const int uv = uv_corner(t, j);
        if (g.uv_of[v] < 0)
          g.uv_of[v] = uv;
        else if (g.uv_of[v] != uv) {
          auto [it, fresh] = seam_copy.try_emplace({v, uv}, static_cast<int>(g.source.size()));
          if (fresh) g.source.push_back(v), g.uv_of.push_back(uv);
          v = it->second;
        }
      }
      g.indices[static_cast<std::size_t>(t) * 3 + j] = static_cast<std::uint32_t>(v);
    }
  return g;
}

// POSITION, NORMAL, TEXCOORD_0 and one POSITION morph target per delta: what every primitive
// of the face shares (glTF lets primitives share accessors), without indices or material.
tinygltf::Primitive shared_attributes(tinygltf::Model& m, const Mesh& base, const GlbVertices& g,
                                      const std::vector<Eigen::MatrixX3d>& deltas) {
  const int count = static_cast<int>(g.source.size());
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = add_accessor(m, rows_as_floats(base.V, g.source), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                             TINYGLTF_TYPE_VEC3, count, kArrayBuffer, true, 3);
  // glTF requires unit normals: a vertex without one (no triangle with area uses it, as in a
  // clustered stand-in, or its triangles' normals cancel) gets +z.
  Eigen::MatrixX3d normals = vertex_normals(base.V, base.F);
  for (Eigen::Index v = 0; v < normals.rows(); ++v)
    if (normals.row(v).squaredNorm() < 0.5) normals.row(v) = Eigen::RowVector3d::UnitZ();
  prim.attributes["NORMAL"] = add_accessor(m, rows_as_floats(normals, g.source), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                           TINYGLTF_TYPE_VEC3, count, kArrayBuffer, false, 3);
  if (g.has_uv) {
    std::vector<float> uv(static_cast<std::size_t>(count) * 2, 0.f);
    for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i)
      if (g.uv_of[i] >= 0) {
        uv[2 * i] = static_cast<float>(base.UV(g.uv_of[i], 0));
        uv[2 * i + 1] = static_cast<float>(1.0 - base.UV(g.uv_of[i], 1));  // glTF's v runs downwards
      }
    prim.attributes["TEXCOORD_0"] =
        add_accessor(m, uv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, count, kArrayBuffer, false, 2);
  }
  for (const Eigen::MatrixX3d& d : deltas)
    prim.targets.push_back({{"POSITION", add_morph_accessor(m, rows_as_floats(d, g.source), count)}});
  return prim;
}

// A non-metallic material (glTF's default is fully metallic: dark in viewers), its image embedded.
tinygltf::Material glb_material(tinygltf::Model& m, const GlbMaterial& look) {
  tinygltf::Material material;
  material.name = look.name;
  material.pbrMetallicRoughness.baseColorFactor = {look.base_color.x(), look.base_color.y(), look.base_color.z(),
                                                   look.opacity};
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  material.pbrMetallicRoughness.roughnessFactor = look.roughness;
  material.doubleSided = true;
  if (look.opacity < 1.0) material.alphaMode = "BLEND";
  if (!look.base_color_image.empty()) {
    const std::string ext = std::filesystem::path(look.base_color_image).extension().string();
    const bool png = ext == ".png" || ext == ".PNG";
    if (!png && ext != ".jpg" && ext != ".jpeg" && ext != ".JPG" && ext != ".JPEG")
      throw IoError(look.base_color_image, "a glTF texture must be a PNG or JPEG file");
    const std::string bytes = read_file_bytes(look.base_color_image);
    tinygltf::Image image;
    image.name = std::filesystem::path(look.base_color_image).stem().string();
    image.mimeType = png ? "image/png" : "image/jpeg";
    image.bufferView = add_view(m, std::vector<unsigned char>(bytes.begin(), bytes.end()), 0);
    m.images.push_back(image);
    if (m.samplers.empty()) m.samplers.emplace_back();  // linear filtering, repeat: glTF's defaults
    tinygltf::Texture texture;
    texture.source = static_cast<int>(m.images.size()) - 1;
    texture.sampler = 0;
    m.textures.push_back(texture);
    material.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(m.textures.size()) - 1;
  }
  return material;
}

// The morph weights over time as one LINEAR weights channel of node 0.
void add_animation(tinygltf::Model& m, const MorphAnimation& animation) {
  std::vector<float> times(animation.times.begin(), animation.times.end());
  std::vector<float> weights(animation.weights.size());
  for (Eigen::Index f = 0; f < animation.weights.rows(); ++f)
    for (Eigen::Index k = 0; k < animation.weights.cols(); ++k)
      weights[f * animation.weights.cols() + k] = static_cast<float>(animation.weights(f, k));
  tinygltf::AnimationSampler sampler;
  sampler.input = add_accessor(m, times, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, static_cast<int>(times.size()),
                               0, true, 1);
  sampler.output = add_accessor(m, weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR,
                                static_cast<int>(weights.size()), 0, false, 1);
  sampler.interpolation = "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  tinygltf::Animation anim;
  anim.name = animation.name;
  anim.samplers.push_back(sampler);
  anim.channels.push_back(channel);
  m.animations.push_back(anim);
}

}  // namespace

void write_glb(const std::string& path, const Mesh& base, const std::vector<std::string>& names,
               const std::vector<Eigen::MatrixX3d>& deltas, const MorphAnimation* animation,
               const std::vector<GlbMaterial>& materials, const std::vector<int>& triangle_material) {
  const int nv = base.vertex_count();
  check_morphs(path, nv, names, deltas, animation);
  if (!triangle_material.empty()) {
    if (static_cast<Eigen::Index>(triangle_material.size()) != base.F.rows())
      throw InvalidInputError(path + ": " + std::to_string(triangle_material.size()) + " triangle materials for " +
                              std::to_string(base.F.rows()) + " triangles");
    for (int k : triangle_material)
      if (k >= static_cast<int>(materials.size()))
        throw InvalidInputError(path + ": triangle material " + std::to_string(k) + " of " +
                                std::to_string(materials.size()));
  }
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "facexfer";
  m.buffers.emplace_back();
  const GlbVertices g = split_uv_seams(base);
  const tinygltf::Primitive shared = shared_attributes(m, base, g, deltas);
  tinygltf::Mesh mesh;
  mesh.name = "face";
  auto add_primitive = [&](const GlbMaterial& look, const std::vector<std::uint32_t>& indices) {
    tinygltf::Primitive prim = shared;
    prim.indices = add_accessor(m, indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                static_cast<int>(indices.size()), kElementArrayBuffer, false, 1);
    m.materials.push_back(glb_material(m, look));
    prim.material = static_cast<int>(m.materials.size()) - 1;
    mesh.primitives.push_back(prim);
  };
  // One primitive per material, its triangles by `triangle_material` (-1: the first material).
  auto add_by_material = [&](const std::vector<GlbMaterial>& looks, const std::vector<int>& of_triangle) {
    std::vector<std::vector<std::uint32_t>> indices(looks.size());
    for (Eigen::Index t = 0; t < base.F.rows(); ++t) {
      const std::size_t k = of_triangle[t] < 0 ? 0 : static_cast<std::size_t>(of_triangle[t]);
      for (int j = 0; j < 3; ++j) indices[k].push_back(g.indices[static_cast<std::size_t>(t) * 3 + j]);
    }
    for (std::size_t k = 0; k < looks.size(); ++k)
      if (!looks[k].drop && !indices[k].empty()) add_primitive(looks[k], indices[k]);
    if (mesh.primitives.empty()) throw InvalidInputError(path + ": every material of the mesh is dropped");
  };
  if (materials.empty()) {
    add_primitive({.name = "skin"}, g.indices);
  } else if (!triangle_material.empty()) {
    add_by_material(materials, triangle_material);
  } else {  // by the groups' material names, each with its look from `materials` (a default one otherwise)
    const TriangleMaterials named = triangle_materials(base);
    std::vector<GlbMaterial> looks;
    for (const std::string& name : named.names) {
      const auto look =
          std::find_if(materials.begin(), materials.end(), [&](const GlbMaterial& x) { return x.name == name; });
      looks.push_back(look == materials.end() ? GlbMaterial{.name = name} : *look);
    }
    if (looks.empty()) looks.push_back({.name = "skin"});  // no group names a material
    add_by_material(looks, named.of_triangle);
  }
  mesh.weights.assign(deltas.size(), 0.0);
  tinygltf::Value::Array target_names;
  for (const std::string& n : names) target_names.emplace_back(n);
  mesh.extras = tinygltf::Value(
      tinygltf::Value::Object{{"targetNames", tinygltf::Value(target_names)}, {"sourceVertexCount", tinygltf::Value(nv)}});
  m.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "face";
  m.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  if (animation && !animation->times.empty()) add_animation(m, *animation);
  std::ostringstream bytes;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, bytes, false, true)) throw IoError(path, "glTF serialisation failed");
  write_file_atomic(path, bytes.str());
}

}  // namespace fx
