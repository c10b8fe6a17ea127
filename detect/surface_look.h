// facexfer — a mesh's colour, decoded for the renderer: what detection sees on a textured scan.
#pragma once

#include "core/geometry/loop_subdivision.h"
#include "core/io/surface_colour.h"
#include "render/offscreen_renderer.h"

#include <string>
#include <vector>

namespace fx::detect {

struct SurfaceLookParams {
  //! px: textures larger than this on either side are shrunk to it (area averaging). A face fills
  //! about 250 px of a detection render: a 16k scan texture holds a hundred times what is drawn.
  int max_texture_size = 4096;
};

struct DecodedLook {
  render::SurfaceLook look;  //!< empty when nothing could be decoded and there are no vertex colours
  //! Images that could not be decoded (not an image format OpenCV reads), one line each naming
  //! the image: their triangles take the vertex colours or the albedo.
  std::vector<std::string> problems;
};

//! Decodes `colour`'s images (PNG, JPEG and the other formats OpenCV's imgcodecs reads) into the
//! renderer's form, with its texture coordinates and vertex colours. Never throws for an image
//! that does not decode: its triangles are drawn without it and it is named in `problems`.
DecodedLook decode_surface_look(const SurfaceColour& colour, const SurfaceLookParams& params = {});

//! `look` (of a mesh with triangles F) carried onto its Loop subdivision `s`: each new triangle
//! takes its parent's texture, with the parent's texture coordinates interpolated at the edge
//! midpoints; a new vertex takes the mean colour of the edge it splits.
render::SurfaceLook subdivided_look(const render::SurfaceLook& look, const Eigen::MatrixX3i& F, const Subdivision& s);

}  // namespace fx::detect
