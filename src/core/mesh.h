// facexfer — the mesh type every module exchanges.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fx {

//! Polygon faces exactly as a file gave them, in corner-list (CSR) form, so a template written
//! back out keeps its quads, UV seams and normals. Polygon p has corners
//! [offsets[p], offsets[p+1]); each corner has a vertex id and, when present, a UV id and a
//! normal id (-1 = none). `uvs`/`normals` are either empty or as long as `vertices`.
struct Polygons {
  //! count() + 1 corner offsets, first 0, last the corner count.
  std::vector<int> offsets{0};
  //! Per corner: vertex id.
  std::vector<int> vertices;
  //! Per corner: UV id or -1 (or empty).
  std::vector<int> uvs;
  //! Per corner: normal id or -1 (or empty).
  std::vector<int> normals;

  int count() const { return static_cast<int>(offsets.size()) - 1; }
  int size(int p) const { return offsets[p + 1] - offsets[p]; }
  bool empty() const { return count() == 0; }
  bool has_uvs() const { return !uvs.empty(); }
  bool has_normals() const { return !normals.empty(); }
  bool operator==(const Polygons&) const = default;
};

//! Object / group / material names an OBJ face belongs to. Kept so writing preserves them.
struct FaceGroup {
  std::string object;
  std::string group;
  std::string material;
  bool operator==(const FaceGroup&) const = default;
};

//! A surface mesh. `V` and `F` are what every algorithm reads; the remaining members carry what a
//! template must keep to be written back out unchanged (polygons, UVs, normals, groups).
//!
//! Invariants (checked by `validate`):
//!  - `F` is the fan triangulation of `polygons` when polygons are present; triangle t came from
//!    polygon `triangle_polygon[t]`. A mesh made in code may leave `polygons` empty: then `F` is
//!    the face list and `triangle_polygon` is empty.
//!  - `face_group` is empty or has one entry per polygon (or per triangle when `polygons` is
//!    empty), indexing `groups`.
struct Mesh {
  Eigen::MatrixX3d V;                 //!< #V by 3 vertex positions, in file order.
  Eigen::MatrixX3i F;                 //!< #F by 3 triangles (counter-clockwise = outward).
  Polygons polygons;                  //!< the original faces (may be empty, see above).
  std::vector<int> triangle_polygon;  //!< #F polygon of each triangle (empty without polygons).
  Eigen::MatrixX2d UV;                //!< #UV by 2 texture coordinates (vt).
  Eigen::MatrixX3d N;                 //!< #N by 3 normals as read (vn); not recomputed.
  //! #V by 3 vertex colours as read, RGB in [0, 1] (PLY red/green/blue, OBJ `v x y z r g b`,
  //! glTF COLOR_0), or empty when the file has none.
  Eigen::MatrixX3d C;
  std::vector<int> face_group;                  //!< group id per polygon (or triangle), or empty.
  std::vector<FaceGroup> groups;                //!< distinct object/group/material triples.
  std::vector<std::string> material_libraries;  //!< OBJ `mtllib` names, written back as given.

  int vertex_count() const { return static_cast<int>(V.rows()); }
  int triangle_count() const { return static_cast<int>(F.rows()); }
  //! Faces as a file would count them: polygons when present, triangles otherwise.
  int face_count() const { return polygons.empty() ? triangle_count() : polygons.count(); }
};

//! Fan-triangulates `polygons` into `F`, filling `triangle_polygon` (corner 0 is the fan apex, as
//! most tools do for convex quads). Polygons with fewer than 3 corners are an invariant violation
//! (asserted in debug builds).
void triangulate_polygons(Mesh& mesh);

//! Checks the invariants above and that every index is in range (vertex, UV, normal and group
//! ids); throws InvalidInputError naming `what` (usually the file) on the first violation.
void validate(const Mesh& mesh, const std::string& what);

//! The UV id of each triangle corner (the polygon corner of triangle_polygon[t] with that vertex),
//! -1 where there is none; all -1 without polygons or UVs.
Eigen::MatrixX3i triangle_uv_corners(const Mesh& mesh);

//! Builds a triangle mesh from plain V/F (no polygons, UVs or groups). Not validated.
Mesh make_mesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F);

//! The material names of a mesh's face groups (OBJ `usemtl`), in order of first use by its
//! triangles, and each triangle's index into them (-1: its group names no material).
struct TriangleMaterials {
  std::vector<std::string> names;
  std::vector<int> of_triangle;  //!< #F
};
TriangleMaterials triangle_materials(const Mesh& mesh);

//! Reverses the winding of the triangles with turn[t] (corners 1 and 2 swapped). Triangle order
//! and count stay; a polygon with a turned triangle is replaced by its triangles (each with its
//! UV and normal corners), the others stay polygons. Precondition: `turn` has one entry per triangle.
void reverse_triangles(Mesh& mesh, const std::vector<char>& turn);

//! Keeps the triangles with keep[t] true. Polygons whose triangles are all kept stay polygons;
//! a polygon that lost some triangles is replaced by its surviving triangles (with their UV and
//! normal corners). Vertices are left as they are (see `remove_unreferenced_vertices`).
//! Precondition: `keep` has one entry per triangle.
Mesh keep_triangles(const Mesh& mesh, const std::vector<bool>& keep);

//! Drops vertices no triangle or polygon corner uses, keeping the order of the rest. Returns
//! old->new vertex ids (-1 for dropped ones).
std::vector<int> remove_unreferenced_vertices(Mesh& mesh);

//! Rewrites every vertex reference (F and polygon corners) through `old_to_new` and replaces V by
//! `new_V` (and C by the colour of the first old vertex mapped to each new one). Precondition:
//! every referenced vertex maps to a row of `new_V`, and every row of `new_V` is mapped to.
void remap_vertices(Mesh& mesh, const std::vector<int>& old_to_new, Eigen::MatrixX3d new_V);

}  // namespace fx
