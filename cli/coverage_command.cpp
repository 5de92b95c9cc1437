// `lnss coverage`: what users on the Moon get from the scene's LNSS satellites: availability,
// DOP and position error per site (docs/guide.md, "lnss coverage").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/pipeline/coverage.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/render/views.hpp"
#include "lnss/study/report.hpp"
#include "lnss/timing/clock.hpp"
#include "lnss/scene/scene.hpp"
#include "mpi.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

namespace fs = std::filesystem;

//! The metric draped on the scene's Moon mesh (an equirectangular texture over the shipped lunar
//! map: each site's value over a disc reaching its nearest neighbour), with a colour bar.
void renderMetric(const pipeline::CoverageResult& c, const pipeline::BodyShapes& bodies, const std::string& metric, const fs::path& png) {
  const std::size_t n = c.sites.size();
  std::vector<render::DrapeSample> samples(n);
  double lo = 1e300, hi = -1e300, mean_lat = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    double v = 0.0;
    coverage::siteMetric(c.metrics[i], metric, v);
    samples[i] = {c.sites[i].lat_rad, c.sites[i].lon_rad, 0.0, v};
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    mean_lat += c.sites[i].lat_rad / static_cast<double>(n);
  }
  // Each disc reaches the site's nearest neighbour (the grid has no holes; an isolated site a
  // 100 km disc).
  for (std::size_t i = 0; i < n; ++i) {
    double nearest_cos = -1.0;  // the largest cosine is the nearest site; one acos per site
    const Eigen::Vector3d ui = c.sites[i].enu_me.col(2);
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i) nearest_cos = std::max(nearest_cos, ui.dot(c.sites[j].enu_me.col(2)));
    }
    samples[i].radius_rad = std::min(std::acos(std::clamp(nearest_cos, -1.0, 1.0)), 100e3 / coverage::kMoonRadius_m);
  }
  std::optional<render::Texture> base;
  if (fs::exists(render::kDefaultMoonTexture)) base = render::loadTexture(render::kDefaultMoonTexture);
  const render::Texture draped = render::drapeTexture(samples, lo, hi, base ? &*base : nullptr, 4096);
  render::OrbitPlot p;
  p.title = metric + " per site, " + std::to_string(n) + " sites, " + c.start.toIso8601(TimeScale::UTC, 0) + " + " +
            std::to_string(static_cast<long long>(c.step_s * static_cast<double>(c.epochs - 1) / 86400.0 + 0.5)) + " d";
  p.notes = {std::string("terrain: ") + (c.terrain ? "dem" : "sphere") + "; " + std::to_string(c.lnss.size()) +
                 " LNSS satellites; the value draped on the scene's Moon mesh (mean-Earth frame)",
             base ? std::string("under it: ") + render::kDefaultMoonTexture : std::string("under it: grey")};
  p.body_mesh = &bodies.moon;
  p.body_texture = &draped;
  for (std::size_t i = 0; i < n; ++i) {
    const coverage::Site& s = c.sites[i];
    if (!s.named) continue;
    render::Marker m;
    m.position_m = s.position_me_m + 2e3 * s.enu_me.col(2);  // just above the surface
    m.colour = {1.0f, 1.0f, 1.0f, 1.0f};
    m.size_px = 7.0f;
    m.label = s.name;
    p.markers.push_back(m);
  }
  // From below the south pole (above the north one) for a polar grid, else from the side.
  p.elevation_deg = mean_lat < -1.0 ? -89.0 : mean_lat > 1.0 ? 89.0 : 20.0;
  p.azimuth_deg = -90.0;
  // Lit from the viewer's side, so that the whole disc shows (the colours are the message).
  p.sun_direction = Eigen::Vector3d(0.0, mean_lat < -1.0 || mean_lat > 1.0 ? 0.0 : 1.0,
                                    mean_lat < -1.0 ? -1.0 : mean_lat > 1.0 ? 1.0 : 0.0);
  render::Renderer renderer({1280, 1080, 4});
  const render::Font font(render::findFont());
  render::Figure f = render::orbitFigure(p, 1280, 1080);
  // Zoomed on the sites: the view's height spans the farthest site from the view axis, twice
  // over, plus a margin (a polar cap fills the picture; a global grid shows the whole disc).
  const Eigen::Vector3d axis = (f.panels.front().camera.target_m - f.panels.front().camera.eye_m).normalized();
  double extent_m = 0.0;
  for (const coverage::Site& s : c.sites) extent_m = std::max(extent_m, (s.position_me_m - s.position_me_m.dot(axis) * axis).norm());
  f.panels.front().camera.ortho_height_m = std::min(f.panels.front().camera.ortho_height_m, std::max(2.5 * extent_m, 200e3));
  f.panels.front().axes.enabled = false;
  f.overlay.colour_bar.enabled = true;
  f.overlay.colour_bar.min = lo;
  f.overlay.colour_bar.max = hi > lo ? hi : lo + 1.0;
  f.overlay.colour_bar.label = metric;
  writeFileAtomically(png, render::encodePng(render::renderFigure(renderer, font, f)));
}

class CoverageCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "coverage",
        "Lunar-surface users: for every [[users]] site and [user_grid] point, the LNSS satellites above its mask "
        "on the lunar sphere, GDOP/PDOP/HDOP/VDOP/TDOP and the position error from each satellite's own UERE "
        "(its timing run). Writes DIR/summary.json, DIR/sites.csv and DIR/series_<site>.csv per named site.");
    c->add_option("--scene", scene_, "scene file (TOML) with [[lnss]] satellites and [[users]] / [user_grid]")->required();
    c->add_option("--out", out_, "output folder (created; files written atomically)")->required();
    c->add_option("--terrain", terrain_,
                  "the surface the sites stand on: sphere (default: the lunar sphere and each site's mask) or dem (the scene's "
                  "[shapes] moon = \"dem\" terrain: each site on the DEM surface, masked by its horizon)")
        ->check(CLI::IsMember({"sphere", "dem"}));
    c->add_option("--duration-days", duration_days_, "span [days] (default: the scene's)")->check(CLI::PositiveNumber);
    c->add_flag("--plots", plots_, "also draw maps of the per-site metrics into DIR/plots (gnuplot)");
    c->add_flag("--render", render_,
                "also render, off-screen (OSMesa), a metric of every site draped on the Moon's mesh with a colour bar "
                "(DIR/coverage_render.png; seen from below the pole for a polar grid)");
    c->add_option("--render-metric", render_metric_, "the metric --render drapes (a sites.csv column; default availability_ge4_percent)")
        ->check(CLI::IsMember(std::vector<std::string>(std::begin(coverage::kSiteMetricNames), std::end(coverage::kSiteMetricNames))));
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    Mpi mpi;
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    pipeline::checkCoverageScene(s, terrain_ == "dem");  // before the (seconds-long) setup
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    // A site outside the DEM is refused before the environment is built.
    if (terrain_ == "dem") pipeline::requireSitesOnTerrain(pipeline::sceneSites(s), bodies, s.file.string());
    const pipeline::Environment env(s);
    // Under mpirun each rank takes every size-th grid site (and all named ones); rank 0 gathers
    // the metrics (exact) and writes.
    pipeline::CoverageRun run = pipeline::runCoverage(env, bodies, terrain_ == "dem", mpi.rank, mpi.size);
    pipeline::CoverageResult& c = run.result;
    const double uere_s = run.uere_runs_s;
    const std::vector<std::string> parts = mpi.gather(pipeline::coveragePartText(c));
    if (mpi.rank != 0) return 0;
    pipeline::mergeCoverageParts(c, parts);
    const nlohmann::json j =
        pipeline::writeCoverage(c, out_, {{"uere_runs_s", uere_s}, {"ranks", mpi.size}, {"provenance", env.provenance()}});
    if (plots_) study::coverageMaps(out_, c);
    if (render_) renderMetric(c, bodies, render_metric_, fs::path(out_) / "coverage_render.png");
    std::cout << nlohmann::json{{"out", out_}, {"sites", j["sites"]}, {"over_sites", j["over_sites"]}, {"lnss", j["lnss"]}}.dump(2)
              << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, terrain_ = "sphere", render_metric_ = "availability_ge4_percent";
  double duration_days_ = 0.0;
  bool plots_ = false, render_ = false;
  std::vector<std::string> data_dirs_;
};

}  // namespace

std::unique_ptr<Subcommand> makeCoverageCommand() { return std::make_unique<CoverageCommand>(); }

}  // namespace lnss::cli
