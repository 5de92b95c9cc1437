#include "lnss/render/figures.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "lnss/core/constants.hpp"
#include "lnss/shapes/builders.hpp"

namespace lnss::render {

namespace {

constexpr std::uint32_t kLayerSight = 1;  // lines of sight (not in the view from the LNSS)
constexpr std::uint32_t kLayerBeams = 2;  // GPS beam cones (only in the view from the LNSS)

const Rgba kNeutral{0.85f, 0.85f, 0.80f, 1.0f};
const Rgba kBlockedEarth{0.45f, 0.52f, 0.62f, 0.9f};
const Rgba kBlockedMoon{0.62f, 0.56f, 0.50f, 0.9f};
const Rgba kBehindAntenna{0.35f, 0.35f, 0.35f, 0.8f};
const Rgba kLnss{1.0f, 0.25f, 0.25f, 1.0f};

// A body, with a coarse sphere for panels where it covers few pixels (a 1.3 M-triangle Moon
// then costs nothing in the Earth-Moon overview).
BodyItem body(Figure& f, const shapes::TriangleMesh* mesh, const shapes::BodyPose& pose, const Texture* tex,
              Rgba colour) {
  BodyItem b;
  b.mesh = mesh;
  b.pose = pose;
  b.texture = tex;
  b.colour = colour;
  if (mesh && mesh->size() > 20000) {
    const double r = 0.5 * (mesh->minRadius_m() + mesh->maxRadius_m());
    f.owned.push_back(std::make_unique<shapes::TriangleMesh>(shapes::tessellateSphere(r, 5, mesh->frame)));
    b.far_mesh = f.owned.back().get();
  }
  return b;
}

// An open cone (apex, unit axis, half-angle, slant length) as triangles.
Surface cone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double half_angle_rad, double length_m,
             Rgba colour, std::uint32_t layers) {
  Surface s;
  s.colour = colour;
  s.layers = layers;
  const Eigen::Vector3d a = axis.normalized();
  const Eigen::Vector3d u = a.unitOrthogonal(), v = a.cross(u);
  const int n = 48;
  s.vertices_m.push_back(apex);
  s.vertex_alpha.assign(n + 1, 0.0f);  // bright at the antenna, fading out at the far rim
  s.vertex_alpha[0] = 1.0f;
  const double h = length_m * std::cos(half_angle_rad), r = length_m * std::sin(half_angle_rad);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * std::numbers::pi * i / n;
    s.vertices_m.push_back(apex + a * h + (u * std::cos(t) + v * std::sin(t)) * r);
  }
  for (int i = 0; i < n; ++i)
    s.triangles.push_back({0u, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % n)});
  return s;
}

// Screen basis of the snapshot: Earth on the left, Moon on the right, seen from `el` above the
// plane spanned by the Earth-Moon line and the common frame's z axis.
struct SnapshotBasis {
  Eigen::Vector3d u, w, k;
  Eigen::Vector3d eyeDir(double el_deg) const {
    const double el = el_deg * std::numbers::pi / 180.0;
    return std::cos(el) * w + std::sin(el) * k;
  }
};

SnapshotBasis snapshotBasis(const SnapshotData& d) {
  SnapshotBasis b;
  b.u = (d.moon_pose.translation_m - d.earth_pose.translation_m).normalized();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (std::abs(b.u.dot(z)) > 0.99) z = Eigen::Vector3d::UnitY();
  b.w = b.u.cross(z).normalized();
  b.k = b.w.cross(b.u);
  return b;
}

Camera orthoAt(const Eigen::Vector3d& target, const Eigen::Vector3d& eye_dir, const Eigen::Vector3d& up, double height_m) {
  Camera c;
  c.projection = Camera::Projection::Orthographic;
  c.target_m = target;
  c.eye_m = target + eye_dir;
  c.up = up;
  c.ortho_height_m = height_m;
  return c;
}

std::string prnList(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : " ") + p;
  return s;
}

