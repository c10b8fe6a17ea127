// facexfer — where facexfer finds the data it does not ship (the ICT-FaceKit template).
#pragma once

#include <filesystem>
#include <optional>

namespace fx {

//! The shared data folder holding `ict-facekit/`: $FACEXFER_DATA if set, else the first
//! `../shared/data` found from the working directory or from the folders above the executable.
std::optional<std::filesystem::path> find_shared_data_dir();

//! `<shared data>/ict-facekit/template` when it exists (the default `--template`).
std::optional<std::filesystem::path> find_default_template();

}  // namespace fx
