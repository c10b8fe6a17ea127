// facexfer — a template: neutral mesh, expressions in its topology, skin mask and landmarks.
#pragma once

#include "core/landmarks.h"
#include "core/mesh.h"

#include <string>
#include <vector>

namespace fx::pipeline {

struct TemplateParams {
  bool load_expressions = true;
  //! Template landmarks: a file (vertex ids, JSON or .pp in the template's frame). Empty: the
  //! ICT layout's `../FaceXModel/vertex_indices.json` or `landmarks.json` in the template folder.
  std::string landmarks_file;
};

struct FaceTemplate {
  std::string dir;
  Mesh neutral;
  std::vector<std::string> expression_names;  //!< file stems, sorted
  std::vector<Mesh> expressions;              //!< same topology as `neutral`
  std::vector<char> skin;                     //!< per vertex: on the outer skin (what gets fitted)
  LandmarkSet landmarks;
  std::string landmarks_source;
};

//! Loads `dir/neutral.(obj|ply)` and `dir/expressions/*.(obj|ply)`. Every expression must have
//! the neutral's vertex count and faces: InvalidInputError naming the file otherwise. Throws
//! InvalidInputError when no template landmarks are found (pass landmarks_file).
FaceTemplate load_template(const std::string& dir, const TemplateParams& params = {});

}  // namespace fx::pipeline