// Scene content and legend shared by the snapshot and the view from the LNSS.
void snapshotContent(Figure& f, const SnapshotData& d) {
  Scene3D& s = f.scene;
  s.sun_direction = d.sun_direction.normalized();
  s.ambient = 0.3f;  // the night side of a body must still show its map and the lines on it
  if (d.earth_mesh) s.bodies.push_back(body(f, d.earth_mesh, d.earth_pose, d.earth_texture, Rgba{0.25f, 0.45f, 0.8f, 1}));
  if (d.moon_mesh) s.bodies.push_back(body(f, d.moon_mesh, d.moon_pose, d.moon_texture, Rgba{0.62f, 0.6f, 0.57f, 1}));

  // Categories, each listed in the legend with its count (and PRNs for the blocked ones).
  std::vector<std::string> by_earth, by_moon, behind;
  std::size_t above = 0, below = 0, unknown = 0;
  const bool has_threshold = std::isfinite(d.cn0_threshold_dbhz);
  // Blocked lines first, so the clear ones are drawn over them.
  for (int pass = 0; pass < 2; ++pass)
    for (const SightLine& l : d.lines) {
      const bool blocked = l.blocker != shapes::Blocker::None || l.behind_gps_antenna;
      if (blocked != (pass == 0)) continue;
      Polyline pl;
      pl.points_m = {l.gps_m, l.lnss_m};
      pl.colour = sightColour(l, d.cn0_min_dbhz, d.cn0_max_dbhz);
      pl.layers = kLayerSight;
      pl.width_px = 2.0f;
      if (blocked) {
        pl.style = LineStyle::Dashed;
        pl.width_px = 1.5f;
        (l.behind_gps_antenna ? behind : l.blocker == shapes::Blocker::Earth ? by_earth : by_moon).push_back(l.prn);
      } else if (!std::isfinite(l.cn0_dbhz)) {
        ++unknown;
      } else if (has_threshold && l.cn0_dbhz <= d.cn0_threshold_dbhz) {
        ++below;
        pl.width_px = 1.2f;  // clear but too weak to track: thinner
      } else {
        ++above;
      }
      s.lines.push_back(pl);
      Marker m;
      m.position_m = l.gps_m;
      m.colour = blocked ? Rgba{0.55f, 0.55f, 0.55f, 1} : pl.colour;
      m.size_px = 7.0f;
      m.label = l.prn;
      s.markers.push_back(m);
      const double main_deg = l.main_lobe_deg > 0 ? l.main_lobe_deg : d.main_lobe_deg;
      const double side_deg = l.side_lobe_deg > 0 ? l.side_lobe_deg : d.side_lobe_deg;
      if (main_deg > 0) {
        // GPS antennas point at the Earth centre; the beam cones reach past the limb.
        const Eigen::Vector3d axis = d.earth_pose.translation_m - l.gps_m;
        // 31 overlapping cones: faint each, so that their overlap (the beams that reach past the
        // limb toward the LNSS) builds up instead of washing the frame out.
        const double len = 2.0 * axis.norm();
        Rgba c = blocked ? Rgba{0.6f, 0.6f, 0.6f, 0.03f} : pl.colour;
        if (!blocked) c.a = 0.09f;
        s.surfaces.push_back(cone(l.gps_m, axis, main_deg * std::numbers::pi / 180.0, len, c, kLayerBeams));
        if (side_deg > main_deg) {
          c.a *= 0.3f;
          s.surfaces.push_back(cone(l.gps_m, axis, side_deg * std::numbers::pi / 180.0, len, c, kLayerBeams));
        }
      }
    }
  if (!d.lnss_track_m.empty()) {
    Polyline t;
    t.points_m = d.lnss_track_m;
    t.colour = Rgba{1.0f, 0.45f, 0.45f, 0.8f};
    t.width_px = 1.5f;
    t.layers = kLayerSight;
    s.lines.push_back(t);
  }
  Marker lm;
  lm.position_m = d.lnss_m;
  lm.colour = kLnss;
  lm.size_px = 11.0f;
  lm.label = d.lnss_name;
  lm.layers = kLayerSight;
  s.markers.push_back(lm);

  Overlay& o = f.overlay;
  o.title = d.title;
  o.notes = d.notes;
  using K = LegendEntry::Kind;
  o.legend.push_back({K::Marker, "LNSS " + d.lnss_name, kLnss, LineStyle::Solid});
  const auto count = [](std::size_t n) { return " (" + std::to_string(n) + ")"; };
  char thr[64] = "";
  if (has_threshold) std::snprintf(thr, sizeof thr, "%.0f dB-Hz", d.cn0_threshold_dbhz);
  if (above)
    o.legend.push_back({K::Line, std::string("clear, C/N0 ") + (has_threshold ? std::string("above ") + thr : "known") + count(above),
                        colourMap(0.75), LineStyle::Solid});
  if (below) o.legend.push_back({K::Line, std::string("clear, C/N0 at or below ") + thr + " (thin)" + count(below), colourMap(0.2), LineStyle::Solid});
  if (unknown) o.legend.push_back({K::Line, "clear, C/N0 unknown" + count(unknown), kNeutral, LineStyle::Solid});
  const auto blockedRows = [&](const std::string& what, const std::vector<std::string>& prns, Rgba c) {
    o.legend.push_back({K::Line, what + count(prns.size()), c, LineStyle::Dashed});
    for (std::size_t i = 0; i < prns.size(); i += 8)
      o.legend.push_back({K::Text, "    " + prnList({prns.begin() + i, prns.begin() + std::min(i + 8, prns.size())}), {}, {}});
  };
  blockedRows("blocked by the Earth", by_earth, kBlockedEarth);
  blockedRows("blocked by the Moon", by_moon, kBlockedMoon);
  if (!behind.empty()) blockedRows("behind the GPS antenna (> 90° off boresight)", behind, kBehindAntenna);
  if (d.main_lobe_deg > 0) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "GPS beam cones: main lobe %.1f°", d.main_lobe_deg);
    std::string txt = buf;
    if (d.side_lobe_deg > d.main_lobe_deg) {
      std::snprintf(buf, sizeof buf, ", first side lobe to %.1f°", d.side_lobe_deg);
      txt += buf;
    }
    o.legend.push_back({K::Text, txt, {}, {}});
    if (!d.beam_note.empty()) o.legend.push_back({K::Text, "    " + d.beam_note, {}, {}});
  }
  if (above + below > 0) {
    o.colour_bar.enabled = true;
    o.colour_bar.min = d.cn0_min_dbhz;
    o.colour_bar.max = d.cn0_max_dbhz;
    o.colour_bar.label = "C/N0 [dB-Hz]";
    if (has_threshold) o.colour_bar.marks.push_back({d.cn0_threshold_dbhz, "tracking threshold"});
  }
}

