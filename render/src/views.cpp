#include "lnss/render/views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/link/antenna.hpp"
#include "lnss/render/font.hpp"
#include "lnss/render/image.hpp"
#include "lnss/render/renderer.hpp"

namespace lnss::render {
namespace {

// The paper's orbit figure colours; other names take the next colour of a fixed palette.
Rgba orbitColour(const std::string& name, std::size_t index) {
  if (name == "ELFO") return {1.0f, 0.55f, 0.0f, 1};
  if (name == "NRHO") return {0.15f, 0.8f, 0.25f, 1};
  if (name == "LLO") return {1.0f, 0.1f, 1.0f, 1};
  if (name == "PCO") return {0.25f, 0.5f, 1.0f, 1};
  static const Rgba palette[] = {{0.9f, 0.9f, 0.2f, 1}, {0.2f, 0.9f, 0.9f, 1}, {0.9f, 0.4f, 0.4f, 1}};
  return palette[index % 3];
}

Epoch clampEpoch(const Epoch& t, const Epoch& lo, const Epoch& hi) {
  if ((t - lo).toSeconds() < 0) return lo;
  if ((t - hi).toSeconds() > 0) return hi;
  return t;
}

}  // namespace

View viewFromString(std::string_view name) {
  for (View v : {View::Snapshot, View::Lnss, View::Orbits, View::NrhoRotating, View::GpsShell})
    if (name == toString(v)) return v;
  throw UsageError("--view: expected snapshot, lnss, orbits, nrho-rotating or gps-shell, got '" + std::string(name) + "'");
}

std::string_view toString(View v) {
  switch (v) {
    case View::Snapshot: return "snapshot";
    case View::Lnss: return "lnss";
    case View::Orbits: return "orbits";
    case View::NrhoRotating: return "nrho-rotating";
    case View::GpsShell: return "gps-shell";
  }
  return "?";
}

const scene::LnssSatellite& viewSatellite(const scene::SceneSettings& s, View view, const std::string& satellite) {
  if (s.lnss.empty()) throw InputError(s.file.string(), 0, "lnss", "at least one [[lnss]] satellite");
  if (!satellite.empty()) return s.resolveLnss(satellite, "--satellite");
  if (view == View::NrhoRotating) {
    for (const auto& o : s.lnss)
      if (std::holds_alternative<scene::NrhoOrbit>(o.orbit)) return o;
    throw InputError(s.file.string(), 0, "lnss", "an NRHO satellite for --view nrho-rotating (or --satellite)");
  }
  return s.lnss.front();
}

SceneViews::SceneViews(const pipeline::Environment& env, const pipeline::BodyShapes& bodies, ViewSettings settings,
                       const std::map<std::string, orbit::Trajectory>* shared_tracks, const shapes::Occluder* shared_occluder)
    : env_(env), bodies_(bodies), settings_(std::move(settings)), shared_tracks_(shared_tracks),
      own_occluder_(shared_occluder ? nullptr : pipeline::makeOccluder(pipeline::OcclusionEngine::Embree, bodies)),
      occluder_(shared_occluder ? shared_occluder : own_occluder_.get()) {}

SceneViews::~SceneViews() = default;

void SceneViews::prepare(View view, const scene::LnssSatellite& satellite, const Epoch& first, const Epoch& last) {
  const scene::SceneSettings& s = env_.scene();
  if ((first - s.scenario.start).toSeconds() < 0 || (last - s.scenario.stop()).toSeconds() > 0)
    throw InputError(s.file.string(), 0, last > first ? "--utc/--span-s" : "--utc",
                     "an epoch (and span) inside the scene span [" + s.scenario.start.toIso8601(TimeScale::UTC, 0) +
                         ", " + s.scenario.stop().toIso8601(TimeScale::UTC, 0) + "] UTC",
                     "got " + first.toIso8601(TimeScale::UTC, 0) +
                         (last > first ? " + " + std::to_string((last - first).toSeconds()) + " s" : ""));
  const auto loadTex = [](const std::string& path, const char* option) -> std::optional<Texture> {
    if (path == "none") return std::nullopt;
    try {
      return loadTexture(path);
    } catch (const InputError& e) {
      throw InputError(path, 0, option, e.expected(), "give an existing map or 'none' for a shaded body");
    }
  };
  // Decoded once per object (the study draws several pictures with the same maps).
  const bool needs_earth = view == View::Snapshot || view == View::Lnss || view == View::GpsShell;
  if (needs_earth && !earth_loaded_) {
    earth_texture_ = loadTex(settings_.earth_texture, "--earth-texture");
    earth_loaded_ = true;
  }
  if (view != View::GpsShell && !moon_loaded_) {
    moon_texture_ = loadTex(settings_.moon_texture, "--moon-texture");
    moon_loaded_ = true;
  }
  const scene::LnssSatellite* chosen = s.findLnss(satellite.name);  // the Environment's own copy
  if (!chosen) throw InputError(s.file.string(), 0, "--satellite", "an LNSS satellite of the scene", "got '" + satellite.name + "'");
  if (chosen != orbit_ || first < first_ || last > last_) vis_.reset();  // lines of sight belong to the chosen LNSS
  if (first < first_ || last > last_) tracks_.clear();
  view_ = view;
  orbit_ = chosen;
  first_ = first;
  last_ = last;
}

double SceneViews::periodOf(const scene::LnssSatellite& o) const { return env_.lnss(o.name).nominalPeriod().toSeconds(); }

shapes::BodyPose SceneViews::pose(const shapes::TriangleMesh& mesh, FrameId common, const Epoch& t,
                                  const Eigen::Vector3d& centre) const {
  return {env_.frames().rotation(mesh.frame, common, t), centre};
}

Figure SceneViews::figure(const Epoch& t) {
  if (!orbit_) throw UsageError("SceneViews::figure: prepare() a view first");
  switch (view_) {
    case View::Snapshot: return snapshot(t, false);
    case View::Lnss: return snapshot(t, true);
    case View::Orbits: return orbits(t);
    case View::NrhoRotating: return nrhoRotating(t);
    case View::GpsShell: return gpsShell(t);
  }
  return gpsShell(t);
}

const orbit::Trajectory& SceneViews::track(const scene::LnssSatellite& o) {
  auto it = tracks_.find(o.name);
  if (it != tracks_.end()) return it->second;
  const auto& sc = env_.scene().scenario;
  const double p = periodOf(o);
  const Epoch a = clampEpoch(first_ - Duration::seconds(p), sc.start, sc.stop());
  const Epoch b = clampEpoch(last_ + Duration::seconds(p), sc.start, sc.stop());
  const Duration step = Duration::seconds(std::clamp(p / 720.0, 10.0, 600.0));
  if (shared_tracks_) {
    const auto sh = shared_tracks_->find(o.name);
    if (sh != shared_tracks_->end() && sh->second.span().first <= a && sh->second.span().second >= b) return sh->second;
  }
  return tracks_.emplace(o.name, env_.lnss(o.name).propagate(a, b, step)).first->second;
}

std::vector<Eigen::Vector3d> SceneViews::sample(const scene::LnssSatellite& o, const Epoch& a0, const Epoch& b0, int n) {
  const orbit::Trajectory& tr = track(o);
  const Epoch a = clampEpoch(a0, tr.span().first, tr.span().second);
  const Epoch b = clampEpoch(b0, tr.span().first, tr.span().second);
  const double len = (b - a).toSeconds();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= n; ++i) pts.push_back(tr.state(a + Duration::seconds(len * i / n)).position_m);
  return pts;
}

