// facexfer — the target preprocessing stage: weld, drop degenerate faces, keep the outer skin.
#pragma once

#include "core/clean/degenerate_triangles.h"
#include "core/clean/inner_pieces.h"
#include "core/clean/orient_faces.h"
#include "core/clean/weld_vertices.h"
#include "core/mesh.h"

#include <vector>

namespace fx {

struct CleanParams {
  bool weld = true;           //!< merge coincident vertices first (polygon soup → mesh)
  bool remove_pieces = true;  //!< drop components that are not outer skin
  //! Wind every kept piece consistently and outward (orient_outward): a scan exported inward, or
  //! a soup half of whose triangles are turned, is fitted like any other.
  bool orient = true;
  //! How components are told apart. ManifoldEdge separates pieces that only touch the skin
  //! (after welding, lashes and eye shells share rim vertices with the eyelids).
  Connectivity connectivity = Connectivity::ManifoldEdge;
  //! Tolerance of the weld (used when `weld`).
  WeldParams weld_params;
  //! What counts as a triangle without area.
  DegenerateParams degenerate_params;
  //! Size and openness tests (used when `remove_pieces`).
  PieceParams piece_params;
  //! The outward test of open pieces (used when `orient`).
  OrientParams orient_params;
};

struct CleanReport {
  //! Counts of the mesh given (triangles: its fan triangulation).
  int input_vertices = 0;
  int input_triangles = 0;
  int welded_vertices = 0;      //!< vertices merged into a coincident one
  double weld_tolerance = 0;    //!< absolute, in mesh units
  DegenerateResult degenerate;  //!< counts of dropped triangles (keep vector cleared)
  int components = 0;           //!< after welding and degenerate removal
  std::vector<Piece> pieces;    //!< every component with its fate, largest first
  //! Removed pieces (fate not Skin): how many, their triangles, their vertices (of the welded
  //! mesh) and their area (squared mesh units).
  int removed_piece_count = 0;
  int removed_piece_triangles = 0;
  int removed_piece_vertices = 0;
  double removed_piece_area = 0;
  //! Kept triangles whose winding was reversed: to agree with their neighbours, and as whole
  //! pieces wound inward (OrientResult); pieces_turned_outward counts those pieces.
  int turned_for_consistency = 0;
  int turned_outward = 0;
  int pieces_turned_outward = 0;
  int unreferenced_vertices = 0;  //!< vertices no kept triangle uses, dropped at the end
  //! Counts of CleanResult::mesh.
  int output_vertices = 0;
  int output_triangles = 0;
};

struct CleanResult {
  Mesh mesh;                         //!< the surface to fit (polygons kept where whole)
  std::vector<int> vertex_origin;    //!< per output vertex: its (lowest) input vertex id
  std::vector<int> triangle_origin;  //!< per output triangle: its input triangle id
  //! What each step found and removed.
  CleanReport report;
};

//! Cleans a target mesh for fitting: weld, drop degenerate triangles, drop pieces that are not
//! outer skin, drop unreferenced vertices (see CleanParams). Returns the cleaned mesh, the maps
//! back to `input` and the report; vertex and triangle order are otherwise kept. Precondition:
//! `input.F` indexes rows of `input.V`. `what` names the mesh in errors. Throws InvalidInputError
//! naming `what` when no triangle survives.
CleanResult clean_mesh(const Mesh& input, const CleanParams& params = {}, const std::string& what = "mesh");

}  // namespace fx
