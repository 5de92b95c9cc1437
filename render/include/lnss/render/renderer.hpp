// lnss/render/renderer.hpp — 3-D drawing with OSMesa (Mesa llvmpipe, no display, no GPU).
//
// Concept: a Scene3D holds plain geometry in one common frame (metres): posed body meshes,
// polylines, markers and translucent surfaces. A Panel is a viewport of the picture with its own
// camera, title, axes and scale bar; the same scene can be drawn in several panels. An Overlay
// adds the 2-D parts: title, notes, legend and a colour bar (FreeType text, drawn on the CPU
// after the GL frame is read back).
//
// GL path: OSMesa's compatibility context (Mesa 22: OpenGL 4.5, GLSL 4.50), GLSL 330 shaders,
// rendering into a 4x multisampled framebuffer object that is resolved with glBlitFramebuffer
// (MSAA; fewer samples if GL_MAX_SAMPLES is lower). Depth is reversed-Z in a 32-bit float buffer
// (glClipControl zero-to-one) because one frame spans metres to 4e8 m. Geometry is sent
// camera-relative (double on the CPU, float on the GPU) so that large coordinates keep their
// precision. Bodies are lit by a sun direction (Lambert + ambient) and textured from
// equirectangular maps by the body-fixed direction of each fragment (no longitude seam).
//
//   Renderer r(1920, 1080);
//   Image img = r.render(scene, panels, overlay, font);
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/shapes/mesh.hpp"
#include "lnss/shapes/occluder.hpp"

namespace lnss::render {

enum class LineStyle { Solid, Dashed };

//! A body mesh posed in the common frame: x_common = R x_body + t (shapes::BodyPose).
struct BodyItem {
  const shapes::TriangleMesh* mesh = nullptr;
  //! Drawn instead of `mesh` when the body covers fewer than lod_radius_px pixels (a coarse
  //! sphere is indistinguishable there, and much cheaper). May be null.
  const shapes::TriangleMesh* far_mesh = nullptr;
  double lod_radius_px = 80.0;
  shapes::BodyPose pose;
  const Texture* texture = nullptr;  //!< null: shaded in `colour`
  Rgba colour{0.6f, 0.6f, 0.6f, 1.0f};
  std::uint32_t layers = ~0u;  //!< drawn in panels whose `layers` share a bit
};

struct Polyline {
  std::vector<Eigen::Vector3d> points_m;
  Rgba colour;
  float width_px = 2.0f;
  LineStyle style = LineStyle::Solid;
  float dash_px = 10.0f;  //!< dash period [pixels] (half on, half off)
  std::uint32_t layers = ~0u;
};

struct Marker {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Rgba colour;
  float size_px = 8.0f;
  std::string label;  //!< drawn beside the marker (empty: none)
  std::uint32_t layers = ~0u;
};

//! A translucent, unlit triangle surface (e.g. an antenna beam cone); no depth writes.
struct Surface {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<float> vertex_alpha;  //!< per-vertex factor on colour.a (empty: 1), e.g. a fading beam
  Rgba colour{1, 1, 1, 0.1f};
  std::uint32_t layers = ~0u;
};

struct Scene3D {
  std::vector<BodyItem> bodies;
  std::vector<Polyline> lines;
  std::vector<Marker> markers;
  std::vector<Surface> surfaces;
  Eigen::Vector3d sun_direction = Eigen::Vector3d::UnitX();  //!< towards the Sun (unit)
  float ambient = 0.18f;  //!< light on the night side, so it stays readable
};

struct Camera {
  enum class Projection { Perspective, Orthographic } projection = Projection::Orthographic;
  Eigen::Vector3d eye_m = Eigen::Vector3d(0, -1, 0);  //!< perspective: the eye; ortho: only the direction matters
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double vfov_deg = 30.0;        //!< perspective: vertical field of view
  double ortho_height_m = 1e7;   //!< orthographic: height of the view [m]
  double near_m = 1e3;           //!< perspective near plane [m]

  //! Pixel position (x right, y down, in the panel) of p, and whether it is in front.
  Eigen::Vector2d project(const Eigen::Vector3d& p_m, int width_px, int height_px, bool* in_front = nullptr) const;
  //! Metres per pixel at the target (orthographic: exact everywhere).
  double metresPerPixel(int height_px) const;
};

//! Axes drawn at `origin_m` along the common frame's x, y, z, with ticks and km labels.
struct Axes {
  bool enabled = false;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  double length_m = 1e7;
  double tick_m = 0.0;  //!< 0: a round step chosen from length_m
  std::array<std::string, 3> names = {"x", "y", "z"};
  Rgba colour{0.85f, 0.85f, 0.85f, 1.0f};
};

struct Panel {
  int x = 0, y = 0, width = 0, height = 0;  //!< in the image, pixels (y down)
  Camera camera;
  std::string title;
  Axes axes;
  bool scale_bar = true;  //!< orthographic panels only (the scale is exact there)
  bool marker_labels = true;
  std::uint32_t layers = ~0u;  //!< which scene items this panel draws
  Rgba background{0.02f, 0.02f, 0.05f, 1.0f};
};

struct LegendEntry {
  enum class Kind { Line, Marker, Text } kind = Kind::Line;
  std::string text;
  Rgba colour;
  LineStyle style = LineStyle::Solid;
};

//! A vertical colour bar for `min..max` in the colour map of colourMap().
struct ColourBar {
  bool enabled = false;
  double min = 0.0, max = 1.0;
  std::string label;
  std::vector<std::pair<double, std::string>> marks;  //!< values marked on the bar (e.g. a threshold)
};

struct Overlay {
  std::string title;
  std::vector<std::string> notes;  //!< small lines at the bottom left
  std::vector<LegendEntry> legend;
  int legend_x = -1, legend_y = -1;  //!< top-left of the legend box (-1: top right corner)
  ColourBar colour_bar;
  int font_px = 0;  //!< 0: scaled from the image height
};

//! Viridis-like map of f in [0, 1] (clamped): dark purple -> blue -> green -> yellow.
Rgba colourMap(double f);
//! A "round" step (1, 2 or 5 x 10^k) near span / n.
double niceStep(double span, int n);

struct RenderOptions {
  int width = 1920;
  int height = 1080;
  int samples = 4;  //!< MSAA samples (clamped to what the context offers; 1 = none)
};

//! Limits on the picture size (each side, total pixels) checked by Renderer.
inline constexpr int kMinImageSide = 16;
inline constexpr int kMaxImageSide = 8192;
inline constexpr long kMaxImagePixels = 7680L * 4320L;  // 8K UHD

class Renderer {
 public:
  //! Creates the OSMesa context. UsageError (naming --width/--height) for a bad size, Error if
  //! OSMesa cannot make a context.
  explicit Renderer(RenderOptions options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  Image render(const Scene3D& scene, std::span<const Panel> panels, const Overlay& overlay,
               const Font& font);
  int width() const;
  int height() const;
  int samples() const;             //!< MSAA samples in use
  std::string glVersion() const;   //!< GL_VERSION / GL_RENDERER

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lnss::render