Figure SceneViews::snapshot(const Epoch& t, bool lnss_only) {
  const pipeline::Environment& env = env_;
  const pipeline::BodyShapes& bodies = bodies_;
  const FrameId G = FrameId::GCRF;
  SnapshotData d;
  d.lnss_name = orbit_->name;
  d.title = orbit_->name + "  \u00b7  " + t.toIso8601(TimeScale::UTC, 0) + " UTC  \u00b7  " +
            (lnss_only ? "GPS beams seen from the LNSS" : "visibility snapshot");
  d.earth_mesh = &bodies.earth;
  d.moon_mesh = &bodies.moon;
  const Eigen::Vector3d r_EM = env.bodyState(Body::Moon, Body::Earth, t).position_m;
  d.earth_pose = pose(bodies.earth, G, t, Eigen::Vector3d::Zero());
  d.moon_pose = pose(bodies.moon, G, t, r_EM);
  d.earth_texture = earthTex();
  d.moon_texture = moonTex();
  d.sun_direction = env.bodyState(Body::Sun, Body::Earth, t).position_m.normalized();
  // Lines of sight exactly as `lnss visibility` evaluates them: GPS at transmission (light
  // time), blocking by the scene's meshes, the GPS bus, and C/N0 from the scene's link budget.
  if (!vis_) {
    const orbit::Trajectory& tr = track(*orbit_);
    const Epoch a = clampEpoch(first_ - Duration::seconds(600.0), tr.span().first, tr.span().second);
    const Epoch b = clampEpoch(last_ + Duration::seconds(600.0), tr.span().first, tr.span().second);
    vis_tables_ = std::make_shared<const visibility::SharedTables>(
        visibility::TableSources{env.gpsOrbits(), env.gps(), env.ephemeris(), env.frames(), bodies.earth.frame, bodies.moon.frame},
        a, b);
    vis_.emplace(vis_tables_, tr, env.linkBudget());
  }
  std::vector<visibility::LosSample> los(vis_->satelliteCount());
  vis_->evaluate((t - vis_->origin()).toSeconds(), *occluder_, los);
  d.lnss_m = vis_->lnssGcrf((t - vis_->origin()).toSeconds()).position_m;
  // The orbit around the epoch, Moon-centred (ICRF axes), placed at the Moon of the epoch.
  const double half = 0.5 * periodOf(*orbit_);  // the whole orbit, centred on the epoch
  for (const auto& q : sample(*orbit_, t - Duration::seconds(half), t + Duration::seconds(half), 400))
    d.lnss_track_m.push_back(r_EM + q);
  const link::LinkBudget& lb = env.linkBudget();
  for (std::size_t k = 0; k < los.size(); ++k) {
    const gnss::GpsSatellite& g = vis_->satellites()[k];
    SightLine l;
    l.prn = g.id();
    l.gps_m = los[k].gps_m;
    l.lnss_m = los[k].lnss_m;
    l.blocker = los[k].block == visibility::Block::Earth  ? shapes::Blocker::Earth
                : los[k].block == visibility::Block::Moon ? shapes::Blocker::Moon
                                                          : shapes::Blocker::None;
    l.behind_gps_antenna = los[k].block == visibility::Block::GpsBody;
    if (los[k].block == visibility::Block::None) l.cn0_dbhz = los[k].link.cn0_dbhz;
    const auto [main_deg, side_deg] = link::beamEdges(*lb.transmitters().of(g.block).pattern);
    l.main_lobe_deg = settings_.main_lobe_deg >= 0 ? settings_.main_lobe_deg : main_deg;
    l.side_lobe_deg = settings_.side_lobe_deg >= 0 ? settings_.side_lobe_deg : side_deg;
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
  d.main_lobe_deg = settings_.main_lobe_deg >= 0 ? settings_.main_lobe_deg : (d.lines.empty() ? 0.0 : d.lines.front().main_lobe_deg);
  d.side_lobe_deg = settings_.side_lobe_deg >= 0 ? settings_.side_lobe_deg : (d.lines.empty() ? 0.0 : d.lines.front().side_lobe_deg);
  d.beam_note = settings_.main_lobe_deg >= 0 ? "(set with --main-lobe-deg / --side-lobe-deg)"
                                    : "(nulls of each block's transmit pattern; values of " +
                                          (d.lines.empty() ? std::string("-") : d.lines.front().prn) + ")";
  char thr[96];
  std::snprintf(thr, sizeof thr, "C/N0: the scene's link budget, tracking threshold %.0f dB-Hz; light time applied",
                lb.receiver().cn0_threshold_dbhz);
  d.notes = {thr, "GCRF (Earth-centred, ICRF axes); blocking: " + std::string(occluder_->name()) + " on the scene meshes",
             "Earth mesh " + std::to_string(bodies.earth.size()) + " triangles (" + std::string(toString(bodies.earth.frame)) +
                 "), Moon mesh " + std::to_string(bodies.moon.size()) + " triangles (" + std::string(toString(bodies.moon.frame)) + ")"};
  return lnss_only ? lnssViewFigure(d, settings_.width_px, settings_.height_px) : snapshotFigure(d, settings_.width_px, settings_.height_px);
}

Figure SceneViews::orbits(const Epoch& t) {
  const pipeline::Environment& env = env_;
  const pipeline::BodyShapes& bodies = bodies_;
  OrbitPlot p;
  p.title = "LNSS orbits about the Moon  \u00b7  Moon-inertial frame (Moon-centred, ICRF axes)  \u00b7  one period from " +
            t.toIso8601(TimeScale::UTC, 0) + " UTC";
  p.body_mesh = &bodies.moon;
  p.body_pose = pose(bodies.moon, FrameId::MoonInertial, t, Eigen::Vector3d::Zero());
  p.body_texture = moonTex();
  p.sun_direction = env.bodyState(Body::Sun, Body::Moon, t).position_m.normalized();
  bool has_nrho = false, clipped = false;
  for (std::size_t i = 0; i < env.scene().lnss.size(); ++i) {
    const auto& o = env.scene().lnss[i];
    const double per = periodOf(o);
    p.tracks.push_back({o.name, sample(o, t, t + Duration::seconds(per), 1500), orbitColour(o.name, i)});
    if ((track(o).span().second - t).toSeconds() < per - 1.0) clipped = true;
    Marker m;
    m.position_m = track(o).state(clampEpoch(t, track(o).span().first, track(o).span().second)).position_m;
    m.colour = orbitColour(o.name, i);
    m.size_px = 9;
    m.label = o.name;
    p.markers.push_back(m);
    if (std::holds_alternative<scene::NrhoOrbit>(o.orbit)) has_nrho = true;
    else p.zoom_tracks.push_back(o.name);
  }
  if (!has_nrho) p.zoom_tracks.clear();
  if (clipped) p.title += "  (tracks cut at the scene's end)";
  p.notes = {"markers: the satellites at the epoch; tracks propagated with the scene's force model"};
  return orbitFigure(p, settings_.width_px, settings_.height_px);
}

Figure SceneViews::nrhoRotating(const Epoch& t) {
  const pipeline::Environment& env = env_;
  const pipeline::BodyShapes& bodies = bodies_;
  const FrameId R = FrameId::EarthMoonRotating;
  OrbitPlot p;
  p.title = orbit_->name + "  \u00b7  Earth\u2013Moon rotating frame (Moon-centred; x: Earth\u2192Moon, z: orbit normal)  \u00b7  " +
            "one period from " + t.toIso8601(TimeScale::UTC, 0) + " UTC";
  p.body_mesh = &bodies.moon;
  p.body_pose = pose(bodies.moon, R, t, Eigen::Vector3d::Zero());
  p.body_texture = moonTex();
  p.sun_direction = env.frames().rotation(FrameId::MoonInertial, R, t) *
                    env.bodyState(Body::Sun, Body::Moon, t).position_m.normalized();
  const orbit::Trajectory& tr = track(*orbit_);
  const Epoch a = clampEpoch(t, tr.span().first, tr.span().second);
  const Epoch b = clampEpoch(t + Duration::seconds(periodOf(*orbit_)), tr.span().first, tr.span().second);
  OrbitTrack trk{orbit_->name, {}, orbitColour(orbit_->name, 0)};
  const int n = 1500;
  if ((b - a).toSeconds() < periodOf(*orbit_) - 1.0) p.title += "  (cut at the scene's end)";
  for (int i = 0; i <= n; ++i) {
    const Epoch ti = a + Duration::seconds((b - a).toSeconds() * i / n);
    trk.points_m.push_back(env.frames().convert(tr.state(ti), FrameId::MoonInertial, R, ti).position_m);
  }
  p.tracks.push_back(trk);
  Marker m;
  m.position_m = env.frames().convert(tr.state(a), FrameId::MoonInertial, R, a).position_m;
  m.colour = trk.colour;
  m.size_px = 9;
  m.label = orbit_->name;
  p.markers.push_back(m);
  // Where the Earth is (far off the picture): an arrow along -x.
  const PosVel earth_mci{-env.bodyState(Body::Moon, Body::Earth, t).position_m, Eigen::Vector3d::Zero()};
  const Eigen::Vector3d to_earth = env.frames().convert(earth_mci, FrameId::MoonInertial, R, t).position_m.normalized();
  double r = 0;
  for (const auto& q : trk.points_m) r = std::max(r, q.norm());
  Polyline arrow;
  arrow.points_m = {Eigen::Vector3d::Zero(), to_earth * 0.6 * r};
  arrow.colour = {0.4f, 0.7f, 1.0f, 1};
  arrow.style = LineStyle::Dashed;
  p.extra_lines.push_back(arrow);
  Marker em;
  em.position_m = to_earth * 0.6 * r;
  em.colour = arrow.colour;
  em.size_px = 6;
  em.label = "to the Earth";
  p.markers.push_back(em);
  p.azimuth_deg = -60;
  p.elevation_deg = 20;
  return orbitFigure(p, settings_.width_px, settings_.height_px);
}

Figure SceneViews::gpsShell(const Epoch& t) {
  const pipeline::Environment& env = env_;
  const pipeline::BodyShapes& bodies = bodies_;
  OrbitPlot p;
  p.title = "GPS constellation  \u00b7  GCRF (Earth-centred, ICRF axes)  \u00b7  " + std::to_string(env.gps().size()) +
            " satellites at " + t.toIso8601(TimeScale::UTC, 0) + " UTC, orbits over 12 h";
  p.body_mesh = &bodies.earth;
  p.body_pose = pose(bodies.earth, FrameId::GCRF, t, Eigen::Vector3d::Zero());
  p.body_texture = earthTex();
  p.sun_direction = env.bodyState(Body::Sun, Body::Earth, t).position_m.normalized();
  const Rgba col{0.35f, 0.8f, 1.0f, 0.55f};
  // The orbits over 12 h at 241 epochs: every satellite's ECEF state from the provider's batch
  // and one Earth rotation per epoch (a frame conversion per point took 0.44 s of nutation
  // series for the 7 471 points).
  const std::vector<gnss::GpsSatellite>& sats = env.gps();
  std::vector<int> prns;
  for (const gnss::GpsSatellite& g : sats) prns.push_back(g.prn);
  std::vector<Polyline> orbit_lines(sats.size());
  std::vector<PosVel> ecef(sats.size());
  for (int i = 0; i <= 240; ++i) {
    const Epoch ti = t + Duration::seconds(43082.0 * i / 240);
    env.gpsOrbits().statesEcef(prns, ti, ecef);
    const Eigen::Matrix3d R = env.frames().rotation(FrameId::ITRF, FrameId::GCRF, ti);
    for (std::size_t k = 0; k < sats.size(); ++k) orbit_lines[k].points_m.push_back(R * ecef[k].position_m);
  }
  for (std::size_t k = 0; k < sats.size(); ++k) {
    const gnss::GpsSatellite& g = sats[k];
    Polyline l = std::move(orbit_lines[k]);
    l.colour = col;
    l.width_px = 1.2f;
    p.extra_lines.push_back(l);
    Marker m;
    m.position_m = l.points_m.front();
    m.colour = {1.0f, 0.9f, 0.3f, 1};
    m.size_px = 7;
    m.label = g.id();
    p.markers.push_back(m);
  }
  p.elevation_deg = 30;
  Figure f = orbitFigure(p, settings_.width_px, settings_.height_px);
  f.overlay.legend.push_back({LegendEntry::Kind::Line, "GPS orbits (12 h)", col, LineStyle::Solid});
  f.overlay.legend.push_back({LegendEntry::Kind::Marker, "satellites at the epoch", {1.0f, 0.9f, 0.3f, 1}, {}});
  return f;
}

std::vector<std::filesystem::path> writeStudyRenders(const scene::SceneSettings& s, const std::vector<std::string>& orbits,
                                                     const std::filesystem::path& dir, int width, int height,
                                                     const pipeline::Environment* env, const pipeline::BodyShapes* bodies,
                                                     const std::map<std::string, orbit::Trajectory>* tracks,
                                                     const shapes::Occluder* occluder) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  // Whole orbits even for a short study: the pictures propagate past its end (NRHO: ~7 days),
  // in an Environment of their own then (its scene spans the longer time).
  scene::SceneSettings sc = s;
  std::optional<pipeline::Environment> own_env;
  std::optional<pipeline::BodyShapes> own_bodies;
  if (sc.scenario.duration.toSeconds() < 8.0 * 86400.0) {
    sc.scenario.duration = Duration::days(8.0);
    env = nullptr;
    tracks = nullptr;
  }
  if (!bodies) occluder = nullptr;  // an occluder belongs to its meshes
  if (!env) env = &own_env.emplace(sc);
  if (!bodies) bodies = &own_bodies.emplace(pipeline::buildBodyShapes(sc));
  // One GL context, font, set of tracks and texture decode for all the pictures.
  Renderer renderer({width, height, 4});
  const Font font(findFont());
  ViewSettings vs;
  vs.width_px = width;
  vs.height_px = height;
  SceneViews views(*env, *bodies, vs, tracks, occluder);
  const Epoch t0 = env->scene().scenario.start;
  const auto one = [&](View view, const std::string& sat, const std::string& name) {
    // A picture that cannot be drawn (say, a texture package missing) must not cost the study
    // its results: warn and go on.
    try {
      views.prepare(view, viewSatellite(env->scene(), view, sat), t0, t0);
      writeFileAtomically(dir / name, encodePng(renderFigure(renderer, font, views.figure(t0))));
      written.push_back(dir / name);
    } catch (const Error& e) {
      std::cerr << "lnss study: renders/" << name << " not drawn: " << e.what() << "\n";
    }
  };
  one(View::Orbits, "", "orbits.png");
  for (const auto& o : sc.lnss)
    if (std::holds_alternative<scene::NrhoOrbit>(o.orbit)) {
      one(View::NrhoRotating, o.name, "nrho_rotating.png");
      break;
    }
  one(View::GpsShell, "", "gps_shell.png");
  for (const auto& o : sc.lnss)
    if (orbits.empty() || std::find(orbits.begin(), orbits.end(), o.name) != orbits.end())
      one(View::Snapshot, o.name, "snapshot_" + o.name + ".png");
  return written;
}

}  // namespace lnss::render
