// `lnss render`: pictures of a scene (visibility snapshot, view from the LNSS, orbit plots),
// optionally as a time-lapse. The glue between the Context (states, poses, blocking) and the
// pure drawing layer lnss::render: every state is computed here, in one common frame.
#include <cmath>
#include <numbers>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <unistd.h>

#include "lnss/core/atomic_file.hpp"
#include "lnss/context/context.hpp"
#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/link/link_budget.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/render/figures.hpp"
#include "lnss/scene/scene.hpp"
#include "lnss/visibility/visibility.hpp"
#include "subcommand.hpp"

namespace lnss::cli {
namespace {

namespace fs = std::filesystem;
using render::Rgba;

constexpr const char* kEarthTexture = "/usr/share/xplanet/images/earth.jpg";        // xplanet-images
constexpr const char* kMoonTexture = "/usr/share/openuniverse/textures/moon.jpg";   // openuniverse-common
constexpr double kNrhoPeriod_s = 7.0 * 86400.0;  // the L2 southern NRHO of the paper: ~6.95-7.0 d

// The paper's orbit figure colours; other names take the next colour of a fixed palette.
Rgba orbitColour(const std::string& name, std::size_t index) {
  if (name == "ELFO") return {1.0f, 0.55f, 0.0f, 1};
  if (name == "NRHO") return {0.15f, 0.8f, 0.25f, 1};
  if (name == "LLO") return {1.0f, 0.1f, 1.0f, 1};
  if (name == "PCO") return {0.25f, 0.5f, 1.0f, 1};
  static const Rgba palette[] = {{0.9f, 0.9f, 0.2f, 1}, {0.2f, 0.9f, 0.9f, 1}, {0.9f, 0.4f, 0.4f, 1}};
  return palette[index % 3];
}

// The beam of a transmit pattern along azimuth 0: the main lobe ends at the first null, the
// first side lobe at the second. A null is a local minimum of the gain at least 10 dB below the
// pattern's peak (the shallow dip near boresight that shapes the Earth coverage is not one).
// 0.1 deg scan to 90 deg; a pattern without nulls gives 0 (no cone drawn).
std::pair<double, double> beamEdges(const link::AntennaPattern& p) {
  std::vector<double> g(901);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = p.gain_dbi(0.1 * static_cast<double>(i) * std::numbers::pi / 180.0, 0.0);
  const double peak = *std::max_element(g.begin(), g.end());
  std::vector<double> nulls;
  for (std::size_t i = 1; i + 1 < g.size() && nulls.size() < 2; ++i)
    if (g[i] < g[i - 1] && g[i] <= g[i + 1] && g[i] < peak - 10.0) nulls.push_back(0.1 * static_cast<double>(i));
  return {nulls.size() > 0 ? nulls[0] : 0.0, nulls.size() > 1 ? nulls[1] : 0.0};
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
    c->add_option("--earth-texture", earth_tex_, std::string("Earth map (equirectangular JPEG/PNG) or 'none' for shaded (default ") + kEarthTexture + ")");
    c->add_option("--moon-texture", moon_tex_, std::string("Moon map or 'none' (default ") + kMoonTexture + ")");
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

  int run() override;
  //! Draws `view` of scene `s` at its start into `out` (the study's renders/), printing nothing.
  //! `shared` / `tracks`: a Context and trajectories to use instead of building them (the
  //! study's); tracks are taken only where they cover the span a picture needs.
  void drawForStudy(const scene::SceneSettings& s, const std::string& view, const std::string& satellite,
                    const fs::path& out, render::Renderer& renderer, const render::Font& font, const Context* shared,
                    const std::map<std::string, orbit::Trajectory>* tracks) {
    view_ = view;
    satellite_ = satellite;
    out_ = out.string();
    width_ = renderer.width();
    height_ = renderer.height();
    quiet_ = true;
    if (shared && !ctx_) ctx_ = shared;
    shared_tracks_ = tracks;
    draw(s, s.scenario.start, renderer, font);
  }

 private:
  int draw(const scene::SceneSettings& s, const Epoch& t0, render::Renderer& renderer, const render::Font& font);
  bool quiet_ = false;
  std::string scene_, utc_, out_, view_ = "snapshot", satellite_, earth_tex_ = kEarthTexture, moon_tex_ = kMoonTexture;
  int width_ = 1920, height_ = 1080, samples_ = 4;
  double span_s_ = 0.0, step_s_ = 600.0, main_lobe_deg_ = -1.0, side_lobe_deg_ = -1.0;  // < 0: from the pattern
  std::vector<std::string> data_dirs_;

  // Per-run state for the frames of a time-lapse.
  const Context* ctx_ = nullptr;  //!< own_ctx_ or a shared one
  std::optional<Context> own_ctx_;
  const std::map<std::string, orbit::Trajectory>* shared_tracks_ = nullptr;
  const scene::LnssOrbitSettings* orbit_ = nullptr;
  std::optional<render::Texture> earth_texture_, moon_texture_;
  bool earth_loaded_ = false, moon_loaded_ = false;
  std::unique_ptr<shapes::Occluder> occluder_;
  std::map<std::string, orbit::Trajectory> tracks_;
  std::optional<visibility::VisibilityModel> vis_;  //!< lines of sight + C/N0 of the chosen LNSS
  nlohmann::json lines_ = nullptr;                  //!< counts of the last snapshot's lines
  Epoch first_, last_;

  render::Figure figureAt(const Epoch& t);
  render::Figure snapshot(const Epoch& t, bool lnss_only);
  render::Figure orbits(const Epoch& t);
  render::Figure nrhoRotating(const Epoch& t);
  render::Figure gpsShell(const Epoch& t);
  double periodOf(const scene::LnssOrbitSettings& o) const;
  //! The orbit's MoonInertial trajectory over [first_ - period, last_ + period] within the scene.
  const orbit::Trajectory& track(const scene::LnssOrbitSettings& o);
  std::vector<Eigen::Vector3d> sample(const scene::LnssOrbitSettings& o, const Epoch& a, const Epoch& b, int n);
  shapes::BodyPose pose(const shapes::TriangleMesh& mesh, FrameId common, const Epoch& t, const Eigen::Vector3d& centre) const {
    return {ctx_->frames().rotation(mesh.frame, common, t), centre};
  }
  const render::Texture* earthTex() const { return earth_texture_ ? &*earth_texture_ : nullptr; }
  const render::Texture* moonTex() const { return moon_texture_ ? &*moon_texture_ : nullptr; }
};

Epoch clampEpoch(const Epoch& t, const Epoch& lo, const Epoch& hi) {
  if ((t - lo).toSeconds() < 0) return lo;
  if ((t - hi).toSeconds() > 0) return hi;
  return t;
}

double RenderCommand::periodOf(const scene::LnssOrbitSettings& o) const {
  if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) return kNrhoPeriod_s;
  const PosVel x = ctx_->initialMci(o);
  const double energy = 0.5 * x.velocity_mps.squaredNorm() - constants::kMoonGm_m3ps2 / x.position_m.norm();
  if (energy >= 0) return 86400.0;  // not bound in two-body terms: draw a day
  const double a = -constants::kMoonGm_m3ps2 / (2.0 * energy);
  return 2.0 * std::numbers::pi * std::sqrt(a * a * a / constants::kMoonGm_m3ps2);
}

const orbit::Trajectory& RenderCommand::track(const scene::LnssOrbitSettings& o) {
  auto it = tracks_.find(o.name);
  if (it != tracks_.end()) return it->second;
  const auto& sc = ctx_->scene().scenario;
  const double p = periodOf(o);
  const Epoch a = clampEpoch(first_ - Duration::seconds(p), sc.start, sc.stop());
  const Epoch b = clampEpoch(last_ + Duration::seconds(p), sc.start, sc.stop());
  const Duration step = Duration::seconds(std::clamp(p / 720.0, 10.0, 600.0));
  if (shared_tracks_) {
    const auto sh = shared_tracks_->find(o.name);
    if (sh != shared_tracks_->end() && sh->second.span().first <= a && sh->second.span().second >= b) return sh->second;
  }
  return tracks_.emplace(o.name, ctx_->lnssTrajectory(o, a, b, step)).first->second;
}

std::vector<Eigen::Vector3d> RenderCommand::sample(const scene::LnssOrbitSettings& o, const Epoch& a0, const Epoch& b0, int n) {
  const orbit::Trajectory& tr = track(o);
  const Epoch a = clampEpoch(a0, tr.span().first, tr.span().second);
  const Epoch b = clampEpoch(b0, tr.span().first, tr.span().second);
  const double len = (b - a).toSeconds();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= n; ++i) pts.push_back(tr.state(a + Duration::seconds(len * i / n)).position_m);
  return pts;
}

