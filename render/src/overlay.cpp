#include "overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lnss::render {

std::string kmLabel(double m) {
  const double km = m / 1000.0;
  if (std::abs(km) >= 1000.0 || km == std::round(km)) {
    const long v = std::lround(km);
    const std::string digits = std::to_string(std::labs(v));
    std::string out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (i && (digits.size() - i) % 3 == 0) out += "\u2009";
      out += digits[i];
    }
    return (v < 0 ? "\u2212" : "") + out;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", km);
  return buf;
}

std::vector<AxisTick> axisTicks(const Axes& axes) {
  std::vector<AxisTick> out;
  const double step = axes.tick_m > 0 ? axes.tick_m : niceStep(axes.length_m, 4);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
    for (int i = 1; i * step <= axes.length_m * 1.0001; ++i)
      out.push_back({k, axes.origin_m + e * (i * step), kmLabel(i * step), false});
    out.push_back({k, axes.origin_m + e * (axes.length_m * 1.07), axes.names[k], true});
  }
  return out;
}

namespace {

void hline(Image& img, int x0, int x1, int y, int thick, Rgba c, int dash = 0) {
  for (int x = x0; x < x1; ++x) {
    if (dash > 0 && ((x - x0) / dash) % 2 == 1) continue;
    img.fillRect(x, y - thick / 2, x + 1, y - thick / 2 + thick, c);
  }
}

void disc(Image& img, int cx, int cy, float r, Rgba c) {
  const int R = static_cast<int>(std::ceil(r)) + 1;
  for (int dy = -R; dy <= R; ++dy)
    for (int dx = -R; dx <= R; ++dx) {
      const float d = std::sqrt(static_cast<float>(dx * dx + dy * dy));
      const float cov = std::clamp(r + 0.5f - d, 0.0f, 1.0f);  // 1-pixel anti-aliased edge
      if (cov > 0) img.blend(cx + dx, cy + dy, c, cov);
    }
}

void frame(Image& img, const Panel& p, Rgba c) {
  img.fillRect(p.x, p.y, p.x + p.width, p.y + 1, c);
  img.fillRect(p.x, p.y + p.height - 1, p.x + p.width, p.y + p.height, c);
  img.fillRect(p.x, p.y, p.x + 1, p.y + p.height, c);
  img.fillRect(p.x + p.width - 1, p.y, p.x + p.width, p.y + p.height, c);
}

}  // namespace

