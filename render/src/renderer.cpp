#include "lnss/render/renderer.hpp"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <map>

#include "lnss/core/error.hpp"
#include "overlay.hpp"

namespace lnss::render {

// ---- colours, steps, cameras -------------------------------------------------------------

Rgba colourMap(double f) {
  // Nine control points of matplotlib's viridis (perceptually uniform, colour-blind safe).
  static constexpr float k[9][3] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f},
                                    {0.254f, 0.265f, 0.530f}, {0.207f, 0.372f, 0.553f},
                                    {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                                    {0.135f, 0.659f, 0.518f}, {0.267f, 0.749f, 0.441f},
                                    {0.993f, 0.906f, 0.144f}};
  // The last stop of viridis is reached through its yellow-green part; keep the top bright.
  const double x = std::clamp(std::isfinite(f) ? f : 0.0, 0.0, 1.0) * 8.0;
  const int i = std::min(static_cast<int>(x), 7);
  const float t = static_cast<float>(x - i);
  return {k[i][0] + t * (k[i + 1][0] - k[i][0]), k[i][1] + t * (k[i + 1][1] - k[i][1]),
          k[i][2] + t * (k[i + 1][2] - k[i][2]), 1.0f};
}

double niceStep(double span, int n) {
  const double raw = span / std::max(n, 1);
  if (!(raw > 0) || !std::isfinite(raw)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

namespace {

struct ViewBasis {
  Eigen::Vector3d right, up, forward;
};

ViewBasis basis(const Camera& c) {
  ViewBasis b;
  b.forward = (c.target_m - c.eye_m).normalized();
  Eigen::Vector3d up = c.up.normalized();
  if (std::abs(b.forward.dot(up)) > 0.999) up = std::abs(b.forward.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  b.right = b.forward.cross(up).normalized();
  b.up = b.right.cross(b.forward);
  return b;
}

// The point geometry is expressed relative to: the eye (perspective) or the target (ortho).
Eigen::Vector3d reference(const Camera& c) {
  return c.projection == Camera::Projection::Perspective ? c.eye_m : c.target_m;
}

}  // namespace

Eigen::Vector2d Camera::project(const Eigen::Vector3d& p, int w, int h, bool* in_front) const {
  const ViewBasis b = basis(*this);
  const Eigen::Vector3d d = p - reference(*this);
  const double xe = d.dot(b.right), ye = d.dot(b.up), ze = d.dot(b.forward);
  double xn, yn;
  if (projection == Projection::Perspective) {
    const double f = 1.0 / std::tan(0.5 * vfov_deg * std::numbers::pi / 180.0);
    const double aspect = static_cast<double>(w) / h;
    if (in_front) *in_front = ze > near_m;
    const double z = std::max(ze, 1e-9);
    xn = f / aspect * xe / z;
    yn = f * ye / z;
  } else {
    if (in_front) *in_front = true;
    xn = xe / (0.5 * ortho_height_m * w / h);
    yn = ye / (0.5 * ortho_height_m);
  }
  return {(xn + 1.0) * 0.5 * w, (1.0 - yn) * 0.5 * h};
}

double Camera::metresPerPixel(int h) const {
  if (projection == Projection::Orthographic) return ortho_height_m / h;
  const double dist = (target_m - eye_m).norm();
  return 2.0 * dist * std::tan(0.5 * vfov_deg * std::numbers::pi / 180.0) / h;
}

// ---- GL helpers --------------------------------------------------------------------------

namespace {

constexpr const char* kMeshVs = R"(#version 330
layout(location = 0) in vec3 pos;
layout(location = 1) in vec3 nrm;
uniform mat4 mvp;
uniform mat3 rot;
out vec3 v_body;
out vec3 v_n;
void main() { v_body = pos; v_n = rot * nrm; gl_Position = mvp * vec4(pos, 1.0); }
)";
constexpr const char* kMeshFs = R"(#version 330
in vec3 v_body;
in vec3 v_n;
uniform vec3 sun;
uniform float ambient;
uniform int textured;
uniform sampler2D tex;
uniform vec4 colour;
out vec4 frag;
const float PI = 3.14159265358979;
void main() {
  vec3 d = normalize(v_body);
  vec3 base = colour.rgb;
  if (textured == 1) {
    // Longitude/latitude per fragment: no seam in the mesh; the gradients are taken from
    // whichever of u or u+0.5 is continuous here, so mipmapping does not flash at 180 deg.
    vec2 uv = vec2(atan(d.y, d.x) / (2.0 * PI) + 0.5, 0.5 - asin(clamp(d.z, -1.0, 1.0)) / PI);
    vec2 uv2 = vec2(fract(uv.x + 0.5), uv.y);
    vec2 gx = dFdx(uv), gy = dFdy(uv), gx2 = dFdx(uv2), gy2 = dFdy(uv2);
    if (dot(gx, gx) + dot(gy, gy) > dot(gx2, gx2) + dot(gy2, gy2)) { gx = gx2; gy = gy2; }
    base = textureGrad(tex, uv, gx, gy).rgb;
  }
  float l = max(dot(normalize(v_n), sun), 0.0);
  frag = vec4(base * (ambient + (1.0 - ambient) * l), 1.0);
}
)";
constexpr const char* kLineVs = R"(#version 330
layout(location = 0) in vec3 pos;
layout(location = 1) in float s;
uniform mat4 vp;
uniform float point_px;
noperspective out float v_s;
void main() { v_s = s; gl_Position = vp * vec4(pos, 1.0); gl_PointSize = point_px; }
)";
constexpr const char* kLineFs = R"(#version 330
noperspective in float v_s;
uniform vec4 colour;
uniform float dash;
uniform int round_point;
uniform int fade;  // surfaces: v_s is a per-vertex alpha factor
out vec4 frag;
void main() {
  if (dash > 0.0 && fract(v_s / dash) > 0.55) discard;
  vec4 c = colour;
  if (fade == 1) c.a *= v_s;
  if (round_point == 1) {
    float r = 2.0 * length(gl_PointCoord - vec2(0.5));
    if (r > 1.0) discard;
    if (r > 0.72) c = vec4(0.0, 0.0, 0.0, colour.a);  // dark rim: markers stand out on lines
  }
  frag = c;
}
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Error(std::string("render: shader compilation failed: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint a = compile(GL_VERTEX_SHADER, vs), b = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, a);
  glAttachShader(p, b);
  glLinkProgram(p);
  glDeleteShader(a);
  glDeleteShader(b);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw Error(std::string("render: shader link failed: ") + log);
  }
  return p;
}

using Mat4f = Eigen::Matrix<float, 4, 4>;

// View-projection for camera-relative coordinates, reversed-Z (depth 1 near, 0 far).
Eigen::Matrix4d viewProjection(const Camera& c, int w, int h, double depth_extent_m) {
  const ViewBasis b = basis(c);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = b.right.transpose();
  view.block<1, 3>(1, 0) = b.up.transpose();
  view.block<1, 3>(2, 0) = -b.forward.transpose();
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  const double aspect = static_cast<double>(w) / h;
  if (c.projection == Camera::Projection::Perspective) {
    const double f = 1.0 / std::tan(0.5 * c.vfov_deg * std::numbers::pi / 180.0);
    proj(0, 0) = f / aspect;
    proj(1, 1) = f;
    proj(2, 3) = c.near_m;  // depth = near / distance (infinite far plane)
    proj(3, 2) = -1.0;
  } else {
    proj(0, 0) = 2.0 / (c.ortho_height_m * aspect);
    proj(1, 1) = 2.0 / c.ortho_height_m;
    proj(2, 2) = 0.5 / depth_extent_m;  // depth = 0.5 - distance / (2 extent)
    proj(2, 3) = 0.5;
    proj(3, 3) = 1.0;
  }
  return proj * view;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  double max_radius_m = 0.0;
};

}  // namespace