render::Figure RenderCommand::snapshot(const Epoch& t, bool lnss_only) {
  const Context& ctx = *ctx_;
  const FrameId G = FrameId::GCRF;
  render::SnapshotData d;
  d.lnss_name = orbit_->name;
  d.title = orbit_->name + "  \u00b7  " + t.toIso8601(TimeScale::UTC, 0) + " UTC  \u00b7  " +
            (lnss_only ? "GPS beams seen from the LNSS" : "visibility snapshot");
  d.earth_mesh = &ctx.earthMesh();
  d.moon_mesh = &ctx.moonMesh();
  const Eigen::Vector3d r_EM = ctx.bodyState(Body::Moon, Body::Earth, t).position_m;
  d.earth_pose = pose(ctx.earthMesh(), G, t, Eigen::Vector3d::Zero());
  d.moon_pose = pose(ctx.moonMesh(), G, t, r_EM);
  d.earth_texture = earthTex();
  d.moon_texture = moonTex();
  d.sun_direction = ctx.bodyState(Body::Sun, Body::Earth, t).position_m.normalized();
  // Lines of sight exactly as `lnss visibility` evaluates them: GPS at transmission (light
  // time), blocking by the scene's meshes, the GPS bus, and C/N0 from the scene's link budget.
  if (!vis_) {
    const orbit::Trajectory& tr = track(*orbit_);
    const Epoch a = clampEpoch(first_ - Duration::seconds(600.0), tr.span().first, tr.span().second);
    const Epoch b = clampEpoch(last_ + Duration::seconds(600.0), tr.span().first, tr.span().second);
    vis_.emplace(ctx, tr, ctx.linkBudget(), a, b);
  }
  std::vector<visibility::LosSample> los(vis_->satelliteCount());
  vis_->evaluate((t - vis_->origin()).toSeconds(), *occluder_, los);
  d.lnss_m = vis_->lnssGcrf((t - vis_->origin()).toSeconds()).position_m;
  // The orbit around the epoch, Moon-centred (ICRF axes), placed at the Moon of the epoch.
  const double half = 0.5 * periodOf(*orbit_);  // the whole orbit, centred on the epoch
  for (const auto& q : sample(*orbit_, t - Duration::seconds(half), t + Duration::seconds(half), 400))
    d.lnss_track_m.push_back(r_EM + q);
  const link::LinkBudget& lb = ctx.linkBudget();
  for (std::size_t k = 0; k < los.size(); ++k) {
    const GpsSatellite& g = vis_->satellites()[k];
    render::SightLine l;
    l.prn = g.id();
    l.gps_m = los[k].gps_m;
    l.lnss_m = los[k].lnss_m;
    l.blocker = los[k].block == visibility::Block::Earth  ? shapes::Blocker::Earth
                : los[k].block == visibility::Block::Moon ? shapes::Blocker::Moon
                                                          : shapes::Blocker::None;
    l.behind_gps_antenna = los[k].block == visibility::Block::GpsBody;
    if (los[k].block == visibility::Block::None) l.cn0_dbhz = los[k].link.cn0_dbhz;
    const auto [main_deg, side_deg] = beamEdges(*lb.transmitters().of(g.block).pattern);
    l.main_lobe_deg = main_lobe_deg_ >= 0 ? main_lobe_deg_ : main_deg;
    l.side_lobe_deg = side_lobe_deg_ >= 0 ? side_lobe_deg_ : side_deg;
    d.lines.push_back(l);
  }
  d.cn0_threshold_dbhz = lb.receiver().cn0_threshold_dbhz;
  int above = 0, below = 0, earth = 0, moon = 0, behind = 0;
  for (const auto& l : d.lines) {
    if (l.behind_gps_antenna) ++behind;
    else if (l.blocker == shapes::Blocker::Earth) ++earth;
    else if (l.blocker == shapes::Blocker::Moon) ++moon;
    else (l.cn0_dbhz > d.cn0_threshold_dbhz ? above : below)++;
  }
  lines_ = {{"utc", t.toIso8601(TimeScale::UTC, 3)}, {"clear_above_threshold", above}, {"clear_below_threshold", below},
            {"blocked_by_earth", earth}, {"blocked_by_moon", moon}, {"behind_gps_antenna", behind},
            {"cn0_threshold_dbhz", d.cn0_threshold_dbhz}};
  d.main_lobe_deg = main_lobe_deg_ >= 0 ? main_lobe_deg_ : (d.lines.empty() ? 0.0 : d.lines.front().main_lobe_deg);
  d.side_lobe_deg = side_lobe_deg_ >= 0 ? side_lobe_deg_ : (d.lines.empty() ? 0.0 : d.lines.front().side_lobe_deg);
  d.beam_note = main_lobe_deg_ >= 0 ? "(set with --main-lobe-deg / --side-lobe-deg)"
                                    : "(nulls of each block's transmit pattern; values of " +
                                          (d.lines.empty() ? std::string("-") : d.lines.front().prn) + ")";
  char thr[96];
  std::snprintf(thr, sizeof thr, "C/N0: the scene's link budget, tracking threshold %.0f dB-Hz; light time applied",
                lb.receiver().cn0_threshold_dbhz);
  d.notes = {thr, "GCRF (Earth-centred, ICRF axes); blocking: " + std::string(occluder_->name()) + " on the scene meshes",
             "Earth mesh " + std::to_string(ctx.earthMesh().size()) + " triangles (" + std::string(toString(ctx.earthMesh().frame)) +
                 "), Moon mesh " + std::to_string(ctx.moonMesh().size()) + " triangles (" + std::string(toString(ctx.moonMesh().frame)) + ")"};
  return lnss_only ? render::lnssViewFigure(d, width_, height_) : render::snapshotFigure(d, width_, height_);
}

