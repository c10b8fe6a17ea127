// facexfer — glTF 2.0 binary (.glb) with blendshapes as named morph targets.
#pragma once

#include "core/io/io_params.h"
#include "core/mesh.h"

#include <Eigen/Core>

#include <string>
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

//! Writes `base` (triangles, UVs when the mesh has them) with one morph target per entry of
//! `deltas` (per-vertex position offsets, named by `names` in `mesh.extras.targetNames`, as
//! three.js and Blender read them; sparse when fewer than half the vertices move), and
//! `animation` as a weights channel when given. Vertices
//! whose UV differs between faces are duplicated for glTF; the first #V glTF vertices are the
//! mesh's own, in its order (`mesh.extras.sourceVertexCount` says how many). Written atomically.
//! Preconditions: `base.F` indexes rows of `base.V`. Throws InvalidInputError when `names` and
//! `deltas` differ in count, a delta's row count is not #V, or the animation's weights are not
//! frames × targets; IoError when the file cannot be serialised or written.
void write_glb(const std::string& path, const Mesh& base, const std::vector<std::string>& names,
               const std::vector<Eigen::MatrixX3d>& deltas, const MorphAnimation* animation = nullptr);

//! What a .glb holds, as read back by a standard loader (tinygltf): the first mesh primitive.
struct GlbContents {
  //! glTF vertices (seam copies included).
  Eigen::MatrixX3d V;
  //! Triangles, glTF vertex ids.
  Eigen::MatrixX3i F;
  Eigen::MatrixX2d UV;  //!< empty without TEXCOORD_0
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

//! The surfaces of a glTF 2.0 file (binary .glb, or .gltf with its buffers embedded or in files
//! beside it) as one mesh, for fitting: every triangle primitive (triangles, strips, fans) of
//! every mesh node of the file's default scene (else its first), in world coordinates (node
//! matrices or translation/rotation/scale composed down the hierarchy), with TEXCOORD_0 when every
//! primitive has it, and one face group per primitive named by its material. Throws ParseError
//! naming `path` when the file is not glTF, has no triangles, or its accessors are malformed.
Mesh parse_gltf(const std::string& bytes, const std::string& path, const ReadParams& params = {});

}  // namespace fx
