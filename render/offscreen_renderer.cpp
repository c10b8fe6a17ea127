#include "render/offscreen_renderer.h"

#include "core/errors.h"
#include "core/geometry/measures.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace fx::render {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 albedo;  // per vertex, or one constant value (RenderParams)
layout(location = 3) in vec2 uv;      // texture coordinates (SurfaceLook), v down the image
uniform mat4 mvp;
uniform mat3 view_rotation;
out vec3 camera_normal;
out vec3 surface_albedo;
out vec2 surface_uv;
void main() {
  camera_normal = view_rotation * normal;
  surface_albedo = albedo;
  surface_uv = uv;
  gl_Position = mvp * vec4(position, 1.0);
})";

// `shading` 1 lights the surface fully; below 1 a painted surface keeps more of its own colours
// (RenderParams::look_shading). With shading 1 and no image this is the plain lit surface.
const char* kShadedFragment = R"(#version 330 core
in vec3 camera_normal;
in vec3 surface_albedo;
in vec2 surface_uv;
uniform vec3 key_direction;
uniform vec3 fill_direction;
uniform float key_intensity, fill_intensity, ambient, specular, shading;
uniform int use_image;
uniform sampler2D image;
out vec4 color;
void main() {
  vec3 n = normalize(camera_normal);
  if (n.z < 0.0) n = -n;  // two-sided: inner walls seen through openings are lit too
  float d = key_intensity * max(dot(n, key_direction), 0.0) +
            fill_intensity * max(dot(n, fill_direction), 0.0) + ambient;
  vec3 h = normalize(key_direction + vec3(0.0, 0.0, 1.0));
  float s = specular * pow(max(dot(n, h), 0.0), 24.0);
  vec3 a = surface_albedo;
  if (use_image == 1) a *= texture(image, surface_uv).rgb;
  color = vec4(min(a * mix(1.0, d, shading) + vec3(s * shading), vec3(1.0)), 1.0);
})";

// The triangle id + 1 in the four 8-bit channels (exact: no dithering, no blending).
const char* kIdFragment = R"(#version 330 core
out vec4 color;
void main() {
  uint id = uint(gl_PrimitiveID) + 1u;
  color = vec4(float(id & 255u), float((id >> 8) & 255u), float((id >> 16) & 255u),
               float((id >> 24) & 255u)) / 255.0;
})";

GLuint compile(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw RenderError(std::string("render: shader compilation failed: ") + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  glAttachShader(p, compile(GL_VERTEX_SHADER, vs));
  glAttachShader(p, compile(GL_FRAGMENT_SHADER, fs));
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw RenderError(std::string("render: shader link failed: ") + log);
  }
  return p;
}

// One OSMesa context per thread, created on first use and kept for the thread's lifetime.
struct ThreadContext {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
  int width = 0, height = 0;
  GLuint shaded = 0, ids = 0;

  ThreadContext() {
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!context) throw RenderError("render: OSMesaCreateContextExt failed (is libosmesa6 installed?)");
  }
  ~ThreadContext() {
    if (context) OSMesaDestroyContext(context);
  }
  void make_current(int w, int h) {
    if (w != width || h != height || buffer.empty()) {
      buffer.assign(static_cast<std::size_t>(w) * h * 4, 0);
      width = w, height = h;
    }
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw RenderError("render: OSMesaMakeCurrent failed for " + std::to_string(w) + "x" + std::to_string(h));
    if (!shaded) {
      shaded = link(kVertexShader, kShadedFragment);
      ids = link(kVertexShader, kIdFragment);
    }
  }
};

ThreadContext& thread_context() {
  thread_local ThreadContext ctx;
  return ctx;
}

Eigen::Matrix3f to_float3(const Eigen::Matrix3d& m) { return m.cast<float>(); }

}  // namespace

struct OffscreenRenderer::Impl {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d normals;
};

OffscreenRenderer::OffscreenRenderer(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F)
    : impl_(std::make_unique<Impl>()) {
  impl_->V = V;
  impl_->F = F;
  impl_->normals = vertex_normals(V, F);
}

OffscreenRenderer::~OffscreenRenderer() = default;

