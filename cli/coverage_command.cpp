// `lnss coverage`: what users on the Moon get from the scene's LNSS satellites: availability,
// DOP and position error per site (docs/guide.md, "lnss coverage").
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/pipeline/coverage.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/study/report.hpp"
#include "lnss/timing/clock.hpp"
#include "lnss/scene/scene.hpp"
#include "mpi.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

namespace fs = std::filesystem;

// The sites' >= 4 availability draped on the Moon: one marker per site just above the mesh,
// coloured from the lowest (dark) to the highest (bright) value, the colour range in the notes.
void renderAvailability(const pipeline::CoverageResult& c, const pipeline::BodyShapes& bodies, const fs::path& png) {
  double lo = 1e300, hi = -1e300, mean_lat = 0.0;
  for (std::size_t i = 0; i < c.sites.size(); ++i) {
    lo = std::min(lo, c.metrics[i].availability_ge4_percent);
    hi = std::max(hi, c.metrics[i].availability_ge4_percent);
    mean_lat += c.sites[i].lat_rad / static_cast<double>(c.sites.size());
  }
  render::OrbitPlot p;
  p.title = "availability of a 4-satellite fix per site, " + std::to_string(c.sites.size()) + " sites, " + c.start.toIso8601(TimeScale::UTC, 0) +
            " + " + std::to_string(static_cast<long long>(c.step_s * static_cast<double>(c.epochs - 1) / 86400.0 + 0.5)) + " d";
  char range[160];
  std::snprintf(range, sizeof range, "colour: %.2f %% (dark) .. %.2f %% (bright); terrain: %s", lo, hi, c.terrain ? "dem" : "sphere");
  p.notes = {range, "Moon mesh in the mean-Earth frame (the scene's [shapes])"};
  p.body_mesh = &bodies.moon;
  p.body_colour = {0.55f, 0.55f, 0.55f, 1.0f};
  for (std::size_t i = 0; i < c.sites.size(); ++i) {
    render::Marker m;
    const coverage::Site& s = c.sites[i];
    m.position_m = s.position_me_m + 2e3 * s.enu_me.col(2);  // just above the surface
    m.colour = render::colourMap(hi > lo ? (c.metrics[i].availability_ge4_percent - lo) / (hi - lo) : 0.5);
    m.size_px = s.named ? 9.0f : 5.0f;
    if (s.named) m.label = s.name;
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
  const render::Figure f = render::orbitFigure(p, 1280, 1080);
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
                "also render, off-screen (OSMesa), each site's >= 4 availability as a coloured marker on the Moon's mesh "
                "(DIR/coverage_render.png; seen from below the pole for a polar grid)");
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    Mpi mpi;
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (duration_days_ > 0) s.scenario.duration = Duration::days(duration_days_);
    pipeline::sceneSites(s);  // refuses a scene without users before the (seconds-long) setup
    if (s.lnss.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite for coverage", "none");
    timing::builtinClock(s.coverage.clock);  // an unknown [coverage] clock, likewise
    if (terrain_ == "dem" && s.shapes.moon != scene::ShapesChoice::Moon::Dem)
      throw InputError(s.file.string(), 0, "shapes.moon", "moon = \"dem\" (with moon_dem) for --terrain dem", "the scene's Moon is not a DEM");
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    if (terrain_ == "dem") pipeline::requireSitesOnTerrain(pipeline::sceneSites(s), bodies, s.file.string());
    const pipeline::Environment env(s);
    const pipeline::RunSpan span = pipeline::RunSpan::of(s);
    const pipeline::SharedGeometry geo = pipeline::prepareGeometry(env, bodies, pipeline::OcclusionEngine::Embree, span);
    std::vector<std::pair<std::string, orbit::Trajectory>> trajs;
    for (const auto& o : s.lnss) trajs.emplace_back(o.name, pipeline::propagateOver(env.lnss(o.name), s, span));
    double uere_s = 0.0;
    const std::vector<double> uere = pipeline::lnssUere(env, geo, span, trajs, &uere_s);
    // Under mpirun each rank takes every size-th grid site (and all named ones); rank 0 gathers
    // the metrics (exact) and writes.
    pipeline::CoverageResult c =
        pipeline::computeCoverage(env, geo, span, trajs, uere, terrain_ == "dem" ? &bodies : nullptr, mpi.rank, mpi.size);
    const std::vector<std::string> parts = mpi.gather(pipeline::coveragePartText(c));
    if (mpi.rank != 0) return 0;
    pipeline::mergeCoverageParts(c, parts);
    const nlohmann::json j =
        pipeline::writeCoverage(c, out_, {{"uere_runs_s", uere_s}, {"ranks", mpi.size}, {"provenance", env.provenance()}});
    if (plots_) study::coverageMaps(out_, c);
    if (render_) renderAvailability(c, bodies, fs::path(out_) / "coverage_render.png");
    std::cout << nlohmann::json{{"out", out_}, {"sites", j["sites"]}, {"over_sites", j["over_sites"]}, {"lnss", j["lnss"]}}.dump(2)
              << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, terrain_ = "sphere";
  double duration_days_ = 0.0;
  bool plots_ = false, render_ = false;
  std::vector<std::string> data_dirs_;
};

}  // namespace

std::unique_ptr<Subcommand> makeCoverageCommand() { return std::make_unique<CoverageCommand>(); }

}  // namespace lnss::cli