struct Renderer::Impl {
  RenderOptions opt;
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> dummy;  // OSMesa's own colour buffer (unused: we draw to FBOs)
  GLuint ms_fbo = 0, ms_colour = 0, ms_depth = 0, res_fbo = 0, res_colour = 0, res_depth = 0;
  GLuint mesh_prog = 0, line_prog = 0;
  GLuint line_vao = 0, line_vbo = 0;
  int samples = 1;
  // Not exported by libOSMesa (GL 4.5 core entry point): looked up at run time.
  PFNGLCLIPCONTROLPROC clip_control = nullptr;

  void makeCurrent() {
    if (!OSMesaMakeCurrent(ctx, dummy.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw Error("render: OSMesaMakeCurrent failed");
  }
};

Renderer::Renderer(RenderOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = options;
  const auto bad = [](const char* opt, int v) {
    return UsageError(std::string(opt) + ": expected a size in [" + std::to_string(kMinImageSide) + ", " +
                      std::to_string(kMaxImageSide) + "] pixels, got " + std::to_string(v));
  };
  if (options.width < kMinImageSide || options.width > kMaxImageSide) throw bad("--width", options.width);
  if (options.height < kMinImageSide || options.height > kMaxImageSide) throw bad("--height", options.height);
  if (static_cast<long>(options.width) * options.height > kMaxImagePixels)
    throw UsageError("--width x --height: at most " + std::to_string(kMaxImagePixels) +
                     " pixels (7680 x 4320), got " + std::to_string(options.width) + " x " +
                     std::to_string(options.height));
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!m.ctx) throw Error("render: OSMesa could not create an OpenGL 3.3 compatibility context");
  m.dummy.assign(16 * 16 * 4, 0);
  m.makeCurrent();

  m.clip_control = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
  if (!m.clip_control) throw Error("render: this OSMesa has no glClipControl (OpenGL 4.5 / ARB_clip_control)");
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  m.samples = std::clamp(options.samples, 1, std::max(1, max_samples));

  const int W = options.width, H = options.height;
  glGenFramebuffers(1, &m.ms_fbo);
  glGenRenderbuffers(1, &m.ms_colour);
  glGenRenderbuffers(1, &m.ms_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, m.ms_colour);
  // 0 = single-sampled (a request of 1 may be rounded up to the next supported count).
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, m.samples > 1 ? m.samples : 0, GL_RGBA8, W, H);
  GLint got = 0;
  glGetRenderbufferParameteriv(GL_RENDERBUFFER, GL_RENDERBUFFER_SAMPLES, &got);
  m.samples = std::max(1, got);  // what the driver really allocated
  glBindRenderbuffer(GL_RENDERBUFFER, m.ms_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, m.samples > 1 ? m.samples : 0, GL_DEPTH_COMPONENT32F, W, H);
  glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.ms_colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.ms_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error("render: the multisampled framebuffer is incomplete");
  glGenFramebuffers(1, &m.res_fbo);
  glGenRenderbuffers(1, &m.res_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, m.res_colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, W, H);
  glGenRenderbuffers(1, &m.res_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, m.res_depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, W, H);
  glBindFramebuffer(GL_FRAMEBUFFER, m.res_fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.res_colour);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.res_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error("render: the resolve framebuffer is incomplete");