namespace {

using RowMatrix3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrix2f = Eigen::Matrix<float, Eigen::Dynamic, 2, Eigen::RowMajor>;

// The arrays one draw reads: per vertex (indexed by `indices`) or, for a painted surface, per
// triangle corner (drawn in runs of triangles that share a texture).
struct Geometry {
  RowMatrix3f positions, normals, albedo;  // albedo empty: one constant value
  RowMatrix2f uv;                          // empty: none
  std::vector<GLuint> indices;             // empty: consecutive corners
  struct Run {
    int texture = -1;  // into the SurfaceLook's textures, -1 none
    GLint first = 0;
    GLsizei count = 0;
  };
  std::vector<Run> runs;  // with indices: one run over all of them

  void bind(const Eigen::Vector3f& constant_albedo) const {
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, positions.data());
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, normals.data());
    if (albedo.rows() > 0) {
      glEnableVertexAttribArray(2);
      glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 0, albedo.data());
    } else {
      glDisableVertexAttribArray(2);
      glVertexAttrib3fv(2, constant_albedo.data());
    }
    if (uv.rows() > 0) {
      glEnableVertexAttribArray(3);
      glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 0, uv.data());
    } else {
      glDisableVertexAttribArray(3);
      glVertexAttrib2f(3, 0.f, 0.f);
    }
  }
  void draw_run(const Run& run) const {
    if (indices.empty())
      glDrawArrays(GL_TRIANGLES, run.first, run.count);
    else
      glDrawElements(GL_TRIANGLES, run.count, GL_UNSIGNED_INT, indices.data() + run.first);
  }
  static void unbind() {
    for (GLuint a = 0; a < 4; ++a) glDisableVertexAttribArray(a);
  }
};

// Checks that `look` fits a mesh of nv vertices and nf triangles (RenderError otherwise).
void check_look(const SurfaceLook& look, Eigen::Index nv, Eigen::Index nf) {
  auto fail = [](const std::string& what) { throw RenderError("render: the surface look " + what); };
  if (look.vertex_colour.rows() != 0 && look.vertex_colour.rows() != nv)
    fail("has " + std::to_string(look.vertex_colour.rows()) + " vertex colours for " + std::to_string(nv) + " vertices");
  if (look.textures.empty()) return;
  if (static_cast<Eigen::Index>(look.triangle_texture.size()) != nf || look.corner_uv.rows() != 3 * nf)
    fail("does not give every triangle a texture entry and three texture coordinates");
  for (int t : look.triangle_texture)
    if (t < -1 || t >= static_cast<int>(look.textures.size())) fail("names texture " + std::to_string(t));
  for (const TextureImage& image : look.textures)
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
      fail("has an empty or truncated texture");
}

// Corner arrays of a painted surface: triangles sorted into runs by texture (stable, so each run
// keeps the triangles' order), v turned to run down the image as it is uploaded.
Geometry painted_geometry(const RowMatrix3f& P, const RowMatrix3f& N, const Eigen::MatrixX3i& F, const SurfaceLook& look,
                          const Eigen::Vector3f& constant_albedo) {
  const auto nf = static_cast<int>(F.rows());
  std::vector<int> order(nf);
  for (int t = 0; t < nf; ++t) order[t] = t;
  auto texture_of = [&](int t) { return look.textures.empty() ? -1 : look.triangle_texture[t]; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return texture_of(a) < texture_of(b); });
  Geometry g;
  const Eigen::Index corners = 3 * static_cast<Eigen::Index>(nf);
  g.positions.resize(corners, 3);
  g.normals.resize(corners, 3);
  g.albedo.resize(corners, 3);
  g.uv = RowMatrix2f::Zero(corners, 2);
  for (int i = 0; i < nf; ++i) {
    const int t = order[i];
    if (g.runs.empty() || g.runs.back().texture != texture_of(t)) g.runs.push_back({texture_of(t), 3 * i, 0});
    g.runs.back().count += 3;
    for (int k = 0; k < 3; ++k) {
      const int v = F(t, k), row = 3 * i + k;
      g.positions.row(row) = P.row(v);
      g.normals.row(row) = N.row(v);
      // A texture's colour is multiplied in the shader: its triangles get white.
      g.albedo.row(row) = texture_of(t) >= 0              ? Eigen::RowVector3f::Ones()
                          : look.vertex_colour.rows() > 0 ? Eigen::RowVector3f(look.vertex_colour.row(v))
                                                          : Eigen::RowVector3f(constant_albedo.transpose());
      if (texture_of(t) >= 0) g.uv.row(row) << look.corner_uv(3 * t + k, 0), 1.f - look.corner_uv(3 * t + k, 1);
    }
  }
  return g;
}