render::Figure RenderCommand::orbits(const Epoch& t) {
  const Context& ctx = *ctx_;
  render::OrbitPlot p;
  p.title = "LNSS orbits about the Moon  \u00b7  Moon-inertial frame (Moon-centred, ICRF axes)  \u00b7  one period from " +
            t.toIso8601(TimeScale::UTC, 0) + " UTC";
  p.body_mesh = &ctx.moonMesh();
  p.body_pose = pose(ctx.moonMesh(), FrameId::MoonInertial, t, Eigen::Vector3d::Zero());
  p.body_texture = moonTex();
  p.sun_direction = ctx.bodyState(Body::Sun, Body::Moon, t).position_m.normalized();
  bool has_nrho = false, clipped = false;
  for (std::size_t i = 0; i < ctx.scene().lnss.size(); ++i) {
    const auto& o = ctx.scene().lnss[i];
    const double per = periodOf(o);
    p.tracks.push_back({o.name, sample(o, t, t + Duration::seconds(per), 1500), orbitColour(o.name, i)});
    if ((track(o).span().second - t).toSeconds() < per - 1.0) clipped = true;
    render::Marker m;
    m.position_m = ctx.lnssState(o, t, FrameId::MoonInertial).pv.position_m;
    m.colour = orbitColour(o.name, i);
    m.size_px = 9;
    m.label = o.name;
    p.markers.push_back(m);
    if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) has_nrho = true;
    else p.zoom_tracks.push_back(o.name);
  }
  if (!has_nrho) p.zoom_tracks.clear();
  if (clipped) p.title += "  (tracks cut at the scene's end)";
  p.notes = {"markers: the satellites at the epoch; tracks propagated with the scene's force model"};
  return render::orbitFigure(p, width_, height_);
}