Panel lnssPanel(const SnapshotData& d, const SnapshotBasis& b, int x, int y, int w, int h) {
  Panel p;
  p.x = x;
  p.y = y;
  p.width = w;
  p.height = h;
  p.camera.projection = Camera::Projection::Perspective;
  p.camera.eye_m = d.lnss_m;
  p.camera.target_m = d.earth_pose.translation_m;
  p.camera.up = b.k;
  p.camera.near_m = 500.0;
  double r_gps = 0.0;
  for (const auto& l : d.lines) r_gps = std::max(r_gps, (l.gps_m - d.earth_pose.translation_m).norm());
  const double dist = (d.lnss_m - d.earth_pose.translation_m).norm();
  p.camera.vfov_deg = 2.0 * std::atan(1.5 * std::max(r_gps, 2e7) / dist) * 180.0 / std::numbers::pi;
  p.title = "View from " + d.lnss_name + " toward the Earth";
  // Say so when the Moon hides the Earth's centre (the panel then shows lunar ground).
  const Eigen::Vector3d M = d.moon_pose.translation_m, to_e = d.earth_pose.translation_m - d.lnss_m;
  const double s = std::clamp((M - d.lnss_m).dot(to_e) / to_e.squaredNorm(), 0.0, 1.0);
  const double r_moon = d.moon_mesh ? d.moon_mesh->minRadius_m() : 0.0;
  if ((d.lnss_m + s * to_e - M).norm() < r_moon) p.title += " (the Moon hides it)";
  p.layers = kLayerBeams | 4;
  p.scale_bar = false;
  return p;
}

}  // namespace