// A texture as OpenGL takes it: halved (2×2 box filter) until it fits the largest size the
// implementation takes, so that a scan's 16k texture still draws.
TextureImage fitting_texture(const TextureImage& image, int max_size) {
  TextureImage t = image;
  while (t.width > max_size || t.height > max_size) {
    TextureImage h;
    h.width = std::max(1, t.width / 2), h.height = std::max(1, t.height / 2);
    h.rgb.resize(static_cast<std::size_t>(h.width) * h.height * 3);
    for (int y = 0; y < h.height; ++y)
      for (int x = 0; x < h.width; ++x)
        for (int c = 0; c < 3; ++c) {
          int sum = 0;
          for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) {
              const int sx = std::min(2 * x + dx, t.width - 1), sy = std::min(2 * y + dy, t.height - 1);
              sum += t.rgb[(static_cast<std::size_t>(sy) * t.width + sx) * 3 + c];
            }
          h.rgb[(static_cast<std::size_t>(y) * h.width + x) * 3 + c] = static_cast<std::uint8_t>((sum + 2) / 4);
        }
    t = std::move(h);
  }
  return t;
}

// The textures of a look, uploaded (mipmapped, repeating) for one render and deleted after it.
struct UploadedTextures {
  std::vector<GLuint> names;
  explicit UploadedTextures(const SurfaceLook* look) {
    if (!look || look->textures.empty()) return;
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    names.resize(look->textures.size());
    glGenTextures(static_cast<GLsizei>(names.size()), names.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const TextureImage t = fitting_texture(look->textures[i], std::max<GLint>(max_size, 64));
      glBindTexture(GL_TEXTURE_2D, names[i]);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, t.width, t.height, 0, GL_RGB, GL_UNSIGNED_BYTE, t.rgb.data());
      glGenerateMipmap(GL_TEXTURE_2D);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
  }
  ~UploadedTextures() {
    if (!names.empty()) glDeleteTextures(static_cast<GLsizei>(names.size()), names.data());
  }
  UploadedTextures(const UploadedTextures&) = delete;
  UploadedTextures& operator=(const UploadedTextures&) = delete;
};

// One draw of a geometry with a program, and what its uniforms need.
struct DrawCall {
  Eigen::Matrix4f mvp;
  Eigen::Matrix3f view_rotation;
  void operator()(GLuint program, const Geometry& g, const Eigen::Vector3f& albedo,
                  const UploadedTextures* textures = nullptr) const {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "mvp"), 1, GL_FALSE, mvp.data());
    glUniformMatrix3fv(glGetUniformLocation(program, "view_rotation"), 1, GL_FALSE, view_rotation.data());
    g.bind(albedo);
    const GLint use_image = glGetUniformLocation(program, "use_image");
    for (const Geometry::Run& run : g.runs) {
      const bool painted = textures && run.texture >= 0;
      if (use_image >= 0) glUniform1i(use_image, painted ? 1 : 0);
      if (painted) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, textures->names[run.texture]);
        glUniform1i(glGetUniformLocation(program, "image"), 0);
      }
      g.draw_run(run);
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    glFinish();
    Geometry::unbind();
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw RenderError("render: OpenGL error " + std::to_string(e));
  }
};