render::Figure RenderCommand::nrhoRotating(const Epoch& t) {
  const Context& ctx = *ctx_;
  const FrameId R = FrameId::EarthMoonRotating;
  render::OrbitPlot p;
  p.title = orbit_->name + "  \u00b7  Earth\u2013Moon rotating frame (Moon-centred; x: Earth\u2192Moon, z: orbit normal)  \u00b7  " +
            "one period from " + t.toIso8601(TimeScale::UTC, 0) + " UTC";
  p.body_mesh = &ctx.moonMesh();
  p.body_pose = pose(ctx.moonMesh(), R, t, Eigen::Vector3d::Zero());
  p.body_texture = moonTex();
  p.sun_direction = ctx.frames().rotation(FrameId::MoonInertial, R, t) *
                    ctx.bodyState(Body::Sun, Body::Moon, t).position_m.normalized();
  const orbit::Trajectory& tr = track(*orbit_);
  const Epoch a = clampEpoch(t, tr.span().first, tr.span().second);
  const Epoch b = clampEpoch(t + Duration::seconds(periodOf(*orbit_)), tr.span().first, tr.span().second);
  render::OrbitTrack trk{orbit_->name, {}, orbitColour(orbit_->name, 0)};
  const int n = 1500;
  if ((b - a).toSeconds() < periodOf(*orbit_) - 1.0) p.title += "  (cut at the scene's end)";
  for (int i = 0; i <= n; ++i) {
    const Epoch ti = a + Duration::seconds((b - a).toSeconds() * i / n);
    trk.points_m.push_back(ctx.frames().convert(tr.state(ti), FrameId::MoonInertial, R, ti).position_m);
  }
  p.tracks.push_back(trk);
  render::Marker m;
  m.position_m = ctx.frames().convert(tr.state(a), FrameId::MoonInertial, R, a).position_m;
  m.colour = trk.colour;
  m.size_px = 9;
  m.label = orbit_->name;
  p.markers.push_back(m);
  // Where the Earth is (far off the picture): an arrow along -x.
  const PosVel earth_mci{-ctx.bodyState(Body::Moon, Body::Earth, t).position_m, Eigen::Vector3d::Zero()};
  const Eigen::Vector3d to_earth = ctx.frames().convert(earth_mci, FrameId::MoonInertial, R, t).position_m.normalized();
  double r = 0;
  for (const auto& q : trk.points_m) r = std::max(r, q.norm());
  render::Polyline arrow;
  arrow.points_m = {Eigen::Vector3d::Zero(), to_earth * 0.6 * r};
  arrow.colour = {0.4f, 0.7f, 1.0f, 1};
  arrow.style = render::LineStyle::Dashed;
  p.extra_lines.push_back(arrow);
  render::Marker em;
  em.position_m = to_earth * 0.6 * r;
  em.colour = arrow.colour;
  em.size_px = 6;
  em.label = "to the Earth";
  p.markers.push_back(em);
  p.azimuth_deg = -60;
  p.elevation_deg = 20;
  return render::orbitFigure(p, width_, height_);
}

