// facexfer — triangle-id z-buffers drawn on the CPU: which triangle is in front at each pixel
// centre of a camera, and how far away, exactly (double precision) and fast for meshes whose
// triangles cover a pixel or a few (OSMesa's llvmpipe spends about 150 ns setting up each).
#pragma once

#include "render/camera.h"

#include <Eigen/Core>

#include <vector>

namespace fx::render {

//! A vertex on a camera's image: pixel x, pixel y (down), and `key`, what depths are compared and
//! interpolated by, linear over a triangle's image: the depth along the view itself
//! (orthographic) or −1/depth (perspective). Smaller is nearer in both.
struct ScreenVertex {
  double x = 0, y = 0, key = 0;
};

//! Every row of V on `camera`'s image.
std::vector<ScreenVertex> project_vertices(const Eigen::MatrixX3d& V, const Camera& camera);

//! The depth along the camera's view (world units) of a key (ScreenVertex::key).
double depth_of_key(double key, const Camera& camera);

//! Per pixel (row by row from the top): the front-most triangle (row of the drawn F, −1 for none)
//! and its key (ScreenVertex::key; +∞ for none).
struct ZBuffer {
  int width = 0, height = 0;
  std::vector<int> ids;
  std::vector<double> keys;
};

//! Draws every row of F (corners indexing `P`, as project_vertices gave them for `camera`):
//! a pixel is a triangle's when its centre lies inside it or on an edge and between the camera's
//! near and far planes; the nearer triangle wins it, of equal depths the lower row, so that the
//! result does not depend on the order of drawing. In perspective, a triangle with a corner
//! behind the near plane is left out (the cameras here frame a head in front of them).
ZBuffer draw_zbuffer(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const Camera& camera);

//! Per tile of kTile × kTile px (row by row, `columns` × `rows`): the triangles (rows of F,
//! ascending) whose box meets it: tile k's are triangles[start[k]] … triangles[start[k + 1] − 1].
constexpr int kTile = 16;
struct TriangleTiles {
  int columns = 0, rows = 0;
  std::vector<int> start;
  std::vector<int> triangles;
};

//! Bins the listed rows of F (ascending) by the tiles of a `width` × `height` image their
//! projected boxes, grown by `margin` px, meet.
TriangleTiles bin_triangles(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const std::vector<int>& rows,
                            double margin, int width, int height);

//! draw_zbuffer's ids for a shape that moved part of a baseline drawing: `baseline` the ids of a
//! drawing of F from `camera` and `bins` its tiles (bin_triangles over all rows, with a margin
//! as large as any still triangle's corner moved since), `moving` per row of F whether a corner
//! moved. Only tiles that a moving triangle covers now or was in front in then are drawn again;
//! in them the moving triangles, the still ones in front then, and of the other still ones
//! those not wholly behind all that (the back of a head, behind its face). The result is
//! draw_zbuffer's whenever the still triangles did not move at all.
std::vector<int> redraw_moving(const std::vector<ScreenVertex>& P, const Eigen::MatrixX3i& F, const Camera& camera,
                               const std::vector<int>& baseline, const TriangleTiles& bins, const std::vector<char>& moving);

}  // namespace fx::render
