#include "render/offscreen_renderer.h"

#include "core/errors.h"
#include "core/geometry/measures.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>

namespace fx::render {

namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 albedo;  // per vertex, or one constant value (RenderParams)
uniform mat4 mvp;
uniform mat3 view_rotation;
out vec3 camera_normal;
out vec3 surface_albedo;
void main() {
  camera_normal = view_rotation * normal;
  surface_albedo = albedo;
  gl_Position = mvp * vec4(position, 1.0);
})";

const char* kShadedFragment = R"(#version 330 core
in vec3 camera_normal;
in vec3 surface_albedo;
uniform vec3 key_direction;
uniform vec3 fill_direction;
uniform float key_intensity, fill_intensity, ambient, specular;
out vec4 color;
void main() {
  vec3 n = normalize(camera_normal);
  if (n.z < 0.0) n = -n;  // two-sided: inner walls seen through openings are lit too
  float d = key_intensity * max(dot(n, key_direction), 0.0) +
            fill_intensity * max(dot(n, fill_direction), 0.0) + ambient;
  vec3 h = normalize(key_direction + vec3(0.0, 0.0, 1.0));
  float s = specular * pow(max(dot(n, h), 0.0), 24.0);
  color = vec4(min(surface_albedo * d + vec3(s), vec3(1.0)), 1.0);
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

// One draw of the uploaded triangles with a program, and what its uniforms need.
struct DrawCall {
  Eigen::Matrix4f mvp;
  Eigen::Matrix3f view_rotation;
  const GLuint* indices = nullptr;
  GLsizei count = 0;
  void operator()(GLuint program) const {
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "mvp"), 1, GL_FALSE, mvp.data());
    glUniformMatrix3fv(glGetUniformLocation(program, "view_rotation"), 1, GL_FALSE, view_rotation.data());
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, indices);
    glFinish();
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw RenderError("render: OpenGL error " + std::to_string(e));
  }
};

// The colour image: the lit, skin-coloured surface over the background (GL is bottom-up).
void shaded_pass(const ThreadContext& ctx, const DrawCall& draw, const RenderParams& params, Render& out) {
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
  draw(ctx.shaded);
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
void id_pass(const ThreadContext& ctx, const DrawCall& draw, Eigen::Index triangles, Render& out) {
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  draw(ctx.ids);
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
  if (params.vertex_albedo && params.vertex_albedo->rows() != impl_->V.rows())
    throw RenderError("render: " + std::to_string(params.vertex_albedo->rows()) + " vertex colours for " +
                      std::to_string(impl_->V.rows()) + " vertices");
  const int w = camera.width, h = camera.height;
  ThreadContext& ctx = thread_context();
  ctx.make_current(w, h);

  // Upload positions relative to the camera target: float precision stays relative to the view
  // even for meshes far from the origin (scans in mm with large offsets).
  const Eigen::Vector3d origin = camera.target;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> P = (impl_->V.rowwise() - origin.transpose()).cast<float>();
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> N = impl_->normals.cast<float>();
  Eigen::Matrix<GLuint, Eigen::Dynamic, 3, Eigen::RowMajor> I = impl_->F.cast<GLuint>();
  Eigen::Affine3d shift = Eigen::Affine3d::Identity();
  shift.translate(origin);
  const DrawCall draw{(camera.projection_matrix() * camera.view_matrix() * shift.matrix()).cast<float>(),
                      to_float3(camera.view_matrix().block<3, 3>(0, 0)), I.data(), static_cast<GLsizei>(I.size())};

  glViewport(0, 0, w, h);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, P.data());
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, N.data());
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> A;
  if (params.vertex_albedo) {
    A = *params.vertex_albedo;
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, 0, A.data());
  } else {
    glDisableVertexAttribArray(2);
    glVertexAttrib3fv(2, params.albedo.data());
  }

  Render out;
  out.camera = camera;
  out.width = w;
  out.height = h;
  if (params.shaded) shaded_pass(ctx, draw, params, out);
  if (params.ids) {
    id_pass(ctx, draw, impl_->F.rows(), out);
    if (params.depth) exact_depth(impl_->V, impl_->F, out);
  }
  glDisableVertexAttribArray(0);
  glDisableVertexAttribArray(1);
  glDisableVertexAttribArray(2);
  return out;
}

namespace {
// Ray/plane intersection with triangle f; barycentrics may fall outside the triangle.
bool ray_plane(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, int f, const Eigen::Vector3d& o,
               const Eigen::Vector3d& d, double& t, Eigen::Vector3d& bary) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;
  const Eigen::Vector3d s = o - a, q = s.cross(e1);
  const double u = s.dot(p) / det, v = d.dot(q) / det;
  t = e2.dot(q) / det;
  bary = Eigen::Vector3d(1 - u - v, u, v);
  return true;
}

// Closest point of triangle f's plane point `bary` inside the triangle (clamped barycentrics).
Eigen::Vector3d clamp_barycentric(Eigen::Vector3d b) {
  b = b.cwiseMax(0.0);
  const double s = b.sum();
  return s > 0 ? Eigen::Vector3d(b / s) : Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
}
}  // namespace

std::optional<SurfacePoint> back_project(const Render& r, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, double x,
                                         double y) {
  const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
  if (px < 0 || py < 0 || px >= r.width || py >= r.height) return std::nullopt;
  const int centre = r.triangle_at(px, py);
  if (centre < 0) return std::nullopt;
  Eigen::Vector3d o, d;
  r.camera.pixel_ray(x, y, o, d);
  // The pixel's own triangle first, then its neighbours' (the exact ray may cross an edge).
  std::array<int, 9> candidates{};
  int count = 0;
  candidates[count++] = centre;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = px + dx, qy = py + dy;
      if ((dx || dy) && qx >= 0 && qy >= 0 && qx < r.width && qy < r.height) {
        const int t = r.triangle_at(qx, qy);
        if (t >= 0 && std::find(candidates.begin(), candidates.begin() + count, t) == candidates.begin() + count)
          candidates[count++] = t;
      }
    }
  SurfacePoint best;
  double best_outside = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    double t;
    Eigen::Vector3d b;
    if (!ray_plane(V, F, candidates[i], o, d, t, b)) continue;
    const double outside = -std::min(0.0, b.minCoeff());  // 0 when the hit is inside
    if (outside < best_outside) {
      best_outside = outside;
      best.triangle = candidates[i];
      best.barycentric = clamp_barycentric(b);
      if (outside == 0) break;
    }
  }
  if (best.triangle < 0) return std::nullopt;
  const int f = best.triangle;
  best.position = best.barycentric(0) * V.row(F(f, 0)).transpose() + best.barycentric(1) * V.row(F(f, 1)).transpose() +
                  best.barycentric(2) * V.row(F(f, 2)).transpose();
  return best;
}

}  // namespace fx::render
