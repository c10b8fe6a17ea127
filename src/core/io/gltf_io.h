// facexfer — glTF 2.0 binary (.glb) with blendshapes as named morph targets.
#pragma once

#include "core/io/io_params.h"
#include "core/mesh.h"

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace fx {

//! Morph-target weights over time: weights(frame, target) at times[frame] seconds.
struct MorphAnimation {
  //! The glTF animation's name.
  std::string name = "sequence";
  //! Seconds, one per frame.
  std::vector<double> times;
  Eigen::MatrixXd weights;  //!< frames × targets
};

//! The look of one material group in a .glb: a non-metallic glTF PBR material.
struct GlbMaterial {
  //! The group's material name (FaceGroup::material), which the glTF material keeps.
  std::string name;
  Eigen::Vector3d base_color{0.89, 0.74, 0.65};  //!< linear RGB (the default: a light skin tone)
  //! Below 1: drawn blended (alphaMode BLEND), e.g. a see-through shell over the eye.
  double opacity = 1.0;
  double roughness = 0.65;  //!< glTF roughness, 0 (mirror) to 1 (matte)
  //! A PNG or JPEG file embedded as the base colour texture (used with TEXCOORD_0); empty: none.
  std::string base_color_image;
  bool drop = false;  //!< leave the group's triangles out of the file
};

//! Writes `base` (triangles, UVs when the mesh has them) with one morph target per entry of
//! `deltas` (per-vertex position offsets, named by `names` in `mesh.extras.targetNames`, as
//! three.js and Blender read them; sparse when fewer than half the vertices move), and
//! `animation` as a weights channel when given. Without `materials`, one primitive with one skin
//! material; with them, one primitive per material (all sharing the vertex data and every morph
//! target; dropped materials' triangles are left out): per `triangle_material` (each triangle's
//! index into `materials`, -1 counting as the first) when given, else per material name of
//! `base`'s face groups (in order of first use; triangles without a group count as the first
//! material), each with its GlbMaterial by name (a default one named after it when `materials`
//! has none). Vertices
//! whose UV differs between faces are duplicated for glTF; the first #V glTF vertices are the
//! mesh's own, in its order (`mesh.extras.sourceVertexCount` says how many). Written atomically.
//! Preconditions: `base.F` indexes rows of `base.V`. Throws InvalidInputError when `names` and
//! `deltas` differ in count, a delta's row count is not #V, or the animation's weights are not
//! frames × targets, or `triangle_material` is neither empty nor one in-range index per
//! triangle; IoError naming the file when a material's image cannot be read, or the file
//! cannot be serialised or written.
void write_glb(const std::string& path, const Mesh& base, const std::vector<std::string>& names,
               const std::vector<Eigen::MatrixX3d>& deltas, const MorphAnimation* animation = nullptr,
               const std::vector<GlbMaterial>& materials = {}, const std::vector<int>& triangle_material = {});

//! One primitive of a .glb as read back.
struct GlbPrimitive {
  std::string material;                    //!< its material's name; empty without one
  int triangles = 0;                       //!< 0 for a primitive with vertex data of its own (not read)
  bool blend = false;                      //!< alphaMode BLEND
  Eigen::Vector4d base_color{1, 1, 1, 1};  //!< baseColorFactor (RGBA)
  bool textured = false;                   //!< has a base colour texture
  int targets = 0;                         //!< morph targets
};

//! What a .glb holds, as read back by a standard loader (tinygltf): the first mesh, its
//! vertex data and morph targets from its first primitive.
struct GlbContents {
  //! glTF vertices (seam copies included).
  Eigen::MatrixX3d V;
  //! Triangles, glTF vertex ids: every primitive's that shares the first's POSITION, in order.
  Eigen::MatrixX3i F;
  //! Every primitive of the mesh, in order.
  std::vector<GlbPrimitive> primitives;
  Eigen::MatrixX2d UV;  //!< empty without TEXCOORD_0
  Eigen::MatrixX3d N;   //!< empty without NORMAL
  //! From `mesh.extras.targetNames`; empty when absent.
  std::vector<std::string> target_names;
  //! Per morph target: per-vertex position offsets.
  std::vector<Eigen::MatrixX3d> deltas;
  int source_vertex_count = -1;  //!< from extras, -1 when absent
  //! Every channel that animates the weights.
  std::vector<MorphAnimation> animations;
};

//! Reads a .glb written by any tool (float or integer accessors, dense or sparse). Throws IoError
//! when the file cannot be read, ParseError naming the file when it is not a glTF binary, has no
//! mesh or POSITION, or its accessors or animations are malformed.
GlbContents read_glb(const std::string& path);

//! The base colour images of a glTF file's surfaces, undecoded.
struct GltfImages {
  //! Each image once: its `uri` (or "<path>#imageN" when embedded) and its bytes as stored.
  std::vector<std::pair<std::string, std::string>> images;
  //! Per face group of parse_gltf's mesh (one per primitive): the index into `images` of its
  //! material's baseColorTexture, -1 without one.
  std::vector<int> group_image;
  //! Textures the file names but that cannot be used (an image file missing, a texture read
  //! through another TEXCOORD than 0), one line each.
  std::vector<std::string> problems;
};

//! Reads the base colour images of the file parse_gltf reads (embedded, data URIs, or files beside
//! it). Throws what parse_gltf throws.
GltfImages read_gltf_images(const std::string& bytes, const std::string& path);

//! The surfaces of a glTF 2.0 file (binary .glb, or .gltf with its buffers embedded or in files
//! beside it) as one mesh, for fitting: every triangle primitive (triangles, strips, fans) of
//! every mesh node of the file's default scene (else its first), in world coordinates (node
//! matrices or translation/rotation/scale composed down the hierarchy), with TEXCOORD_0 when every
//! primitive has it, and one face group per primitive named by its material. Throws ParseError
//! naming `path` when the file is not glTF, has no triangles, or its accessors are malformed.
Mesh parse_gltf(const std::string& bytes, const std::string& path, const ReadParams& params = {});

}  // namespace fx