Rgba sightColour(const SightLine& s, double lo, double hi) {
  if (s.behind_gps_antenna) return kBehindAntenna;
  if (s.blocker == shapes::Blocker::Earth) return kBlockedEarth;
  if (s.blocker == shapes::Blocker::Moon) return kBlockedMoon;
  if (!std::isfinite(s.cn0_dbhz)) return kNeutral;
  return colourMap((s.cn0_dbhz - lo) / std::max(hi - lo, 1e-9));
}

Figure snapshotFigure(const SnapshotData& d, int W, int H) {
  Figure f;
  snapshotContent(f, d);
  const SnapshotBasis b = snapshotBasis(d);
  const Eigen::Vector3d E = d.earth_pose.translation_m, M = d.moon_pose.translation_m;
  const double em = (M - E).norm();
  const int top = std::max(1, H / 22);  // room for the figure title
  const int lw = W * 62 / 100, hh = (H - top) / 2;
  const Eigen::Vector3d eye = b.eyeDir(35.0);
  // Fixed body-light labels are in the legend; the three orthographic panels share one direction.
  Panel a;
  a.x = 0, a.y = top, a.width = lw, a.height = hh;
  const double aspect_a = static_cast<double>(lw) / hh;
  a.camera = orthoAt(0.5 * (E + M), eye, b.k, std::max(1.2 * em / aspect_a, 0.4 * em));
  a.title = "Earth\u2013Moon system";
  a.marker_labels = false;
  a.layers = kLayerSight | 4;
  Panel e = a;
  e.y = top + hh, e.width = lw / 2, e.height = H - top - hh;
  double r_gps = 0.0;
  for (const auto& l : d.lines) r_gps = std::max(r_gps, (l.gps_m - E).norm());
  e.camera = orthoAt(E, eye, b.k, 2.5 * std::max(r_gps, 1e7));
  e.title = "Earth and the GPS satellites";
  e.marker_labels = true;
  Panel m = e;
  m.x = lw / 2, m.width = lw - lw / 2;
  double r_l = (d.lnss_m - M).norm();
  for (const auto& q : d.lnss_track_m) r_l = std::max(r_l, (q - M).norm());
  m.camera = orthoAt(M, eye, b.k, std::max(2.4 * r_l, 4.0 * constants::kMoonMeanRadius_m));
  m.title = "Moon and " + d.lnss_name;
  Panel v = lnssPanel(d, b, lw, top, W - lw, (H - top) * 50 / 100);
  f.panels = {a, e, m, v};
  f.overlay.legend_x = lw + W / 160;
  f.overlay.legend_y = top + v.height + H / 100;
  return f;
}

Figure lnssViewFigure(const SnapshotData& d, int W, int H) {
  Figure f;
  snapshotContent(f, d);
  const int top = std::max(1, H / 22);
  Panel v = lnssPanel(d, snapshotBasis(d), 0, top, W, H - top);
  f.panels = {v};
  return f;
}

