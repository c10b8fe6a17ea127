// facexfer — menpo's LJSON landmark files (https://www.menpo.org/: the format of menpo's tools
// and of the landmarked face sets made with them).
#pragma once

#include "core/landmarks.h"

#include <string>

namespace fx {

//! Reads menpo's LJSON: version 3 (`{"version": 3, "groups": {"<group>": {"landmarks": {"points":
//! [[x, y, z], …], "connectivity": […]}, "labels": [{"label": …, "mask": [i, …]}, …]}}}`) or
//! version 2 (`landmarks` and `labels` at the top level). Of several groups the first with 68
//! points, else the first. 68 points are the iBUG 68 in order and take facexfer's names
//! (ibug_name); other counts are named `<label>_<i>` (i: the point's place in its label's mask)
//! or `<group>_<index>`. Points written as null (menpo's missing points) are left out. Throws
//! IoError when unreadable, ParseError naming the file for invalid JSON, no group, 2D points
//! (image landmarks), a malformed point or mask, or no point left.
LandmarkSet read_ljson(const std::string& path);

//! read_ljson on a file's text already read (`path` names it in errors).
LandmarkSet parse_ljson(const std::string& text, const std::string& path);

//! True when the parsed text of `path` is LJSON rather than facexfer's own JSON: it has `groups`,
//! or `landmarks.points` as an array.
bool is_ljson_text(const std::string& text);

//! Writes `set` as LJSON version 3, one group "facexfer", atomically. A set of iBUG points is
//! written as the 68 in iBUG order (null where a point is missing) with menpo's face_ibug_68
//! labels (jaw, left_eyebrow, right_eyebrow, nose, left_eye, right_eye, mouth); any other set in
//! its order, under one label "all". Throws IoError.
void write_ljson(const LandmarkSet& set, const std::string& path);

}  // namespace fx