  m.mesh_prog = program(kMeshVs, kMeshFs);
  m.line_prog = program(kLineVs, kLineFs);
  glGenVertexArrays(1, &m.line_vao);
  glGenBuffers(1, &m.line_vbo);
}

Renderer::~Renderer() {
  if (impl_->ctx) OSMesaDestroyContext(impl_->ctx);  // frees every GL object of the context
}

int Renderer::width() const { return impl_->opt.width; }
int Renderer::height() const { return impl_->opt.height; }
int Renderer::samples() const { return impl_->samples; }

std::string Renderer::glVersion() const {
  impl_->makeCurrent();
  return std::string(reinterpret_cast<const char*>(glGetString(GL_VERSION))) + " / " +
         reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

namespace {

GpuMesh upload(const shapes::TriangleMesh& mesh) {
  // Area-weighted vertex normals (the cross product's length is twice the area).
  std::vector<Eigen::Vector3d> n(mesh.vertices_m.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_m[t[0]];
    const Eigen::Vector3d fn = (mesh.vertices_m[t[1]] - a).cross(mesh.vertices_m[t[2]] - a);
    for (auto i : t) n[i] += fn;
  }
  std::vector<float> data(mesh.vertices_m.size() * 6);
  double rmax = 0.0;
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices_m[i];
    rmax = std::max(rmax, v.norm());
    const Eigen::Vector3d nn = n[i].norm() > 0 ? n[i].normalized() : v.normalized();
    for (int k = 0; k < 3; ++k) {
      data[6 * i + k] = static_cast<float>(v[k]);
      data[6 * i + 3 + k] = static_cast<float>(nn[k]);
    }
  }
  GpuMesh g;
  g.max_radius_m = rmax;
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(1, &g.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.triangles.size() * 3 * sizeof(std::uint32_t)),
               mesh.triangles.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(1);
  glBindVertexArray(0);
  g.count = static_cast<GLsizei>(mesh.triangles.size() * 3);
  return g;
}

void release(GpuMesh& g) {
  glDeleteBuffers(1, &g.vbo);
  glDeleteBuffers(1, &g.ebo);
  glDeleteVertexArrays(1, &g.vao);
}

GLuint uploadTexture(const Texture& t) {
  GLuint id = 0;
  glGenTextures(1, &id);
  glBindTexture(GL_TEXTURE_2D, id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, t.width, t.height, 0, GL_RGB, GL_UNSIGNED_BYTE, t.rgb.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return id;
}

void setMat4(GLuint prog, const char* name, const Eigen::Matrix4d& m) {
  const Mat4f f = m.cast<float>();  // column-major, as GL expects
  glUniformMatrix4fv(glGetUniformLocation(prog, name), 1, GL_FALSE, f.data());
}

void setColour(GLuint prog, const char* name, Rgba c) {
  glUniform4f(glGetUniformLocation(prog, name), c.r, c.g, c.b, c.a);
}

// Largest distance of the scene's content from p (for the orthographic depth range).
double extentFrom(const Scene3D& s, const Eigen::Vector3d& p, const std::map<const shapes::TriangleMesh*, GpuMesh>& meshes) {
  double e = 1.0;
  for (const auto& b : s.bodies)
    if (b.mesh) e = std::max(e, (b.pose.translation_m - p).norm() + meshes.at(b.mesh).max_radius_m);
  for (const auto& l : s.lines)
    for (const auto& q : l.points_m) e = std::max(e, (q - p).norm());
  for (const auto& m : s.markers) e = std::max(e, (m.position_m - p).norm());
  for (const auto& f : s.surfaces)
    for (const auto& q : f.vertices_m) e = std::max(e, (q - p).norm());
  return e * 1.01;
}

}  // namespace

Image Renderer::render(const Scene3D& scene, std::span<const Panel> panels, const Overlay& overlay,
                       const Font& font) {
  Impl& m = *impl_;
  m.makeCurrent();
  const int W = m.opt.width, H = m.opt.height;

  std::map<const shapes::TriangleMesh*, GpuMesh> meshes;
  std::map<const Texture*, GLuint> textures;
  for (const auto& b : scene.bodies) {
    for (const auto* mesh : {b.mesh, b.far_mesh})
      if (mesh && !meshes.count(mesh)) meshes[mesh] = upload(*mesh);
    if (b.texture && !textures.count(b.texture)) textures[b.texture] = uploadTexture(*b.texture);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
  m.clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_MULTISAMPLE);
  glEnable(GL_SCISSOR_TEST);
  glEnable(GL_PROGRAM_POINT_SIZE);
  glDisable(GL_CULL_FACE);  // imported terrain meshes may be repaired but not consistently wound
  glClearDepth(0.0);
  glDepthFunc(GL_GEQUAL);
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, m.res_fbo);
  glClear(GL_DEPTH_BUFFER_BIT);
  glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
  glEnable(GL_SCISSOR_TEST);

  std::vector<Eigen::Matrix4d> panel_vp;
  std::vector<Eigen::Vector3d> panel_ref;
  for (const Panel& p : panels) {
    const int vx = p.x, vy = H - p.y - p.height;
    glViewport(vx, vy, p.width, p.height);
    glScissor(vx, vy, p.width, p.height);
    glClearColor(p.background.r, p.background.g, p.background.b, 1.0f);
    glDepthMask(GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);

    const Eigen::Vector3d ref = reference(p.camera);
    const double extent = extentFrom(scene, ref, meshes);
    const Eigen::Matrix4d vp = viewProjection(p.camera, p.width, p.height, extent);
    const double mpp = p.camera.metresPerPixel(p.height);
    panel_vp.push_back(vp);
    panel_ref.push_back(ref);

    // Bodies.
    glUseProgram(m.mesh_prog);
    glUniform3f(glGetUniformLocation(m.mesh_prog, "sun"), static_cast<float>(scene.sun_direction.x()),
                static_cast<float>(scene.sun_direction.y()), static_cast<float>(scene.sun_direction.z()));
    glUniform1f(glGetUniformLocation(m.mesh_prog, "ambient"), scene.ambient);
    glUniform1i(glGetUniformLocation(m.mesh_prog, "tex"), 0);
    for (const auto& b : scene.bodies) {
      if (!b.mesh || !(b.layers & p.layers)) continue;
      const GpuMesh& full = meshes.at(b.mesh);
      const Eigen::Vector3d c = b.pose.translation_m;
      double dist_px_scale = mpp;
      if (p.camera.projection == Camera::Projection::Perspective) {
        const double z = (c - p.camera.eye_m).dot(basis(p.camera).forward);
        if (z + full.max_radius_m < 0) continue;  // behind the eye
        dist_px_scale = mpp * std::max(z, 1.0) / std::max((p.camera.target_m - p.camera.eye_m).norm(), 1.0);
      }
      const double radius_px = full.max_radius_m / dist_px_scale;
      // Off-panel bodies cost their whole vertex stage in llvmpipe: cull them by bounding circle.
      // Perspective: the bounding circle is only approximate off-axis; be generous, and never
      // cull a body that is near the eye.
      const bool persp = p.camera.projection == Camera::Projection::Perspective;
      const double cull_r = persp ? 2.0 * radius_px : radius_px;
      bool front = true;
      const Eigen::Vector2d cpx = p.camera.project(c, p.width, p.height, &front);
      const bool near_eye = persp && (c - p.camera.eye_m).norm() < 3.0 * full.max_radius_m;
      if (front && !near_eye && (cpx.x() + cull_r < 0 || cpx.y() + cull_r < 0 || cpx.x() - cull_r > p.width ||
                    cpx.y() - cull_r > p.height))
        continue;
      const GpuMesh& g = (b.far_mesh && radius_px < b.lod_radius_px) ? meshes.at(b.far_mesh) : full;
      Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
      model.block<3, 3>(0, 0) = b.pose.rotation;
      model.block<3, 1>(0, 3) = c - ref;
      setMat4(m.mesh_prog, "mvp", vp * model);
      const Eigen::Matrix3f rot = b.pose.rotation.cast<float>();
      glUniformMatrix3fv(glGetUniformLocation(m.mesh_prog, "rot"), 1, GL_FALSE, rot.data());
      glUniform1i(glGetUniformLocation(m.mesh_prog, "textured"), b.texture ? 1 : 0);
      setColour(m.mesh_prog, "colour", b.colour);
      if (b.texture) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, textures.at(b.texture));
      }
      glBindVertexArray(g.vao);
      glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
    }

    // Keep the depth of the bodies alone: labels are hidden by bodies, not by lines.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.res_fbo);
    glBlitFramebuffer(vx, vy, vx + p.width, vy + p.height, vx, vy, vx + p.width, vy + p.height, GL_DEPTH_BUFFER_BIT,
                      GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);

    // Lines, axes and markers share one buffer: position (camera-relative) + dash coordinate.
    struct Range {
      GLint first;
      GLsizei count;
      Rgba colour;
      float width, dash;
      bool points;
    };
    std::vector<float> buf;
    std::vector<Range> ranges;
    const auto addLine = [&](const std::vector<Eigen::Vector3d>& pts, Rgba col, float width, float dash) {
      if (pts.size() < 2) return;
      Range r{static_cast<GLint>(buf.size() / 4), static_cast<GLsizei>(pts.size()), col, width, dash, false};
      double s = 0.0;
      Eigen::Vector2d prev;
      bool prev_front = false;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        bool front = false;
        const Eigen::Vector2d px = p.camera.project(pts[i], p.width, p.height, &front);
        if (i > 0 && front && prev_front) s += (px - prev).norm();
        prev = px;
        prev_front = front;
        const Eigen::Vector3d d = pts[i] - ref;
        buf.insert(buf.end(), {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()),
                               static_cast<float>(s)});
      }
      ranges.push_back(r);
    };
    for (const auto& l : scene.lines)
      if (l.layers & p.layers) addLine(l.points_m, l.colour, l.width_px, l.style == LineStyle::Dashed ? l.dash_px : 0.0f);
    if (p.axes.enabled) {
      for (int k = 0; k < 3; ++k)
        addLine({p.axes.origin_m, p.axes.origin_m + Eigen::Vector3d::Unit(k) * p.axes.length_m}, p.axes.colour, 1.5f, 0.0f);
      for (const AxisTick& t : axisTicks(p.axes)) {
        if (t.is_name) continue;
        // Short ticks across the axis, 4 pixels each side.
        const Eigen::Vector3d across = Eigen::Vector3d::Unit((t.axis + 1) % 3) * (4.0 * mpp);
        addLine({t.position_m - across, t.position_m + across}, p.axes.colour, 1.5f, 0.0f);
      }
    }
    for (const auto& mk : scene.markers) {
      if (!(mk.layers & p.layers)) continue;
      const Eigen::Vector3d d = mk.position_m - ref;
      ranges.push_back({static_cast<GLint>(buf.size() / 4), 1, mk.colour, mk.size_px, 0.0f, true});
      buf.insert(buf.end(), {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()), 0.0f});
    }
    glUseProgram(m.line_prog);
    setMat4(m.line_prog, "vp", vp);
    glUniform1i(glGetUniformLocation(m.line_prog, "fade"), 0);
    glBindVertexArray(m.line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(buf.size() * sizeof(float)), buf.data(), GL_STREAM_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
    glEnableVertexAttribArray(1);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    for (const Range& r : ranges) {
      setColour(m.line_prog, "colour", r.colour);
      glUniform1f(glGetUniformLocation(m.line_prog, "dash"), r.dash);
      glUniform1i(glGetUniformLocation(m.line_prog, "round_point"), r.points ? 1 : 0);
      glUniform1f(glGetUniformLocation(m.line_prog, "point_px"), r.width);
      if (r.points) {
        glDrawArrays(GL_POINTS, r.first, r.count);
      } else {
        glLineWidth(r.width);
        glDrawArrays(GL_LINE_STRIP, r.first, r.count);
      }
    }

    // Translucent surfaces last, without depth writes, so bodies and lines show through.
    if (!scene.surfaces.empty()) {
      std::vector<float> sb;
      std::vector<Range> sr;
      for (const auto& f : scene.surfaces) {
        if (!(f.layers & p.layers)) continue;
        Range r{static_cast<GLint>(sb.size() / 4), static_cast<GLsizei>(f.triangles.size() * 3), f.colour, 1, 0, false};
        for (const auto& t : f.triangles)
          for (auto i : t) {
            const Eigen::Vector3d d = f.vertices_m[i] - ref;
            const float a = f.vertex_alpha.empty() ? 1.0f : f.vertex_alpha[i];
            sb.insert(sb.end(), {static_cast<float>(d.x()), static_cast<float>(d.y()), static_cast<float>(d.z()), a});
          }
        sr.push_back(r);
      }
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sb.size() * sizeof(float)), sb.data(), GL_STREAM_DRAW);
      glDepthMask(GL_FALSE);
      glUniform1f(glGetUniformLocation(m.line_prog, "dash"), 0.0f);
      glUniform1i(glGetUniformLocation(m.line_prog, "round_point"), 0);
      glUniform1i(glGetUniformLocation(m.line_prog, "fade"), 1);
      for (const Range& r : sr) {
        setColour(m.line_prog, "colour", r.colour);
        glDrawArrays(GL_TRIANGLES, r.first, r.count);
      }
      glUniform1i(glGetUniformLocation(m.line_prog, "fade"), 0);
      glDepthMask(GL_TRUE);
    }

  }

  // Resolve the samples and read the picture back (GL rows are bottom-up).
  glDisable(GL_SCISSOR_TEST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.res_fbo);
  glBlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.res_fbo);
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(W) * H * 4);
  std::vector<float> depth(static_cast<std::size_t>(W) * H);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  glReadPixels(0, 0, W, H, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  for (auto& [mesh, g] : meshes) release(g);
  for (auto& [t, id] : textures) glDeleteTextures(1, &id);
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw Error("render: OpenGL error 0x" + std::to_string(err));

  Image img(W, H);
  const std::size_t row = static_cast<std::size_t>(W) * 4;
  for (int y = 0; y < H; ++y)
    std::copy_n(&raw[static_cast<std::size_t>(H - 1 - y) * row], row, img.at(0, y));
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;

  // Labels of points hidden behind a body are left out: compare the point's depth with the
  // bodies' resolved depth buffer (reversed-Z: nearer is larger). Tolerance: ~2 km in the orthographic
  // depth range, 0.01 % of the distance in perspective.
  const auto visible = [&](std::size_t k, const Eigen::Vector3d& q) {
    const Panel& p = panels[k];
    const Eigen::Vector4d c = panel_vp[k] * (q - panel_ref[k]).homogeneous();
    if (c.w() <= 0) return false;
    const double z = c.z() / c.w();
    const int px = static_cast<int>(std::floor((c.x() / c.w() + 1.0) * 0.5 * p.width));
    const int py = static_cast<int>(std::floor((c.y() / c.w() + 1.0) * 0.5 * p.height));
    if (px < 0 || py < 0 || px >= p.width || py >= p.height) return false;
    const int gx = p.x + px, gy = (H - p.y - p.height) + py;
    const double stored = depth[static_cast<std::size_t>(gy) * W + gx];
    const double tol = p.camera.projection == Camera::Projection::Perspective ? 1e-4 * z : 2e-6;
    return z >= stored - tol;
  };
  drawOverlay(img, scene, panels, overlay, font, visible);
  return img;
}

}  // namespace lnss::render