render::Figure RenderCommand::gpsShell(const Epoch& t) {
  const Context& ctx = *ctx_;
  render::OrbitPlot p;
  p.title = "GPS constellation  \u00b7  GCRF (Earth-centred, ICRF axes)  \u00b7  " + std::to_string(ctx.gps().size()) +
            " satellites at " + t.toIso8601(TimeScale::UTC, 0) + " UTC, orbits over 12 h";
  p.body_mesh = &ctx.earthMesh();
  p.body_pose = pose(ctx.earthMesh(), FrameId::GCRF, t, Eigen::Vector3d::Zero());
  p.body_texture = earthTex();
  p.sun_direction = ctx.bodyState(Body::Sun, Body::Earth, t).position_m.normalized();
  const Rgba col{0.35f, 0.8f, 1.0f, 0.55f};
  for (const GpsSatellite& g : ctx.gps()) {
    render::Polyline l;
    for (int i = 0; i <= 240; ++i)
      l.points_m.push_back(ctx.gpsState(g.prn, t + Duration::seconds(43082.0 * i / 240), FrameId::GCRF).pv.position_m);
    l.colour = col;
    l.width_px = 1.2f;
    p.extra_lines.push_back(l);
    render::Marker m;
    m.position_m = l.points_m.front();
    m.colour = {1.0f, 0.9f, 0.3f, 1};
    m.size_px = 7;
    m.label = g.id();
    p.markers.push_back(m);
  }
  p.elevation_deg = 30;
  render::Figure f = render::orbitFigure(p, width_, height_);
  f.overlay.legend.push_back({render::LegendEntry::Kind::Line, "GPS orbits (12 h)", col, render::LineStyle::Solid});
  f.overlay.legend.push_back({render::LegendEntry::Kind::Marker, "satellites at the epoch", {1.0f, 0.9f, 0.3f, 1}, {}});
  return f;
}

