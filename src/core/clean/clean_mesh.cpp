#include "core/clean/clean_mesh.h"

#include "core/clean/connected_components.h"
#include "core/errors.h"

#include <numeric>

namespace fx {

namespace {

// Winds the pieces cleaning keeps (every piece when it keeps them all) consistently and outward.
void orient(Mesh& m, const Components& comps, CleanReport& rep, const CleanParams& params) {
  std::vector<char> kept(comps.count, 1);
  for (const Piece& p : rep.pieces) kept[p.component] = p.fate == PieceFate::Skin;
  const OrientResult o = orient_outward(m.V, m.F, comps, kept, params.orient_params);
  rep.turned_for_consistency = o.turned_for_consistency;
  rep.turned_outward = o.turned_outward;
  rep.pieces_turned_outward = o.pieces_turned_outward;
  if (o.turned_for_consistency + o.turned_outward > 0) reverse_triangles(m, o.turned);
}

}  // namespace

CleanResult clean_mesh(const Mesh& input, const CleanParams& params, const std::string& what) {
  CleanResult r;
  CleanReport& rep = r.report;
  rep.input_vertices = input.vertex_count();
  rep.input_triangles = input.triangle_count();

  Mesh m = input;
  std::vector<int> origin(m.vertex_count());
  std::iota(origin.begin(), origin.end(), 0);
  if (params.weld) {
    WeldResult w = weld_vertices(m.V, params.weld_params);
    rep.welded_vertices = w.merged;
    rep.weld_tolerance = w.tolerance;
    if (w.merged > 0) {
      remap_vertices(m, w.old_to_new, std::move(w.V));
      origin = std::move(w.new_to_old);
    }
  }

  std::vector<int> triangle_origin(m.triangle_count());
  std::iota(triangle_origin.begin(), triangle_origin.end(), 0);
  auto keep = [&](const std::vector<bool>& k) {
    std::vector<int> next;
    for (std::size_t t = 0; t < k.size(); ++t)
      if (k[t]) next.push_back(triangle_origin[t]);
    triangle_origin = std::move(next);
    m = keep_triangles(m, k);
  };

  DegenerateResult deg = degenerate_triangles(m.V, m.F, params.degenerate_params);
  if (deg.dropped() > 0) keep(deg.keep);
  deg.keep.clear();
  rep.degenerate = deg;

  const Components comps = connected_components(m.F, m.vertex_count(), params.connectivity);
  rep.components = comps.count;
  if (params.remove_pieces && comps.count > 0) {
    PieceResult pieces = classify_pieces(m.V, m.F, comps, params.piece_params);
    for (const Piece& p : pieces.pieces)
      if (p.fate != PieceFate::Skin) {
        ++rep.removed_piece_count;
        rep.removed_piece_triangles += p.triangles;
        rep.removed_piece_vertices += p.vertices;
        rep.removed_piece_area += p.area;
      }
    rep.pieces = std::move(pieces.pieces);
    if (params.orient) orient(m, comps, rep, params);
    if (rep.removed_piece_count > 0) keep(pieces.keep_triangle);
  } else if (params.orient && comps.count > 0) {
    orient(m, comps, rep, params);
  }

  const int before = m.vertex_count();
  const std::vector<int> old_to_new = remove_unreferenced_vertices(m);
  rep.unreferenced_vertices = before - m.vertex_count();
  r.vertex_origin.resize(m.vertex_count());
  for (int v = 0; v < before; ++v)
    if (old_to_new[v] >= 0) r.vertex_origin[old_to_new[v]] = origin[v];
  // Pieces count vertices of the welded mesh; that is what the report describes.
  if (m.triangle_count() == 0)
    throw InvalidInputError(what + ": no usable triangles left after cleaning (" + std::to_string(rep.input_triangles) +
                            " in the input)");
  rep.output_vertices = m.vertex_count();
  rep.output_triangles = m.triangle_count();
  r.triangle_origin = std::move(triangle_origin);
  r.mesh = std::move(m);
  return r;
}

}  // namespace fx
