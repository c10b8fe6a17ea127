// facexfer — landmarks as a plain CSV of `name,x,y,z`.
#pragma once

#include "core/landmarks.h"

#include <string>

namespace fx {

//! Reads rows `name,x,y,z` (a first row `name,x,y,z` is a header; `#` comments and blank lines
//! are skipped), coordinates in the file's frame and units. Throws IoError when unreadable,
//! ParseError naming the file and line for a row of another shape, a coordinate that is not a
//! finite number, or no row.
LandmarkSet read_landmarks_csv(const std::string& path);

}  // namespace fx
