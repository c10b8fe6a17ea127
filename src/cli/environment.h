// facexfer CLI — what the command line takes from the environment and the file system around it:
// where the data it does not ship is, and where to cache. The library reads no environment.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace fx::cli {

//! The shared data folder holding `ict-facekit/`: $FACEXFER_DATA if set, else the first
//! `../shared/data` found from the working directory or from the folders above the executable.
std::optional<std::filesystem::path> find_shared_data_dir();

//! `<shared data>/ict-facekit/template` when it exists (the default `--template`).
std::optional<std::filesystem::path> find_default_template();

//! `dir`, or the default ICT-FaceKit template (IoError when not found).
std::string template_or_default(const std::string& dir);

//! `mesh`, or the default template's neutral (IoError when not found).
std::string mesh_or_default(const std::string& mesh);

//! The template-landmark cache: `dir` when given, else $FACEXFER_CACHE, else
//! $XDG_CACHE_HOME/facexfer, else $HOME/.cache/facexfer; empty when none can be determined.
std::string cache_dir_or_default(const std::string& dir);

}  // namespace fx::cli
