// facexfer — landmark files: facexfer JSON, MeshLab picked points (.pp), vertex-index maps.
#pragma once

#include "core/landmarks.h"
#include "core/mesh.h"

#include <string>

namespace fx {

//! Reads `{"landmarks": {"nose_tip": [x,y,z], ...}}` where a value may instead be
//! `{"xyz": [x,y,z], "triangle": t, "barycentric": [a,b,c], "confidence": c}`; a bare object
//! of names at the top level is accepted too. Throws ParseError naming the file and problem.
LandmarkSet read_landmarks_json(const std::string& path);

//! Writes the JSON form above (objects with every known field), atomically.
void write_landmarks_json(const LandmarkSet& set, const std::string& path);

//! Reads a MeshLab PickedPoints file: `<point x= y= z= name= active=/>`; inactive points skipped.
LandmarkSet read_picked_points(const std::string& path);

//! Reads landmark *vertex ids* from a JSON file: ICT's `vertex_indices.json`
//! (`idx_to_landmark_verts`: 68 ids in iBUG order) or `{"landmarks": {"name": vertex_id}}`,
//! and places them on `mesh`. Throws ParseError / InvalidInputError for ids out of range.
LandmarkSet read_vertex_landmarks(const std::string& path, const Mesh& mesh);

//! Reads any of the above by content/extension: .pp → picked points; JSON with vertex ids (ICT
//! file or integer values) → needs `mesh`; otherwise coordinates.
LandmarkSet read_landmarks(const std::string& path, const Mesh* mesh = nullptr);

}  // namespace fx
