// `lnss export`: the scene as CZML for Cesium (DIR/scene.czml, lnss/czml/czml.hpp) and, with
// --viewer, the offline 3D viewer page beside it (DIR/index.html, DIR/Cesium/).
#include <chrono>
#include <iostream>

#include "lnss/core/error.hpp"
#include "lnss/czml/czml.hpp"
#include "lnss/render/views.hpp"
#include "lnss/scene/scene.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

class ExportCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "export",
        "Write the scene as CZML (DIR/scene.czml) for Cesium: the LNSS and GNSS satellites (sampled "
        "positions, Moon-centred, Moon mean-Earth frame as FIXED), the Earth and Moon, and every GNSS -> LNSS "
        "line of sight shown while unblocked, coloured by C/N0. --viewer adds the offline 3D viewer page.");
    c->add_option("--scene", scene_, "scene file (TOML)")->required();
    c->add_option("--out", out_, "output folder (created; files written atomically)")->required();
    c->add_option("--satellite", satellites_, "LNSS satellites to export (default: all of the scene)");
    c->add_option("--duration-days", duration_days_, "span [days] from the scene's start (default: 1, or the scene's if shorter)");
    c->add_option("--step-s", step_s_, "sampling and visibility grid step [s] (default: the scene's)");
    c->add_option("--engine", engine_, "line-of-sight engine: embree (default), analytic, cgal")
        ->check(CLI::IsMember({"embree", "analytic", "cgal"}));
    c->add_flag("--viewer", viewer_,
                "also write the offline viewer (index.html, viewer.js, textures, CesiumJS from web/node_modules; "
                "open it through a local web server, e.g. python3 -m http.server -d DIR)");
    c->add_option("--moon-texture", moon_tex_, std::string("lunar map for the viewer's globe (default ") + render::kDefaultMoonTexture + ")");
    c->add_option("--earth-texture", earth_tex_, std::string("Earth map for the viewer (default ") + render::kDefaultEarthTexture + ")");
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    const auto t0 = std::chrono::steady_clock::now();
    // Options first, the scene afterwards (InputError names the option).
    if (step_s_ && !(*step_s_ > 0.0)) throw InputError("--step-s", 0, "step_s", "a positive step [s]", "got " + std::to_string(*step_s_));
    if (duration_days_ && !(*duration_days_ > 0.0))
      throw InputError("--duration-days", 0, "duration_days", "a positive span [days]", "got " + std::to_string(*duration_days_));
    scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    if (step_s_) s.scenario.step = Duration::seconds(*step_s_);
    const Duration one_day = Duration::days(1.0);
    if (duration_days_) s.scenario.duration = Duration::days(*duration_days_);
    else if (one_day < s.scenario.duration) s.scenario.duration = one_day;
    if (s.scenario.duration < s.scenario.step * std::int64_t{2})
      throw InputError("--duration-days", 0, "duration_days", "a span of at least two steps (" +
                       std::to_string(2 * s.scenario.step.toSeconds()) + " s)");
    czml::ExportSettings es;
    for (const std::string& n : satellites_) es.satellites.push_back(s.resolveLnss(n, "--satellite").name);
    es.engine = pipeline::occlusionEngineFromString(engine_);
    czml::ViewerAssets assets;
    if (viewer_) assets = czml::findViewerAssets(LNSS_SOURCE_DIR);  // before the long part
    const pipeline::Environment env(s);
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    czml::Export e = czml::exportScene(env, bodies, pipeline::RunSpan::of(s), es);
    e.summary["czml_bytes"] = czml::writeCzml(e.document, out_);
    e.summary["out"] = (std::filesystem::path(out_) / "scene.czml").string();
    if (viewer_) {
      czml::writeViewer(out_, assets, {moon_tex_, earth_tex_}, /*require_cesium=*/true);
      e.summary["viewer"] = (std::filesystem::path(out_) / "index.html").string();
    }
    e.summary["stage_times_s"]["total_command"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << e.summary.dump(2) << "\n";
    return 0;
  }

 private:
  std::string scene_, out_, engine_ = "embree", moon_tex_ = render::kDefaultMoonTexture,
                            earth_tex_ = render::kDefaultEarthTexture;
  std::optional<double> duration_days_, step_s_;
  std::vector<std::string> satellites_, data_dirs_;
  bool viewer_ = false;
};

}  // namespace

std::unique_ptr<Subcommand> makeExportCommand() { return std::make_unique<ExportCommand>(); }

}  // namespace lnss::cli
