// facexfer — landmark files: facexfer JSON, MeshLab picked points (.pp), vertex-index maps, and
// (core/io/ljson_io, core/io/landmark_csv) menpo's LJSON and name,x,y,z CSV.
#pragma once

#include "core/landmarks.h"
#include "core/mesh.h"

#include <string>

namespace fx {

//! Reads `{"landmarks": {"nose_tip": [x,y,z], ...}}` where a value may instead be
//! `{"xyz": [x,y,z], "triangle": t, "barycentric": [a,b,c], "confidence": c}`; a bare object
//! of names at the top level is accepted too. Coordinates are in the file's frame and units.
//! Throws IoError when the file cannot be read, ParseError naming the file and problem (invalid
//! JSON, a value of the wrong form, a non-finite coordinate, no landmarks).
LandmarkSet read_landmarks_json(const std::string& path);

//! Writes the JSON form above (objects with every known field), atomically. Throws IoError.
void write_landmarks_json(const LandmarkSet& set, const std::string& path);

//! Reads a MeshLab PickedPoints file: `<point x= y= z= name= active=/>`; inactive points skipped.
//! Throws IoError when unreadable, ParseError when it has no <PickedPoints>, an unterminated or
//! non-numeric/non-finite point, or no active point.
LandmarkSet read_picked_points(const std::string& path);

//! Reads landmark *vertex ids* from a JSON file: ICT's `vertex_indices.json`
//! (`idx_to_landmark_verts`: 68 ids in iBUG order) or `{"landmarks": {"name": vertex_id}}`,
//! and places each on `mesh` (xyz of the vertex, its lowest-numbered triangle with weight 1).
//! Throws IoError when unreadable, ParseError when malformed (not 68 ICT ids, an id that is not
//! an integer), InvalidInputError for an id outside `mesh`'s vertices.
LandmarkSet read_vertex_landmarks(const std::string& path, const Mesh& mesh);

//! Reads any of the above by content/extension: .pp → picked points; .csv → name,x,y,z;
//! .ljson, or JSON with menpo's `groups` / `landmarks.points` → LJSON; JSON with vertex ids (ICT
//! file or integer values) → needs `mesh`; otherwise coordinates. Throws what those readers
//! throw, and InvalidInputError for vertex ids without a `mesh`.
LandmarkSet read_landmarks(const std::string& path, const Mesh* mesh = nullptr);

}  // namespace fx
