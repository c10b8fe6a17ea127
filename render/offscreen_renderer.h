// facexfer — offscreen rendering with OSMesa (no display, no GPU).
#pragma once

#include "render/camera.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace fx::render {

//! An RGB image a surface is painted with, decoded (8 bits per channel, top row first).
struct TextureImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  //!< 3 bytes per pixel, `width × height`
};

//! What a surface looks like beyond its shape: colour images mapped through texture coordinates
//! (a photogrammetry scan's texture) and colours per vertex. Indexed like the renderer's mesh.
struct SurfaceLook {
  std::vector<TextureImage> textures;
  //! Per triangle: index into `textures`, or -1 (painted with the vertex colour or the albedo).
  std::vector<int> triangle_texture;
  //! Per triangle corner, row 3t + k for corner k of triangle t: texture coordinates with v up
  //! (OBJ's convention: (0, 0) is the image's bottom-left corner). Empty without textures.
  Eigen::MatrixX2f corner_uv;
  //! Per vertex, RGB 0..1, for triangles without a texture; empty: the albedo.
  Eigen::MatrixX3f vertex_colour;
  bool empty() const { return textures.empty() && vertex_colour.rows() == 0; }
};

struct RenderParams {
  //! Skin-like diffuse colour and a dark grey background: untextured renders that 2D face
  //! detectors recognise (see ../shared/docs/field-notes.md).
  //! RGB, 0..1.
  Eigen::Vector3f albedo{0.9f, 0.75f, 0.65f};
  //! Per vertex of the renderer's mesh, RGB 0..1, instead of `albedo` (e.g. a template's
  //! material colours); null: `albedo` everywhere. Must outlive the render() call.
  const Eigen::MatrixX3f* vertex_albedo = nullptr;
  //! Textures and colours of the renderer's mesh (checked against it), instead of `albedo` and
  //! `vertex_albedo`; null: the mesh is drawn untextured. Must outlive the render() call.
  const SurfaceLook* look = nullptr;
  //! With `look`: how much the lights shade a painted surface. A photograph's texture already
  //! holds the light it was taken in; lit fully it reads as a relief of double shading, unlit it
  //! loses the shape. 0: the colours as they are, 1: lit like the untextured surface.
  float look_shading = 0.4f;
  //! RGB, 0..1.
  Eigen::Vector3f background{0.25f, 0.25f, 0.25f};
  //! Lights in camera space (x right, y up, z towards the viewer), directions towards the light
  //! (any length: normalised).
  Eigen::Vector3f key_direction{-0.35f, 0.45f, 1.0f};
  //! Diffuse weight of the key light.
  float key_intensity = 0.75f;
  Eigen::Vector3f fill_direction{0.6f, -0.1f, 1.0f};
  //! Diffuse weight of the fill light.
  float fill_intensity = 0.25f;
  //! Light added whatever the normal.
  float ambient = 0.12f;
  float specular = 0.08f;  //!< Blinn highlight strength (a little sheen helps creases read)
  bool shaded = true;      //!< produce the colour image
  //! Produce the triangle-id and depth images (a second pass and an exact ray per pixel); off for
  //! views that only a 2D detector looks at.
  bool ids = true;
  //! With ids: also the exact depth image (a ray per pixel: most of the id pass's cost); off for
  //! pictures that only need to know which triangle a pixel shows.
  bool depth = true;
};

//! What one render produces. Images are row-major with the top row first, `width × height`.
struct Render {
  //! The camera it was rendered with.
  Camera camera;
  //! Image size in pixels (the camera's).
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  //!< 3 bytes per pixel (empty when !shaded)
  std::vector<int> triangle;      //!< triangle id under each pixel centre, -1 for background (empty when !ids)
  //! Distance along the camera's forward axis to the surface at the pixel centre (world
  //! units), exact (ray/triangle in double precision); +inf for background (empty without
  //! RenderParams::depth).
  std::vector<float> depth;

  //! Pixel (x, y)'s entries; preconditions: the id pass ran, 0 ≤ x < width, 0 ≤ y < height.
  int triangle_at(int x, int y) const { return triangle[static_cast<std::size_t>(y) * width + x]; }
  float depth_at(int x, int y) const { return depth[static_cast<std::size_t>(y) * width + x]; }
};

//! A point on the mesh surface.
struct SurfacePoint {
  int triangle = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  //!< weights of corners 0, 1, 2
  //! World (mesh) coordinates.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

//! Renders one mesh from any number of cameras. Owns nothing heavier than the mesh arrays: the
//! OSMesa context is created once per thread and shared by every renderer on that thread, so a
//! renderer must be used on the thread that created it. Throws RenderError when OSMesa fails.
class OffscreenRenderer {
public:
  //! Copies V and F and computes vertex normals; no OpenGL yet. Precondition: F indexes rows of V.
  OffscreenRenderer(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  //! One render of `camera.width` × `camera.height` px: the colour image when params.shaded,
  //! the triangle-id and depth images when params.ids. Throws RenderError when the thread's OSMesa
  //! context cannot be created or made current, a shader fails, OpenGL reports an error,
  //! params.vertex_albedo does not have one row per vertex, or params.look does not fit the mesh
  //! (a triangle_texture entry or corner_uv row per triangle, vertex_colour rows per vertex, a
  //! texture index out of range or an empty texture).
  Render render(const Camera& camera, const RenderParams& params = {}) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! The surface point seen at image position (x, y) (pixels, subpixel allowed): the camera ray
//! intersected with the triangle under that pixel (or a neighbouring pixel's, when the ray
//! crosses an edge there). nullopt over background or outside the image. Preconditions: `render`
//! has its id image (RenderParams::ids) and was made from this V and F.
std::optional<SurfacePoint> back_project(const Render& render, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                         double x, double y);

}  // namespace fx::render
