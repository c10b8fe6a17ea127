#include "core/mesh.h"

#include "core/errors.h"

#include <cassert>
#include <map>

namespace fx {

void triangulate_polygons(Mesh& mesh) {
  const Polygons& P = mesh.polygons;
  int triangles = 0;
  for (int p = 0; p < P.count(); ++p) {
    assert(P.size(p) >= 3 && "polygon with fewer than 3 corners");
    triangles += P.size(p) - 2;
  }
  mesh.F.resize(triangles, 3);
  mesh.triangle_polygon.resize(triangles);
  int t = 0;
  for (int p = 0; p < P.count(); ++p) {
    const int c0 = P.offsets[p];
    for (int c = c0 + 1; c + 1 < P.offsets[p + 1]; ++c, ++t) {
      mesh.F.row(t) << P.vertices[c0], P.vertices[c], P.vertices[c + 1];
      mesh.triangle_polygon[t] = p;
    }
  }
}

namespace {
[[noreturn]] void fail(const std::string& what, const std::string& problem) {
  throw InvalidInputError(what + ": " + problem);
}
}  // namespace

void validate(const Mesh& mesh, const std::string& what) {
  const int nv = mesh.vertex_count();
  for (int t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(t, k) < 0 || mesh.F(t, k) >= nv)
        fail(what,
             "triangle " + std::to_string(t) + " uses vertex " + std::to_string(mesh.F(t, k)) + " of " + std::to_string(nv));
  if (mesh.C.rows() != 0 && mesh.C.rows() != nv) fail(what, "vertex colour count mismatch");
  const Polygons& P = mesh.polygons;
  if (P.offsets.empty() || P.offsets.front() != 0 || P.offsets.back() != static_cast<int>(P.vertices.size()))
    fail(what, "polygon offsets do not cover the corner list");
  if (P.has_uvs() && P.uvs.size() != P.vertices.size()) fail(what, "UV corner count mismatch");
  if (P.has_normals() && P.normals.size() != P.vertices.size()) fail(what, "normal corner count mismatch");
  int triangles = 0;
  for (int p = 0; p < P.count(); ++p) {
    if (P.size(p) < 3) fail(what, "polygon " + std::to_string(p) + " has fewer than 3 corners");
    triangles += P.size(p) - 2;
  }
  for (std::size_t c = 0; c < P.vertices.size(); ++c) {
    if (P.vertices[c] < 0 || P.vertices[c] >= nv) fail(what, "polygon corner vertex out of range");
    if (P.has_uvs() && (P.uvs[c] < -1 || P.uvs[c] >= mesh.UV.rows())) fail(what, "polygon corner UV out of range");
    if (P.has_normals() && (P.normals[c] < -1 || P.normals[c] >= mesh.N.rows()))
      fail(what, "polygon corner normal out of range");
  }
  if (!P.empty()) {
    if (triangles != mesh.triangle_count() || static_cast<int>(mesh.triangle_polygon.size()) != triangles)
      fail(what, "triangles do not match the polygons");
  }
  if (!mesh.face_group.empty()) {
    if (static_cast<int>(mesh.face_group.size()) != mesh.face_count()) fail(what, "face group count mismatch");
    for (int g : mesh.face_group)
      if (g < 0 || g >= static_cast<int>(mesh.groups.size())) fail(what, "face group out of range");
  }
}

TriangleMaterials triangle_materials(const Mesh& mesh) {
  TriangleMaterials out;
  out.of_triangle.assign(mesh.F.rows(), -1);
  if (mesh.face_group.empty()) return out;
  std::map<std::string, int> index;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const std::size_t face = mesh.polygons.empty() ? static_cast<std::size_t>(t) : mesh.triangle_polygon[t];
    const int group = face < mesh.face_group.size() ? mesh.face_group[face] : -1;
    if (group < 0 || mesh.groups[group].material.empty()) continue;
    const std::string& name = mesh.groups[group].material;
    const auto [it, fresh] = index.try_emplace(name, static_cast<int>(out.names.size()));
    if (fresh) out.names.push_back(name);
    out.of_triangle[t] = it->second;
  }
  return out;
}

Mesh make_mesh(Eigen::MatrixX3d V, Eigen::MatrixX3i F) {
  Mesh m;
  m.V = std::move(V);
  m.F = std::move(F);
  return m;
}

Eigen::MatrixX3i triangle_uv_corners(const Mesh& mesh) {
  Eigen::MatrixX3i uv = Eigen::MatrixX3i::Constant(mesh.F.rows(), 3, -1);
  const Polygons& P = mesh.polygons;
  if (P.empty() || !P.has_uvs() || mesh.UV.rows() == 0 ||
      static_cast<Eigen::Index>(mesh.triangle_polygon.size()) != mesh.F.rows())
    return uv;
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    const int p = mesh.triangle_polygon[t];
    for (int j = 0; j < 3; ++j)
      for (int c = P.offsets[p]; c < P.offsets[p + 1]; ++c)
        if (P.vertices[c] == mesh.F(t, j)) {
          uv(t, j) = P.uvs[c];
          break;
        }
  }
  return uv;
}

