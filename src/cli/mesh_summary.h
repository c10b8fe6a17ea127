// facexfer CLI — human and JSON summaries of a mesh and of what cleaning does to it.
#pragma once

#include "core/clean/clean_mesh.h"
#include "core/mesh.h"

#include <string>

namespace fx::cli {

//! Multi-line text for `facexfer info` / `facexfer clean`.
std::string summary_text(const std::string& path, const Mesh& mesh, const CleanResult& cleaned);

//! JSON document with the same content.
std::string summary_json(const std::string& path, const Mesh& mesh, const CleanResult& cleaned);

}  // namespace fx::cli