render::Figure RenderCommand::figureAt(const Epoch& t) {
  if (view_ == "snapshot") return snapshot(t, false);
  if (view_ == "lnss") return snapshot(t, true);
  if (view_ == "orbits") return orbits(t);
  if (view_ == "nrho-rotating") return nrhoRotating(t);
  return gpsShell(t);
}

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

int RenderCommand::run() {
  // Cheap checks first (size, texture, font), then the scene (which may take seconds).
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
  return draw(scene::loadScene(scene_, {data_dirs_.begin(), data_dirs_.end()}), t0, renderer, font);
}

int RenderCommand::draw(const scene::SceneSettings& s, const Epoch& t0, render::Renderer& renderer,
                        const render::Font& font) {
  const fs::path out = out_;
  const auto loadTex = [](const std::string& path, const char* option) -> std::optional<render::Texture> {
    if (path == "none") return std::nullopt;
    try {
      return render::loadTexture(path);
    } catch (const InputError& e) {
      throw InputError(path, 0, option, e.expected(), "give an existing map or 'none' for a shaded body");
    }
  };
  const Epoch end = t0 + Duration::seconds(span_s_);
  if ((t0 - s.scenario.start).toSeconds() < 0 || (end - s.scenario.stop()).toSeconds() > 0)
    throw InputError(s.file.string(), 0, span_s_ > 0 ? "--utc/--span-s" : "--utc",
                     "an epoch (and span) inside the scene span [" + s.scenario.start.toIso8601(TimeScale::UTC, 0) +
                         ", " + s.scenario.stop().toIso8601(TimeScale::UTC, 0) + "] UTC",
                     "got " + t0.toIso8601(TimeScale::UTC, 0) + (span_s_ > 0 ? " + " + std::to_string(span_s_) + " s" : ""));
  if (s.lnss.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite");
  if (!satellite_.empty()) {
    orbit_ = s.findLnss(satellite_);
    if (!orbit_) {
      std::string known;
      for (const auto& x : s.lnss) known += (known.empty() ? "" : ", ") + x.name;
      throw InputError(s.file.string(), 0, "--satellite", "an LNSS satellite of the scene: " + known,
                       "got '" + satellite_ + "'");
    }
  } else if (view_ == "nrho-rotating") {
    for (const auto& o : s.lnss)
      if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) {
        orbit_ = &o;
        break;
      }
    if (!orbit_) throw InputError(s.file.string(), 0, "lnss", "an NRHO satellite for --view nrho-rotating (or --satellite)");
  } else {
    orbit_ = &s.lnss.front();
  }
  const bool needs_earth = view_ == "snapshot" || view_ == "lnss" || view_ == "gps-shell";
  const bool needs_moon = view_ != "gps-shell";
  // Decoded once per object (the study draws several pictures with the same maps).
  if (needs_earth && !earth_loaded_) {
    earth_texture_ = loadTex(earth_tex_, "--earth-texture");
    earth_loaded_ = true;
  }
  if (needs_moon && !moon_loaded_) {
    moon_texture_ = loadTex(moon_tex_, "--moon-texture");
    moon_loaded_ = true;
  }

  // One Context (meshes, constellation, link budget) and one set of propagated tracks serve
  // every picture this object draws (the study draws several in a row).
  if (!ctx_) ctx_ = &own_ctx_.emplace(s);
  if (!occluder_) occluder_ = ctx_->makeOccluder(Context::OcclusionEngine::Embree);
  orbit_ = ctx_->scene().findLnss(orbit_->name);  // the Context's own copy of the settings
  vis_.reset();  // lines of sight belong to the chosen LNSS
  first_ = t0;
  last_ = end;

  std::vector<std::string> written;
  const auto writePng = [&](const fs::path& path, const render::Image& img) {
    writeFileAtomically(path, render::encodePng(img));
    written.push_back(path.string());
  };
  if (span_s_ <= 0) {
    writePng(out, render::renderFigure(renderer, font, figureAt(t0)));
  } else {
    const auto n = static_cast<long>(std::floor(span_s_ / step_s_ + 1e-9));
    for (long i = 0; i <= n; ++i) {
      char suffix[32];
      std::snprintf(suffix, sizeof suffix, "_%04ld.png", i);
      const fs::path frame = out.parent_path() / (out.stem().string() + suffix);
      writePng(frame, render::renderFigure(renderer, font, figureAt(t0 + Duration::seconds(step_s_ * static_cast<double>(i)))));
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
  nlohmann::json summary = {{"view", view_}, {"satellite", orbit_->name}, {"width", width_}, {"height", height_},
                            {"msaa_samples", renderer.samples()}, {"gl", renderer.glVersion()}, {"files", written}};
  if (!lines_.is_null()) summary["lines_of_sight"] = lines_;  // of the last picture
  if (!quiet_) std::cout << summary.dump(2) << "\n";
  return 0;
}

}  // namespace

std::unique_ptr<Subcommand> makeRenderCommand() { return std::make_unique<RenderCommand>(); }

std::vector<fs::path> writeStudyRenders(const scene::SceneSettings& s, const std::vector<std::string>& orbits,
                                        const fs::path& dir, int width, int height, const Context* context,
                                        const std::map<std::string, orbit::Trajectory>* tracks) {
  fs::create_directories(dir);
  std::vector<fs::path> written;
  // Whole orbits even for a short study: the pictures propagate past its end (NRHO: ~7 days),
  // in a Context of their own then (its scene spans the longer time).
  scene::SceneSettings sc = s;
  if (sc.scenario.duration.toSeconds() < 8.0 * 86400.0) {
    sc.scenario.duration = Duration::days(8.0);
    context = nullptr;
    tracks = nullptr;
  }
  // One GL context, font, Context, set of tracks and texture decode for all the pictures.
  render::Renderer renderer({width, height, 4});
  const render::Font font(render::findFont());
  RenderCommand rc;
  const auto one = [&](const std::string& view, const std::string& sat, const std::string& name) {
    // A picture that cannot be drawn (say, a texture package missing) must not cost the study
    // its results: warn and go on.
    try {
      rc.drawForStudy(sc, view, sat, dir / name, renderer, font, context, tracks);
      written.push_back(dir / name);
    } catch (const Error& e) {
      std::cerr << "lnss study: renders/" << name << " not drawn: " << e.what() << "\n";
    }
  };
  one("orbits", "", "orbits.png");
  for (const auto& o : sc.lnss)
    if (o.kind == scene::LnssOrbitSettings::Kind::Nrho) {
      one("nrho-rotating", o.name, "nrho_rotating.png");
      break;
    }
  one("gps-shell", "", "gps_shell.png");
  for (const auto& o : sc.lnss)
    if (orbits.empty() || std::find(orbits.begin(), orbits.end(), o.name) != orbits.end())
      one("snapshot", o.name, "snapshot_" + o.name + ".png");
  return written;
}

}  // namespace lnss::cli