Mesh keep_triangles(const Mesh& mesh, const std::vector<bool>& keep) {
  assert(static_cast<int>(keep.size()) == mesh.triangle_count());
  Mesh out;
  out.V = mesh.V;
  out.UV = mesh.UV;
  out.N = mesh.N;
  out.C = mesh.C;
  out.groups = mesh.groups;
  out.material_libraries = mesh.material_libraries;
  const bool grouped = !mesh.face_group.empty();

  if (mesh.polygons.empty()) {
    int kept = 0;
    for (bool k : keep) kept += k;
    out.F.resize(kept, 3);
    int r = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
      if (!keep[t]) continue;
      out.F.row(r++) = mesh.F.row(t);
      if (grouped) out.face_group.push_back(mesh.face_group[t]);
    }
    return out;
  }

  const Polygons& P = mesh.polygons;
  Polygons& Q = out.polygons;
  const bool uvs = P.has_uvs(), normals = P.has_normals();
  auto add_corner = [&](int c) {
    Q.vertices.push_back(P.vertices[c]);
    if (uvs) Q.uvs.push_back(P.uvs[c]);
    if (normals) Q.normals.push_back(P.normals[c]);
  };
  int t = 0;
  for (int p = 0; p < P.count(); ++p) {
    const int n = P.size(p) - 2;
    bool all = true;
    for (int j = 0; j < n; ++j) all = all && keep[t + j];
    if (all) {
      for (int c = P.offsets[p]; c < P.offsets[p + 1]; ++c) add_corner(c);
      Q.offsets.push_back(static_cast<int>(Q.vertices.size()));
      if (grouped) out.face_group.push_back(mesh.face_group[p]);
    } else {
      for (int j = 0; j < n; ++j) {
        if (!keep[t + j]) continue;
        const int c0 = P.offsets[p];
        add_corner(c0);
        add_corner(c0 + j + 1);
        add_corner(c0 + j + 2);
        Q.offsets.push_back(static_cast<int>(Q.vertices.size()));
        if (grouped) out.face_group.push_back(mesh.face_group[p]);
      }
    }
    t += n;
  }
  triangulate_polygons(out);
  return out;
}

void reverse_triangles(Mesh& mesh, const std::vector<char>& turn) {
  assert(static_cast<int>(turn.size()) == mesh.triangle_count());
  for (int t = 0; t < mesh.triangle_count(); ++t)
    if (turn[t]) std::swap(mesh.F(t, 1), mesh.F(t, 2));
  if (mesh.polygons.empty()) return;
  const Polygons& P = mesh.polygons;
  Polygons Q;
  const bool uvs = P.has_uvs(), normals = P.has_normals();
  auto add_corner = [&](int c) {
    Q.vertices.push_back(P.vertices[c]);
    if (uvs) Q.uvs.push_back(P.uvs[c]);
    if (normals) Q.normals.push_back(P.normals[c]);
  };
  const bool grouped = !mesh.face_group.empty();
  std::vector<int> groups;
  int t = 0;
  for (int p = 0; p < P.count(); ++p) {
    const int n = P.size(p) - 2;
    bool any = false;
    for (int j = 0; j < n; ++j) any = any || turn[t + j];
    const int c0 = P.offsets[p];
    if (!any) {
      for (int c = c0; c < P.offsets[p + 1]; ++c) add_corner(c);
      Q.offsets.push_back(static_cast<int>(Q.vertices.size()));
      if (grouped) groups.push_back(mesh.face_group[p]);
    } else {
      for (int j = 0; j < n; ++j) {  // the fan's triangles in their order, each as its F row now runs
        add_corner(c0);
        add_corner(turn[t + j] ? c0 + j + 2 : c0 + j + 1);
        add_corner(turn[t + j] ? c0 + j + 1 : c0 + j + 2);
        Q.offsets.push_back(static_cast<int>(Q.vertices.size()));
        if (grouped) groups.push_back(mesh.face_group[p]);
      }
    }
    t += n;
  }
  mesh.polygons = std::move(Q);
  if (grouped) mesh.face_group = std::move(groups);
  triangulate_polygons(mesh);
}

void remap_vertices(Mesh& mesh, const std::vector<int>& old_to_new, Eigen::MatrixX3d new_V) {
  for (int t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      mesh.F(t, k) = old_to_new[mesh.F(t, k)];
      assert(mesh.F(t, k) >= 0 && mesh.F(t, k) < new_V.rows());
    }
  for (int& v : mesh.polygons.vertices) v = old_to_new[v];
  if (mesh.C.rows() > 0) {  // each new vertex takes the colour of the first old one mapped to it
    Eigen::MatrixX3d C(new_V.rows(), 3);
    std::vector<char> set(new_V.rows(), 0);
    for (std::size_t v = 0; v < old_to_new.size(); ++v)
      if (const int n = old_to_new[v]; n >= 0 && !set[n]) C.row(n) = mesh.C.row(static_cast<Eigen::Index>(v)), set[n] = 1;
    mesh.C = std::move(C);
  }
  mesh.V = std::move(new_V);
}

std::vector<int> remove_unreferenced_vertices(Mesh& mesh) {
  std::vector<int> old_to_new(mesh.vertex_count(), -1);
  for (int t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) old_to_new[mesh.F(t, k)] = 0;
  for (int v : mesh.polygons.vertices) old_to_new[v] = 0;
  int n = 0;
  for (int& m : old_to_new)
    if (m == 0) m = n++;
  Eigen::MatrixX3d V(n, 3);
  for (int v = 0; v < mesh.vertex_count(); ++v)
    if (old_to_new[v] >= 0) V.row(old_to_new[v]) = mesh.V.row(v);
  remap_vertices(mesh, old_to_new, std::move(V));
  return old_to_new;
}

}  // namespace fx
