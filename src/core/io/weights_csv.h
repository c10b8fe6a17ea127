// facexfer — animation sequences of blendshape weights.
#pragma once

#include "core/io/gltf_io.h"

#include <string>
#include <vector>

namespace fx {

//! Reads a weights file: CSV rows `frame,name,weight` (a header row `frame,name,weight` is
//! optional; `#` starts a comment). Frames are integers ≥ 0 at `fps` frames per second; every frame
//! from 0 to the last one named is in the result, with weight 0 for expressions a frame does not
//! name. The animation is named after the file's stem. Throws IoError when the file cannot be
//! read, ParseError (file and line) on a malformed row (not 3 fields, a frame that is not an
//! integer ≥ 0, a weight that is not a finite number), an expression not in `names`, or no row;
//! InvalidInputError when `fps` ≤ 0.
MorphAnimation read_weights_csv(const std::string& path, const std::vector<std::string>& names, double fps = 30);

//! A preview sequence: each expression in turn rises from 0 to 1 and falls back over
//! `frames_per_expression` frames, at `fps`; #names × frames_per_expression + 1 frames in all
//! (the last at rest). Throws InvalidInputError when frames_per_expression < 2 or `fps` ≤ 0.
MorphAnimation expression_sweep(const std::vector<std::string>& names, int frames_per_expression, double fps = 30);

}  // namespace fx