Figure orbitFigure(const OrbitPlot& p, int W, int H) {
  Figure f;
  Scene3D& s = f.scene;
  s.sun_direction = p.sun_direction.normalized();
  s.ambient = 0.35f;  // orbit plots are about the tracks: keep the body's night side visible
  if (p.body_mesh) s.bodies.push_back(body(f, p.body_mesh, p.body_pose, p.body_texture, p.body_colour));
  for (const auto& t : p.tracks) {
    Polyline l;
    l.points_m = t.points_m;
    l.colour = t.colour;
    l.width_px = 2.5f;
    s.lines.push_back(l);
    f.overlay.legend.push_back({LegendEntry::Kind::Line, t.name, t.colour, LineStyle::Solid});
  }
  for (const auto& l : p.extra_lines) s.lines.push_back(l);
  s.markers = p.markers;
  f.overlay.title = p.title;
  f.overlay.notes = p.notes;

  const double az = p.azimuth_deg * std::numbers::pi / 180.0, el = p.elevation_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d eye(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Vector3d origin = p.body_pose.translation_m;
  const int top = std::max(1, H / 22);
  const int n = p.zoom_tracks.empty() ? 1 : 2;
  for (int i = 0; i < n; ++i) {
    Panel pan;
    pan.x = i * W / n;
    pan.y = top;
    pan.width = (i + 1) * W / n - pan.x;
    pan.height = H - top;
    // Fit the (chosen) content in the screen plane: its bounding box sets centre and height.
    const Eigen::Vector3d fwd = -eye, right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized(), up = right.cross(fwd);
    const double rb = p.body_mesh ? p.body_mesh->maxRadius_m() * 1.3 : 1.0;
    double x0 = -rb, x1 = rb, y0 = -rb, y1 = rb;
    const auto take = [&](const Eigen::Vector3d& q) {
      const Eigen::Vector3d d = q - origin;
      x0 = std::min(x0, d.dot(right)), x1 = std::max(x1, d.dot(right));
      y0 = std::min(y0, d.dot(up)), y1 = std::max(y1, d.dot(up));
    };
    for (const auto& t : p.tracks) {
      if (i == 1 && std::find(p.zoom_tracks.begin(), p.zoom_tracks.end(), t.name) == p.zoom_tracks.end()) continue;
      for (const auto& q : t.points_m) take(q);
    }
    if (i == 0) {
      for (const auto& l : p.extra_lines)
        for (const auto& q : l.points_m) take(q);
      for (const auto& m : p.markers) take(m.position_m);
    }
    const double aspect = static_cast<double>(pan.width) / pan.height;
    // Axes about a third of the content's height; their ends and names join the bounding box so
    // that they stay inside the panel.
    const double length = niceStep(0.3 * 1.15 * std::max(y1 - y0, (x1 - x0) / aspect), 1);
    for (int k = 0; k < 3; ++k) take(origin + Eigen::Vector3d::Unit(k) * (1.15 * length));
    Camera c = orthoAt(origin + right * (0.5 * (x0 + x1)) + up * (0.5 * (y0 + y1)), eye, Eigen::Vector3d::UnitZ(),
                       1.12 * std::max(y1 - y0, (x1 - x0) / aspect));
    pan.camera = c;
    pan.axes.enabled = true;
    pan.axes.origin_m = origin;
    pan.axes.length_m = length;
    pan.axes.names = p.axis_names;
    if (i == 1) {
      for (const auto& z : p.zoom_tracks) pan.title += (pan.title.empty() ? "" : ", ") + z;
      pan.title += " (zoom)";
    }
    f.panels.push_back(pan);
  }
  return f;
}

Texture drapeTexture(std::span<const DrapeSample> samples, double lo, double hi, const Texture* base, int width) {
  constexpr double kPi = std::numbers::pi;
  Texture t;
  t.width = std::max(16, width);
  t.height = t.width / 2;
  t.source = "draped metric";
  const std::size_t W = static_cast<std::size_t>(t.width), H = static_cast<std::size_t>(t.height);
  // Base luminance (nearest texel of the base map, any size).
  std::vector<float> lum(W * H, 0.45f);
  if (base != nullptr && base->width > 0 && base->height > 0 && base->rgb.size() >= 3u * base->width * base->height) {
    for (std::size_t r = 0; r < H; ++r) {
      const std::size_t br = std::min<std::size_t>(base->height - 1, r * base->height / H);
      for (std::size_t c = 0; c < W; ++c) {
        const std::size_t bc = std::min<std::size_t>(base->width - 1, c * base->width / W);
        const std::uint8_t* px = &base->rgb[3 * (br * base->width + bc)];
        lum[r * W + c] = (0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2]) / 255.0f;
      }
    }
  }
  // Splat each sample's disc, keeping the nearest sample per texel (angular distance).
  std::vector<float> best(W * H, std::numeric_limits<float>::infinity());
  std::vector<std::int32_t> owner(W * H, -1);
  const double dlat = kPi / static_cast<double>(H), dlon = 2.0 * kPi / static_cast<double>(W);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const DrapeSample& s = samples[k];
    const Eigen::Vector3d u(std::cos(s.lat_rad) * std::cos(s.lon_rad), std::cos(s.lat_rad) * std::sin(s.lon_rad), std::sin(s.lat_rad));
    const double cos_r = std::cos(s.radius_rad);
    const long r0 = std::max(0L, static_cast<long>(std::floor((kPi / 2.0 - s.lat_rad - s.radius_rad) / dlat)));
    const long r1 = std::min(static_cast<long>(H) - 1, static_cast<long>(std::floor((kPi / 2.0 - s.lat_rad + s.radius_rad) / dlat)));
    for (long r = r0; r <= r1; ++r) {
      const double lat = kPi / 2.0 - (static_cast<double>(r) + 0.5) * dlat;
      // Longitude half-width of the disc on this row (all of it near a pole).
      const double cl = std::cos(lat) * std::cos(s.lat_rad);
      const double x = cl > 1e-12 ? (cos_r - std::sin(lat) * std::sin(s.lat_rad)) / cl : -2.0;
      const double half = x <= -1.0 ? kPi : x >= 1.0 ? 0.0 : std::acos(x);
      const long n = half >= kPi ? static_cast<long>(W) : static_cast<long>(std::ceil(half / dlon)) * 2 + 2;
      const long c_mid = static_cast<long>(std::floor((s.lon_rad + kPi) / dlon));
      for (long i = 0; i < std::min(n, static_cast<long>(W)); ++i) {
        const long c = (((c_mid - n / 2 + i) % static_cast<long>(W)) + static_cast<long>(W)) % static_cast<long>(W);
        const double lon = -kPi + (static_cast<double>(c) + 0.5) * dlon;
        const Eigen::Vector3d v(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
        const double cosd = u.dot(v);
        if (cosd < cos_r) continue;
        const float d = static_cast<float>(1.0 - cosd);
        const std::size_t at = static_cast<std::size_t>(r) * W + static_cast<std::size_t>(c);
        if (d < best[at]) {
          best[at] = d;
          owner[at] = static_cast<std::int32_t>(k);
        }
      }
    }
  }
  t.rgb.resize(3 * W * H);
  const double span = hi > lo ? hi - lo : 1.0;
  for (std::size_t i = 0; i < W * H; ++i) {
    float rgb[3] = {lum[i], lum[i], lum[i]};
    if (owner[i] >= 0) {
      const Rgba m = colourMap((samples[static_cast<std::size_t>(owner[i])].value - lo) / span);
      const float keep = 0.2f * lum[i];
      rgb[0] = 0.8f * m.r + keep;
      rgb[1] = 0.8f * m.g + keep;
      rgb[2] = 0.8f * m.b + keep;
    }
    for (int ch = 0; ch < 3; ++ch) t.rgb[3 * i + static_cast<std::size_t>(ch)] = static_cast<std::uint8_t>(std::clamp(rgb[ch], 0.0f, 1.0f) * 255.0f + 0.5f);
  }
  return t;
}

}  // namespace lnss::render
