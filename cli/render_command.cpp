// `lnss render`: pictures of a scene (visibility snapshot, view from the LNSS, orbit plots),
// optionally as a time-lapse. A thin driver: options -> render::SceneViews (what to draw, from
// the pipeline) -> PNG files (and an MP4 when ffmpeg is on PATH).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/render/renderer.hpp"
#include "lnss/render/views.hpp"
#include "lnss/scene/scene.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

namespace fs = std::filesystem;

bool onPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p = path;
  for (std::size_t a = 0; a <= p.size();) {
    const std::size_t b = std::min(p.find(':', a), p.size());
    const fs::path cand = fs::path(p.substr(a, b - a)) / exe;
    if (access(cand.c_str(), X_OK) == 0) return true;
    a = b + 1;
  }
  return false;
}

class RenderCommand final : public Subcommand {
 public:
  CLI::App* add(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "render",
        "Draw a scene off-screen (OSMesa) to PNG: a visibility snapshot (Earth, Moon, LNSS, GPS, lines "
        "of sight, blocked ones dashed with the blocking body in the legend), the view from the LNSS "
        "toward Earth, or orbit plots. With --span-s, a time-lapse of numbered PNGs (and an MP4 if "
        "ffmpeg is on PATH).");
    c->add_option("--scene", scene_, "scene file (TOML)")->required();
    c->add_option("--utc", utc_, "epoch, ISO 8601 (UTC unless a scale suffix is given), inside the scene span")->required();
    c->add_option("--out", out_, "output PNG (written atomically); with --span-s: OUT_0000.png, ...")->required();
    c->add_option("--width", width_, "image width [pixels] (default 1920)");
    c->add_option("--height", height_, "image height [pixels] (default 1080)");
    c->add_option("--view", view_, "snapshot (default), lnss, orbits, nrho-rotating or gps-shell")
        ->check(CLI::IsMember({"snapshot", "lnss", "orbits", "nrho-rotating", "gps-shell"}));
    c->add_option("--satellite", satellite_, "LNSS satellite of the scene (default: the first; nrho-rotating: the first NRHO)");
    c->add_option("--span-s", span_s_, "time-lapse span [s] from --utc (0: one picture)")->check(CLI::NonNegativeNumber);
    c->add_option("--frame-step-s", step_s_, "time-lapse step [s] (default 600)")->check(CLI::PositiveNumber);
    c->add_option("--earth-texture", earth_tex_, std::string("Earth map (equirectangular JPEG/PNG) or 'none' for shaded (default ") + render::kDefaultEarthTexture + ")");
    c->add_option("--moon-texture", moon_tex_, std::string("Moon map or 'none' (default ") + render::kDefaultMoonTexture + ")");
    c->add_option("--main-lobe-deg", main_lobe_deg_,
                  "GPS main-lobe half-angle drawn in the LNSS view [deg] (default: the first null of each "
                  "block's transmit pattern in the scene's link budget; 0: no beams)")
        ->check(CLI::Range(0.0, 90.0));
    c->add_option("--side-lobe-deg", side_lobe_deg_,
                  "outer edge of the first GPS side lobe drawn [deg] (default: the pattern's second null; 0: none)")
        ->check(CLI::Range(0.0, 90.0));
    c->add_option("--samples", samples_, "MSAA samples (default 4)")->check(CLI::Range(1, 16));
    c->add_option("--data-dir", data_dirs_, "extra folders to resolve the scene's relative paths");
    return c;
  }

  int run() override {
    // Cheap checks first (size, texture, font), then the scene (which may take seconds).
    const render::View view = render::viewFromString(view_);
    render::Renderer renderer({width_, height_, samples_});
    const render::Font font(render::findFont());
    const fs::path out = out_;
    if (out.extension() != ".png") throw UsageError("--out: expected a .png file name, got '" + out_ + "'");
    const Epoch t0 = [&] {
      try {
        return Epoch::parse(utc_, TimeScale::UTC);
      } catch (const InputError& e) {
        throw InputError("--utc", 0, e.field(), e.expected(), "got '" + utc_ + "'");
      }
    }();
    const scene::SceneSettings s = scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()});
    const scene::LnssSatellite& sat = render::viewSatellite(s, view, satellite_);
    const pipeline::Environment env(s);
    const pipeline::BodyShapes bodies = pipeline::buildBodyShapes(s);
    render::ViewSettings vs;
    vs.width_px = width_;
    vs.height_px = height_;
    vs.earth_texture = earth_tex_;
    vs.moon_texture = moon_tex_;
    vs.main_lobe_deg = main_lobe_deg_;
    vs.side_lobe_deg = side_lobe_deg_;
    render::SceneViews views(env, bodies, vs);
    views.prepare(view, sat, t0, t0 + Duration::seconds(span_s_));

    std::vector<std::string> written;
    const auto writePng = [&](const fs::path& path, const render::Image& img) {
      writeFileAtomically(path, render::encodePng(img));
      written.push_back(path.string());
    };
    if (span_s_ <= 0) {
      writePng(out, render::renderFigure(renderer, font, views.figure(t0)));
    } else {
      const auto n = static_cast<long>(std::floor(span_s_ / step_s_ + 1e-9));
      for (long i = 0; i <= n; ++i) {
        char suffix[32];
        std::snprintf(suffix, sizeof suffix, "_%04ld.png", i);
        const fs::path frame = out.parent_path() / (out.stem().string() + suffix);
        writePng(frame, render::renderFigure(renderer, font, views.figure(t0 + Duration::seconds(step_s_ * static_cast<double>(i)))));
        std::cerr << "lnss render: " << frame.string() << "\n";
      }
      if (onPath("ffmpeg")) {
        const fs::path mp4 = out.parent_path() / (out.stem().string() + ".mp4");
        const fs::path tmp = out.parent_path() / (out.stem().string() + ".tmp.mp4");
        const std::string cmd = "ffmpeg -y -loglevel error -framerate 10 -i '" +
                                (out.parent_path() / (out.stem().string() + "_%04d.png")).string() +
                                "' -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' '" + tmp.string() + "'";
        if (std::system(cmd.c_str()) != 0) throw Error("ffmpeg failed: " + cmd);
        fs::rename(tmp, mp4);
        written.push_back(mp4.string());
      } else {
        std::cerr << "lnss render: ffmpeg is not on PATH; no MP4 (the numbered PNGs are the time-lapse)\n";
      }
    }
    nlohmann::json summary = {{"view", view_}, {"satellite", sat.name}, {"width", width_}, {"height", height_},
                              {"msaa_samples", renderer.samples()}, {"gl", renderer.glVersion()}, {"files", written}};
    if (!views.lastLines().is_null()) summary["lines_of_sight"] = views.lastLines();  // of the last picture
    std::cout << summary.dump(2) << "\n";
    return 0;
  }

 private:
  std::string scene_, utc_, out_, view_ = "snapshot", satellite_, earth_tex_ = render::kDefaultEarthTexture,
                                  moon_tex_ = render::kDefaultMoonTexture;
  int width_ = 1920, height_ = 1080, samples_ = 4;
  double span_s_ = 0.0, step_s_ = 600.0, main_lobe_deg_ = -1.0, side_lobe_deg_ = -1.0;  // < 0: from the pattern
  std::vector<std::string> data_dirs_;
};

}  // namespace

std::unique_ptr<Subcommand> makeRenderCommand() { return std::make_unique<RenderCommand>(); }

}  // namespace lnss::cli