// The colour image: the lit surface (skin-coloured, or painted by params.look) over the
// background (GL is bottom-up).
void shaded_pass(const ThreadContext& ctx, const DrawCall& draw, const Geometry& g, const RenderParams& params,
                 Render& out) {
  glClearColor(params.background.x(), params.background.y(), params.background.z(), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(ctx.shaded);
  const Eigen::Vector3f key = params.key_direction.normalized(), fill = params.fill_direction.normalized();
  glUniform3fv(glGetUniformLocation(ctx.shaded, "key_direction"), 1, key.data());
  glUniform3fv(glGetUniformLocation(ctx.shaded, "fill_direction"), 1, fill.data());
  glUniform1f(glGetUniformLocation(ctx.shaded, "key_intensity"), params.key_intensity);
  glUniform1f(glGetUniformLocation(ctx.shaded, "fill_intensity"), params.fill_intensity);
  glUniform1f(glGetUniformLocation(ctx.shaded, "ambient"), params.ambient);
  glUniform1f(glGetUniformLocation(ctx.shaded, "specular"), params.specular);
  glUniform1f(glGetUniformLocation(ctx.shaded, "shading"), params.look ? params.look_shading : 1.0f);
  const UploadedTextures textures(params.look);
  draw(ctx.shaded, g, params.albedo, &textures);
  const int w = out.width, h = out.height;
  out.rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = ctx.buffer.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        out.rgb[(static_cast<std::size_t>(y) * w + x) * 3 + c] = row[static_cast<std::size_t>(x) * 4 + c];
  }
}

// The triangle-id image: each triangle drawn in its id + 1 as a 32-bit colour (0: background).
void id_pass(const ThreadContext& ctx, const DrawCall& draw, const Geometry& g, Eigen::Index triangles, Render& out) {
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  draw(ctx.ids, g, Eigen::Vector3f::Zero());
  const int w = out.width, h = out.height;
  out.triangle.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = ctx.buffer.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = row + static_cast<std::size_t>(x) * 4;
      const std::uint32_t id = p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t(p[3]) << 24);
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      out.triangle[i] = static_cast<int>(id) - 1;
      if (id != 0 && out.triangle[i] >= triangles) throw RenderError("render: corrupt triangle id");
    }
  }
}

// Exact depth at every pixel centre over a triangle: the camera ray against it, in double precision.
void exact_depth(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Render& out) {
  const int w = out.width, h = out.height;
  out.depth.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  const Eigen::Vector3d forward = out.camera.axes().col(2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (out.triangle[i] < 0) continue;
      if (auto sp = back_project(out, V, F, x + 0.5, y + 0.5))
        out.depth[i] = static_cast<float>((sp->position - out.camera.eye).dot(forward));
    }
}

}  // namespace

Render OffscreenRenderer::render(const Camera& camera, const RenderParams& params) const {
  const Eigen::Index nv = impl_->V.rows(), nf = impl_->F.rows();
  if (params.vertex_albedo && params.vertex_albedo->rows() != nv)
    throw RenderError("render: " + std::to_string(params.vertex_albedo->rows()) + " vertex colours for " +
                      std::to_string(nv) + " vertices");
  if (params.look) check_look(*params.look, nv, nf);
  const int w = camera.width, h = camera.height;
  ThreadContext& ctx = thread_context();
  ctx.make_current(w, h);

  // Upload positions relative to the camera target: float precision stays relative to the view
  // even for meshes far from the origin (scans in mm with large offsets).
  const Eigen::Vector3d origin = camera.target;
  Geometry indexed;
  indexed.positions = (impl_->V.rowwise() - origin.transpose()).cast<float>();
  indexed.normals = impl_->normals.cast<float>();
  indexed.indices.resize(static_cast<std::size_t>(nf) * 3);
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) indexed.indices[3 * t + k] = static_cast<GLuint>(impl_->F(t, k));
  indexed.runs.push_back({-1, 0, static_cast<GLsizei>(indexed.indices.size())});
  if (params.vertex_albedo && !params.look) indexed.albedo = *params.vertex_albedo;
  Eigen::Affine3d shift = Eigen::Affine3d::Identity();
  shift.translate(origin);
  const DrawCall draw{(camera.projection_matrix() * camera.view_matrix() * shift.matrix()).cast<float>(),
                      to_float3(camera.view_matrix().block<3, 3>(0, 0))};

  glViewport(0, 0, w, h);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);

  Render out;
  out.camera = camera;
  out.width = w;
  out.height = h;
  if (params.shaded) {
    if (params.look)
      shaded_pass(ctx, draw, painted_geometry(indexed.positions, indexed.normals, impl_->F, *params.look, params.albedo),
                  params, out);
    else
      shaded_pass(ctx, draw, indexed, params, out);
  }
  if (params.ids) {
    indexed.albedo.resize(0, 3);
    id_pass(ctx, draw, indexed, nf, out);
    if (params.depth) exact_depth(impl_->V, impl_->F, out);
  }
  return out;
}

}  // namespace fx::render
