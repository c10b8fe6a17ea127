// facexfer — how a mesh file paints its surface: base colour images and vertex colours.
#pragma once

#include "core/clean/clean_mesh.h"
#include "core/mesh.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx {

//! An image a mesh file refers to, undecoded: its bytes as stored (PNG, JPEG, …), decoded by the
//! module that reads images (detect/).
struct EncodedImage {
  std::string source;  //!< its file, or "<mesh file>#imageN" when the mesh file embeds it
  std::string bytes;
};

//! A surface's colour as its file gives it, indexed like the mesh it belongs to.
struct SurfaceColour {
  std::vector<EncodedImage> images;
  //! Per triangle: index into `images` of the base colour image it is painted with, or -1.
  std::vector<int> triangle_image;
  //! Per triangle corner (row 3t + k): its texture coordinates, v up (OBJ's convention); (0, 0)
  //! on triangles without an image. Empty when no triangle has one.
  Eigen::MatrixX2d corner_uv;
  //! Per vertex RGB in [0, 1] (Mesh::C), or empty.
  Eigen::MatrixX3d vertex_colour;
  //! What the file names but cannot be used (a texture file missing, a material library that
  //! does not parse), one line each naming the file: the surface is then drawn without it.
  std::vector<std::string> problems;

  bool has_images() const { return !images.empty(); }
  bool empty() const { return images.empty() && vertex_colour.rows() == 0; }
};

//! The colour of `mesh`, read from `path` by read_mesh: its vertex colours (mesh.C) and the base
//! colour images its materials name, with the triangles they paint:
//!  - OBJ: `map_Kd` of the materials of its `mtllib` files (beside the OBJ; the image beside the
//!    MTL) that its groups use (`usemtl`). Only the colour map counts: opacity (`d`, `Tr`) does
//!    not hide a surface from detection — MeshLab writes `Tr 1` for an opaque material;
//!  - glTF: each primitive's baseColorTexture (read_gltf_images);
//!  - PLY: MeshLab's `comment TextureFile <file>` header line, for every triangle with UVs.
//! Triangles need UVs to take an image. Nothing here fails for a missing or unreadable texture:
//! it is named in `problems`. Throws IoError when `path` itself cannot be read.
SurfaceColour read_surface_colour(const Mesh& mesh, const std::string& path);

//! `colour` (of `input`) carried onto the surface clean_mesh made of it: vertex colours through
//! the vertex map, images and texture coordinates through the triangle map (a cleaned corner
//! takes the UV of its input triangle's corner at the same place). Preconditions: `colour` is
//! indexed like `input`, `cleaned` is clean_mesh(input).
SurfaceColour cleaned_surface_colour(const SurfaceColour& colour, const Mesh& input, const CleanResult& cleaned);

}  // namespace fx
