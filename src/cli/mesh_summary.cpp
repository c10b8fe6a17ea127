#include "cli/mesh_summary.h"

#include "core/geometry/boundary_loops.h"
#include "core/geometry/bounding_box.h"
#include "core/geometry/measures.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>

namespace fx::cli {

namespace {
using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json mesh_json(const Mesh& m) {
  const BoundingBox box = bounding_box(m.V);
  const EdgeTopology topo = edge_topology(m.F);
  const auto loops = boundary_loops(m.F);
  json j = {{"vertices", m.vertex_count()},
            {"faces", m.face_count()},
            {"triangles", m.triangle_count()},
            {"uvs", m.UV.rows()},
            {"normals", m.N.rows()},
            {"groups", m.groups.size()},
            {"area", surface_area(m.V, m.F)},
            {"bbox", {{"min", vec(box.min)}, {"max", vec(box.max)}, {"diagonal", box.diagonal()}}},
            {"boundary_edges", topo.boundary_edges},
            {"non_manifold_edges", topo.non_manifold_edges},
            {"boundary_loops", loops.size()}};
  return j;
}

json clean_json(const CleanResult& c) {
  const CleanReport& r = c.report;
  json pieces = json::array();
  for (const Piece& p : r.pieces)
    pieces.push_back({{"vertices", p.vertices},
                      {"triangles", p.triangles},
                      {"area", p.area},
                      {"area_fraction", p.area_fraction},
                      {"centroid", vec(p.centroid)},
                      {"openness", p.openness},
                      {"fate", to_string(p.fate)}});
  return {{"welded_vertices", r.welded_vertices},
          {"weld_tolerance", r.weld_tolerance},
          {"dropped_triangles",
           {{"repeated_vertex", r.degenerate.repeated_vertex},
            {"zero_area", r.degenerate.zero_area},
            {"non_finite", r.degenerate.non_finite},
            {"duplicate", r.degenerate.duplicate}}},
          {"components", r.components},
          {"removed_pieces",
           {{"count", r.removed_piece_count},
            {"triangles", r.removed_piece_triangles},
            {"vertices", r.removed_piece_vertices},
            {"area", r.removed_piece_area}}},
          {"pieces", pieces},
          {"winding",
           {{"turned_for_consistency", r.turned_for_consistency},
            {"turned_outward", r.turned_outward},
            {"pieces_turned_outward", r.pieces_turned_outward}}},
          {"unreferenced_vertices", r.unreferenced_vertices},
          {"kept", {{"vertices", r.output_vertices}, {"triangles", r.output_triangles}}}};
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
}  // namespace

std::string summary_json(const std::string& path, const Mesh& mesh, const CleanResult& cleaned) {
  json j = {{"file", path}, {"mesh", mesh_json(mesh)}, {"clean", clean_json(cleaned)}};
  return j.dump(2) + "\n";
}

std::string summary_text(const std::string& path, const Mesh& mesh, const CleanResult& cleaned) {
  std::ostringstream o;
  const BoundingBox box = bounding_box(mesh.V);
  const EdgeTopology topo = edge_topology(mesh.F);
  const CleanReport& r = cleaned.report;
  o << path << "\n";
  o << "  vertices " << mesh.vertex_count() << ", faces " << mesh.face_count() << " (" << mesh.triangle_count()
    << " triangles), uvs " << mesh.UV.rows() << ", groups " << mesh.groups.size() << "\n";
  o << "  bbox min (" << box.min.transpose() << ") max (" << box.max.transpose() << "), diagonal " << box.diagonal() << "\n";
  o << "  edges: " << topo.boundary_edges << " boundary, " << topo.non_manifold_edges << " non-manifold; "
    << boundary_loops(mesh.F).size() << " boundary loops\n";
  o << "  cleaning: welded " << r.welded_vertices << " vertices (tolerance " << fmt("%.3g", r.weld_tolerance)
    << "), dropped " << r.degenerate.dropped() << " triangles (repeated vertex " << r.degenerate.repeated_vertex
    << ", zero area " << r.degenerate.zero_area << ", non-finite " << r.degenerate.non_finite << ", duplicate "
    << r.degenerate.duplicate << ")\n";
  o << "  components: " << r.components << "; removed " << r.removed_piece_count << " pieces (" << r.removed_piece_vertices
    << " vertices, " << r.removed_piece_triangles << " triangles, area " << fmt("%.4g", r.removed_piece_area) << ")\n";
  int shown = 0;
  for (const Piece& p : r.pieces) {
    if (++shown > 12) {
      o << "    ... " << r.pieces.size() - 12 << " more\n";
      break;
    }
    o << "    " << to_string(p.fate) << ": " << p.vertices << " vertices, " << p.triangles << " triangles, area "
      << fmt("%.4g", p.area) << " (" << fmt("%.2f", 100 * p.area_fraction) << " %), centroid (" << p.centroid.transpose()
      << ")";
    if (p.openness >= 0) o << ", openness " << fmt("%.2f", p.openness);
    o << "\n";
  }
  o << "  winding: " << r.turned_for_consistency << " triangles turned to agree with their neighbours, "
    << r.pieces_turned_outward << " pieces (" << r.turned_outward << " triangles) turned outward\n";
  o << "  kept: " << r.output_vertices << " vertices, " << r.output_triangles << " triangles\n";
  return o.str();
}

}  // namespace fx::cli