void drawOverlay(Image& img, const Scene3D& scene, std::span<const Panel> panels, const Overlay& overlay,
                 const Font& font, const std::function<bool(std::size_t, const Eigen::Vector3d&)>& visible) {
  const int fs = overlay.font_px > 0 ? overlay.font_px : std::max(9, img.height / 60);
  const Rgba white{0.95f, 0.95f, 0.95f, 1.0f};
  const Rgba grey{0.7f, 0.7f, 0.7f, 1.0f};
  const int title_h = overlay.title.empty() ? 0 : static_cast<int>(fs * 1.9);

  for (std::size_t k = 0; k < panels.size(); ++k) {
    const Panel& p = panels[k];
    const auto inside = [&](const Eigen::Vector2d& q) {
      return q.x() >= 0 && q.y() >= 0 && q.x() < p.width && q.y() < p.height;
    };
    // Marker labels, right of the marker.
    for (const Marker& mk : scene.markers) {
      if (mk.label.empty() || !p.marker_labels || !(mk.layers & p.layers)) continue;
      bool front = false;
      const Eigen::Vector2d q = p.camera.project(mk.position_m, p.width, p.height, &front);
      if (!front || !inside(q) || !visible(k, mk.position_m)) continue;
      font.drawOutlined(img, p.x + static_cast<int>(q.x() + mk.size_px * 0.6 + 2),
                        p.y + static_cast<int>(q.y() + fs * 0.35), mk.label, std::max(8, fs * 4 / 5), white);
    }
    if (p.axes.enabled) {
      for (const AxisTick& t : axisTicks(p.axes)) {
        bool front = false;
        const Eigen::Vector2d q = p.camera.project(t.position_m, p.width, p.height, &front);
        if (!front || !inside(q) || !visible(k, t.position_m)) continue;
        const int size = t.is_name ? fs : std::max(8, fs * 7 / 10);
        font.drawOutlined(img, p.x + static_cast<int>(q.x()) + 4, p.y + static_cast<int>(q.y()) - 4, t.text, size,
                          t.is_name ? white : grey);
      }
    }
    if (p.scale_bar && p.camera.projection == Camera::Projection::Orthographic) {
      const double mpp = p.camera.metresPerPixel(p.height);
      const double len_m = niceStep(mpp * p.width * 0.22, 1);
      const int len_px = static_cast<int>(std::lround(len_m / mpp));
      const int x0 = p.x + fs, y0 = p.y + p.height - fs;
      hline(img, x0, x0 + len_px, y0, 3, white);
      img.fillRect(x0, y0 - fs / 3, x0 + 2, y0 + 2, white);
      img.fillRect(x0 + len_px - 2, y0 - fs / 3, x0 + len_px, y0 + 2, white);
      font.drawOutlined(img, x0, y0 - fs / 2, kmLabel(len_m) + " km", std::max(8, fs * 4 / 5), white);
    }
    if (!p.title.empty()) {
      const int ty = p.y + (p.y < title_h ? title_h : 0) + static_cast<int>(fs * 1.4);
      font.drawOutlined(img, p.x + fs / 2 + 2, ty, p.title, fs, white);
    }
    if (panels.size() > 1) frame(img, p, Rgba{0.35f, 0.35f, 0.4f, 1.0f});
  }

  if (!overlay.title.empty()) font.drawOutlined(img, fs / 2 + 2, static_cast<int>(fs * 1.45), overlay.title, fs * 6 / 5, white);
  for (std::size_t i = 0; i < overlay.notes.size(); ++i) {
    const int y = img.height - static_cast<int>(static_cast<double>(overlay.notes.size() - i) * fs * 1.25) + fs / 2;
    font.drawOutlined(img, img.width - font.width(overlay.notes[i], std::max(8, fs * 4 / 5)) - fs / 2, y,
                      overlay.notes[i], std::max(8, fs * 4 / 5), grey);
  }

  if (overlay.legend.empty() && !overlay.colour_bar.enabled) return;
  // Legend box: swatch + text per row, sized to its widest row.
  const int row_h = static_cast<int>(fs * 1.45), sw = fs * 2;
  int text_w = 0;
  for (const auto& e : overlay.legend) text_w = std::max(text_w, font.width(e.text, fs));
  if (overlay.colour_bar.enabled) text_w = std::max({text_w, font.width(overlay.colour_bar.label, fs), fs * 11});
  const int box_w = sw + text_w + fs * 2;
  const int bar_h = overlay.colour_bar.enabled ? fs * 5 : 0;
  const int box_h = static_cast<int>(overlay.legend.size()) * row_h + bar_h + fs;
  const int bx = overlay.legend_x >= 0 ? overlay.legend_x : img.width - box_w - fs / 2;
  const int by = overlay.legend_y >= 0 ? overlay.legend_y : fs / 2;
  img.fillRect(bx, by, bx + box_w, by + box_h, Rgba{0.0f, 0.0f, 0.0f, 0.6f});
  int y = by + fs / 2 + row_h / 2;
  for (const auto& e : overlay.legend) {
    const int sx = bx + fs / 2;
    if (e.kind == LegendEntry::Kind::Line)
      hline(img, sx, sx + sw, y, 3, e.colour, e.style == LineStyle::Dashed ? fs / 3 : 0);
    else if (e.kind == LegendEntry::Kind::Marker)
      disc(img, sx + sw / 2, y, static_cast<float>(fs) * 0.35f, e.colour);
    const int tx = e.kind == LegendEntry::Kind::Text ? sx : sx + sw + fs / 2;
    font.draw(img, tx, y + fs * 35 / 100, e.text, fs, e.kind == LegendEntry::Kind::Text ? grey : white);
    y += row_h;
  }
  if (overlay.colour_bar.enabled) {
    const ColourBar& cb = overlay.colour_bar;
    const int x0 = bx + fs / 2, x1 = bx + box_w - fs / 2, y0 = y - row_h / 2 + fs / 3;
    font.draw(img, x0, y0 + fs, cb.label, fs, white);
    const int gy = y0 + fs * 22 / 10;
    for (int x = x0; x < x1; ++x)
      img.fillRect(x, gy, x + 1, gy + fs * 8 / 10, colourMap(static_cast<double>(x - x0) / std::max(1, x1 - x0 - 1)));
    for (const auto& [v, text] : cb.marks) {
      const double f = (v - cb.min) / std::max(cb.max - cb.min, 1e-9);
      if (f < 0 || f > 1) continue;
      const int mx = x0 + static_cast<int>(std::lround(f * (x1 - x0 - 1)));
      img.fillRect(mx - 1, gy - fs / 4, mx + 1, gy + fs * 8 / 10 + fs / 4, white);
      char val[32];
      std::snprintf(val, sizeof val, "%.0f", v);
      const int small = std::max(8, fs * 4 / 5);
      font.draw(img, mx - font.width(val, small) / 2, gy + fs * 8 / 10 + fs, val, small, white);
      font.draw(img, mx + 4, gy - fs / 3, text, small, grey);
    }
    char lo[32], hi[32];
    std::snprintf(lo, sizeof lo, "%.0f", cb.min);
    std::snprintf(hi, sizeof hi, "%.0f", cb.max);
    const int ly = gy + fs * 8 / 10 + fs;
    font.draw(img, x0, ly, lo, std::max(8, fs * 4 / 5), grey);
    font.draw(img, x1 - font.width(hi, std::max(8, fs * 4 / 5)), ly, hi, std::max(8, fs * 4 / 5), grey);
  }
}

}  // namespace lnss::render
