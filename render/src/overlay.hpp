// Internal: the 2-D pass of Renderer (text, legend, colour bar, scale bar) and axis ticks.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "lnss/render/renderer.hpp"

namespace lnss::render {

struct AxisTick {
  int axis = 0;
  Eigen::Vector3d position_m;
  std::string text;
  bool is_name = false;  //!< the axis name at its end, not a tick
};
//! Ticks every round step (or axes.tick_m) with km labels, and the names past the axis ends.
std::vector<AxisTick> axisTicks(const Axes& axes);
//! "384 400" (km, thin-space groups) or "2.5" below 1000 km when not whole.
std::string kmLabel(double m);
//! Draws panel titles, marker and axis labels, scale bars, panel borders, then the overlay.
//! `visible(panel index, point)`: whether the point is in front of everything drawn there.
void drawOverlay(Image& img, const Scene3D& scene, std::span<const Panel> panels, const Overlay& overlay,
                 const Font& font, const std::function<bool(std::size_t, const Eigen::Vector3d&)>& visible);

}  // namespace lnss::render
