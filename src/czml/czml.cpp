// The CZML document of a scene (czml.hpp). Property names and value shapes follow the CZML
// guide ("CZML Structure", "Packet") and the czml-writer schema (Schema/Packet.json,
// Position.json, InterpolatableProperty.json, Polyline.json, PositionList.json, Path.json,
// Point.json, Label.json, Ellipsoid.json, Orientation.json, Clock.json, SolidColorMaterial.json).
#include "lnss/czml/czml.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <optional>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"

namespace lnss::czml {
namespace {

using nlohmann::json;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CZML times are ISO 8601 in UTC ("Z"); microseconds keep the grid's sub-second steps exact.
std::string iso(const Epoch& t) { return t.toIso8601(TimeScale::UTC, 6) + "Z"; }

// An interval "start/stop" (CZML guide, "Interval"), both ends in seconds from `origin`.
std::string interval(const Epoch& origin, double start_s, double stop_s) {
  return iso(origin + Duration::seconds(start_s)) + "/" + iso(origin + Duration::seconds(stop_s));
}

json rgba(const std::array<int, 4>& c) { return {{"rgba", {c[0], c[1], c[2], c[3]}}}; }

// A sampled position (Position.json + InterpolatableProperty.json): [t, x, y, z, ...] in metres,
// t in seconds since `epoch`, Moon-fixed (referenceFrame FIXED: czml.hpp).
json sampledPosition(const Epoch& epoch, json cartesian) {
  return {{"epoch", iso(epoch)},
          {"referenceFrame", "FIXED"},
          {"interpolationAlgorithm", "LAGRANGE"},
          {"interpolationDegree", kInterpolationDegree},
          {"cartesian", std::move(cartesian)}};
}

// The grid of the observation: epoch i at start + i * step (visibility::Timeline).
struct Grid {
  Epoch start;
  Duration step;
  int epochs = 0;
  double step_s() const { return step.toSeconds(); }
  double end_s() const { return step_s() * (epochs - 1); }  // the last sample
  Epoch at(int i) const { return start + step * static_cast<std::int64_t>(i); }
  double offset_s(int i) const { return (at(i) - start).toSeconds(); }
};

// The period of the osculating Keplerian orbit of a Moon-centred state [s]; 0 if unbound.
double osculatingPeriod_s(const PosVel& pv) {
  const double r_m = pv.position_m.norm(), v2 = pv.velocity_mps.squaredNorm();
  const double inv_a = 2.0 / r_m - v2 / constants::kMoonGm_m3ps2;  // vis-viva [1/m]
  if (inv_a <= 0.0) return 0.0;
  const double a_m = 1.0 / inv_a;
  return units::kTwoPi * std::sqrt(a_m * a_m * a_m / constants::kMoonGm_m3ps2);
}

// One half-step cell per grid epoch: [t_i - h/2, t_i + h/2] clipped to [0, end].
double cellStart_s(const Grid& g, int i) { return std::max(0.0, g.offset_s(i) - 0.5 * g.step_s()); }
double cellStop_s(const Grid& g, int i) { return std::min(g.end_s(), g.offset_s(i) + 0.5 * g.step_s()); }

json linePacket(const Grid& g, const std::string& gnss_id, const std::string& lnss_name,
                const std::vector<std::pair<int, double>>& unblocked,  // (epoch, cn0_dbhz), by epoch
                double threshold_dbhz, const visibility::IntervalSet& access) {
  const std::string whole = interval(g.start, 0.0, g.end_s());
  // Runs of consecutive unblocked epochs -> show intervals; inside them, runs of equal C/N0 bin
  // -> colour intervals (Boolean.json / Color.json: an array of {interval, value} objects).
  json show = json::array(), colour = json::array();
  double shown_until_s = 0.0;
  for (std::size_t a = 0; a < unblocked.size();) {
    std::size_t b = a;
    while (b + 1 < unblocked.size() && unblocked[b + 1].first == unblocked[b].first + 1) ++b;
    const double on_s = cellStart_s(g, unblocked[a].first), off_s = cellStop_s(g, unblocked[b].first);
    if (on_s > shown_until_s) show.push_back({{"interval", interval(g.start, shown_until_s, on_s)}, {"boolean", false}});
    show.push_back({{"interval", interval(g.start, on_s, off_s)}, {"boolean", true}});
    shown_until_s = off_s;
    for (std::size_t c = a; c <= b;) {
      const int bin = cn0Bin(unblocked[c].second, threshold_dbhz);
      std::size_t d = c;
      while (d + 1 <= b && cn0Bin(unblocked[d + 1].second, threshold_dbhz) == bin) ++d;
      json col = rgba(kCn0BinRgba[static_cast<std::size_t>(bin)]);
      col["interval"] = interval(g.start, cellStart_s(g, unblocked[c].first), cellStop_s(g, unblocked[d].first));
      colour.push_back(std::move(col));
      c = d + 1;
    }
    a = b + 1;
  }
  if (shown_until_s < g.end_s() || show.empty())
    show.push_back({{"interval", interval(g.start, shown_until_s, g.end_s())}, {"boolean", false}});
  // Wider inside the access intervals (trackable for the minimum duration, event-exact).
  json width = json::array();
  double w_until_s = 0.0;
  for (const visibility::Interval& iv : access.intervals()) {
    const double a_s = std::max(0.0, iv.start_s), b_s = std::min(g.end_s(), iv.stop_s);
    if (b_s <= a_s) continue;
    if (a_s > w_until_s) width.push_back({{"interval", interval(g.start, w_until_s, a_s)}, {"number", 1.5}});
    width.push_back({{"interval", interval(g.start, a_s, b_s)}, {"number", 3.0}});
    w_until_s = b_s;
  }
  if (w_until_s < g.end_s() || width.empty())
    width.push_back({{"interval", interval(g.start, w_until_s, g.end_s())}, {"number", 1.5}});
  json polyline = {{"positions", {{"references", {gnss_id + "#position", lnss_name + "#position"}}}},
                   {"arcType", "NONE"},  // straight segments in space, not geodesics on the globe
                   {"show", std::move(show)},
                   {"width", std::move(width)},
                   {"material", {{"solidColor", {{"color", std::move(colour)}}}}}};
  return {{"id", losId(gnss_id, lnss_name)},
          {"name", gnss_id + " -> " + lnss_name},
          {"availability", whole},
          {"polyline", std::move(polyline)}};
}

}  // namespace

int cn0Bin(double cn0_dbhz, double threshold_dbhz) {
  if (cn0_dbhz < threshold_dbhz) return 0;
  if (cn0_dbhz < threshold_dbhz + kCn0BinWidth_db) return 1;
  if (cn0_dbhz < threshold_dbhz + 2.0 * kCn0BinWidth_db) return 2;
  return 3;
}

std::string losId(const std::string& gnss_id, const std::string& lnss_name) { return "los-" + gnss_id + "-" + lnss_name; }

json buildCzml(const pipeline::Environment& env, const pipeline::RunSpan& span,
               const std::vector<SatelliteProducts>& satellites) {
  if (satellites.empty()) throw InputError(env.scene().file.string(), 0, "lnss", "at least one LNSS satellite to export");
  const visibility::Timeline& tl0 = satellites.front().observation->timeline;
  const Grid g{span.start, span.step, tl0.epochs};
  if (g.epochs < 2) throw InputError("--duration-days", 0, "duration", "a span of at least two steps");
  for (const SatelliteProducts& p : satellites)
    if (p.observation->timeline.epochs != g.epochs || p.observation->timeline.start != span.start ||
        std::abs(p.observation->timeline.step_s - g.step_s()) > 1e-9)
      throw Error("buildCzml: the observation of " + p.name + " is not on the span's grid");
  const FrameService& frames = env.frames();
  const std::string whole = interval(g.start, 0.0, g.end_s());
  json doc = json::array();

  // Document packet (Packet.json: id "document", version, clock; Clock.json).
  doc.push_back({{"id", "document"},
                 {"name", env.scene().scenario.name + " (lnss export)"},
                 {"version", "1.0"},
                 {"description",
                  "Moon-centred, Moon mean-Earth/polar-axis frame (MoonME, IAU WGCCRE 2009) as referenceFrame FIXED; "
                  "metres. Lines of sight shown while unblocked, coloured by C/N0 relative to the tracking threshold "
                  "(red below, amber +0-5 dB, green +5-10 dB, cyan above), wide inside access intervals."},
                 {"clock",
                  {{"interval", whole},
                   {"currentTime", iso(g.start)},
                   {"multiplier", 60},
                   {"range", "LOOP_STOP"},
                   {"step", "SYSTEM_CLOCK_MULTIPLIER"}}}});

  // The Moon: the frame's origin (the viewer's globe; Ellipsoid.json radii, hidden here).
  const double r_moon_m = constants::kMoonMeanRadius_m;
  doc.push_back({{"id", "Moon"},
                 {"name", "Moon"},
                 {"availability", whole},
                 {"position", {{"referenceFrame", "FIXED"}, {"cartesian", {0.0, 0.0, 0.0}}}},
                 {"ellipsoid",
                  {{"radii", {{"cartesian", {r_moon_m, r_moon_m, r_moon_m}}}},
                   {"show", false},
                   {"material", {{"solidColor", {{"color", rgba({160, 160, 160, 255})}}}}}}}});

  // Per epoch: the Earth's state and attitude, the GNSS satellites (ITRF -> MoonME once per epoch).
  struct Gnss {
    std::string id;
    const gnss::GpsOrbitProvider* orbits;
    int prn;
    json cartesian = json::array();
  };
  std::vector<Gnss> gnss;
  for (const gnss::GpsSatellite& s : env.gps()) gnss.push_back({s.id(), &env.gpsOrbits(), s.prn});
  if (env.galileoOrbits())
    for (const gnss::GpsSatellite& s : env.galileo()) gnss.push_back({s.id(), env.galileoOrbits(), s.prn});
  json earth_pos = json::array(), earth_att = json::array();
  Eigen::Quaterniond q_prev = Eigen::Quaterniond::Identity();
  for (int i = 0; i < g.epochs; ++i) {
    const Epoch t = g.at(i);
    const double t_s = g.offset_s(i);
    const FrameTransform itrf_to_me = frames.transform(FrameId::ITRF, FrameId::MoonME, t);
    const Eigen::Vector3d earth_m = itrf_to_me.apply(PosVel{}).position_m;  // ITRF origin in MoonME
    earth_pos.insert(earth_pos.end(), {t_s, earth_m.x(), earth_m.y(), earth_m.z()});
    // Orientation.json: unitQuaternion [t, x, y, z, w] rotating the entity's axes (ITRF) into
    // the world (MoonME); the sign kept continuous so interpolation takes the short way.
    Eigen::Quaterniond q(itrf_to_me.rotation);
    if (i > 0 && q.dot(q_prev) < 0.0) q.coeffs() *= -1.0;
    q_prev = q;
    earth_att.insert(earth_att.end(), {t_s, q.x(), q.y(), q.z(), q.w()});
    for (Gnss& s : gnss) {
      const Eigen::Vector3d r_m = itrf_to_me.apply(s.orbits->stateEcef(s.prn, t)).position_m;
      s.cartesian.insert(s.cartesian.end(), {t_s, r_m.x(), r_m.y(), r_m.z()});
    }
  }
  doc.push_back({{"id", "Earth"},
                 {"name", "Earth"},
                 {"availability", whole},
                 {"position", sampledPosition(g.start, std::move(earth_pos))},
                 {"orientation",
                  {{"epoch", iso(g.start)}, {"interpolationAlgorithm", "LINEAR"}, {"unitQuaternion", std::move(earth_att)}}},
                 {"ellipsoid",
                  {{"radii", {{"cartesian", {constants::kWgs84A_m, constants::kWgs84A_m, constants::kWgs84B_m}}}},
                   {"material", {{"solidColor", {{"color", rgba({40, 90, 200, 255})}}}}}}},
                 {"label",
                  {{"text", "Earth"}, {"font", "14px sans-serif"}, {"fillColor", rgba({200, 220, 255, 255})},
                   {"pixelOffset", {{"cartesian2", {0, -24}}}}}}});

  for (Gnss& s : gnss)
    doc.push_back({{"id", s.id},
                   {"name", s.id},
                   {"availability", whole},
                   {"position", sampledPosition(g.start, std::move(s.cartesian))},
                   {"point", {{"pixelSize", 4}, {"color", rgba({255, 255, 255, 255})}}},
                   {"label",
                    {{"text", s.id}, {"font", "10px sans-serif"}, {"fillColor", rgba({220, 220, 220, 255})},
                     {"pixelOffset", {{"cartesian2", {8, 0}}}}, {"horizontalOrigin", "LEFT"}}}});

  // LNSS satellites: the trajectory (MoonInertial) turned into MoonME at each grid epoch, one
  // transform per epoch for all of them (the frame service's transform is the costly part).
  std::vector<json> carts(satellites.size(), json::array());
  for (int i = 0; i < g.epochs; ++i) {
    const Epoch t = g.at(i);
    const FrameTransform mi_to_me = frames.transform(FrameId::MoonInertial, FrameId::MoonME, t);
    for (std::size_t k = 0; k < satellites.size(); ++k) {
      const Eigen::Vector3d r_m = mi_to_me.apply(satellites[k].trajectory->state(t)).position_m;
      carts[k].insert(carts[k].end(), {g.offset_s(i), r_m.x(), r_m.y(), r_m.z()});
    }
  }
  for (std::size_t k = 0; k < satellites.size(); ++k) {
    const SatelliteProducts& p = satellites[k];
    json& cart = carts[k];
    double period_s = osculatingPeriod_s(p.trajectory->state(g.start));
    if (period_s <= 0.0 || period_s > g.end_s()) period_s = g.end_s();
    doc.push_back({{"id", p.name},
                   {"name", p.name},
                   {"availability", whole},
                   {"position", sampledPosition(g.start, std::move(cart))},
                   {"point", {{"pixelSize", 9}, {"color", rgba(kLnssPathRgba)}}},
                   {"label",
                    {{"text", p.name}, {"font", "14px sans-serif"}, {"fillColor", rgba({255, 255, 255, 255})},
                     {"pixelOffset", {{"cartesian2", {12, 0}}}}, {"horizontalOrigin", "LEFT"}}},
                   // Path.json: the orbit one (osculating) period ahead and behind, 60 s apart.
                   {"path",
                    {{"leadTime", period_s}, {"trailTime", period_s}, {"resolution", g.step_s()}, {"width", 2},
                     {"material", {{"solidColor", {{"color", rgba(kLnssPathRgba)}}}}}}}});
  }

  // Lines of sight from the observation's rows (the unblocked lines per grid epoch).
  for (const SatelliteProducts& p : satellites) {
    const visibility::Timeline& tl = p.observation->timeline;
    std::vector<std::vector<std::pair<int, double>>> unblocked(tl.sats.size());
    for (const visibility::Timeline::Row& r : tl.rows)
      unblocked[static_cast<std::size_t>(r.sat)].push_back({r.epoch, r.los.cn0_dbhz});
    for (std::size_t k = 0; k < tl.sats.size(); ++k)
      doc.push_back(linePacket(g, tl.sats[k].id(), p.name, unblocked[k],
                               env.linkBudget().receiver().thresholdFor(tl.sats[k].system), tl.access[k]));
  }
  return doc;
}

Export exportScene(const pipeline::Environment& env, const pipeline::BodyShapes& bodies, const pipeline::RunSpan& span,
                   const ExportSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> names = settings.satellites;
  if (names.empty())
    for (const auto& o : env.scene().lnss) names.push_back(o.name);
  if (names.empty()) throw InputError(env.scene().file.string(), 0, "lnss", "at least one [[lnss]] satellite");
  for (const std::string& n : names) (void)env.lnss(n);  // InputError "satellite" before any work
  std::optional<pipeline::SharedGeometry> built;
  if (!settings.geometry) built = pipeline::prepareGeometry(env, bodies, settings.engine, span);
  const pipeline::SharedGeometry& geo = settings.geometry ? *settings.geometry : *built;
  const double tables_s = secondsSince(t0);
  std::vector<orbit::Trajectory> propagated;
  std::vector<const orbit::Trajectory*> trajectories;
  std::vector<pipeline::Observation> observations;
  propagated.reserve(names.size());
  observations.reserve(names.size());
  for (const std::string& n : names) {
    const orbit::Trajectory* given = nullptr;
    if (settings.trajectories) {
      const auto found = settings.trajectories->find(n);
      if (found != settings.trajectories->end()) given = &found->second;
    }
    if (given) {
      trajectories.push_back(given);
    } else {
      propagated.push_back(pipeline::propagateOver(env.lnss(n), env.scene(), span));
      trajectories.push_back(&propagated.back());
    }
    observations.push_back(pipeline::observe(env, geo, n, *trajectories.back(), span));
  }
  const double pipeline_s = secondsSince(t0);
  std::vector<SatelliteProducts> products;
  for (std::size_t i = 0; i < names.size(); ++i) products.push_back({names[i], trajectories[i], &observations[i]});
  Export e;
  e.document = buildCzml(env, span, products);
  std::size_t lines = 0;
  for (const auto& o : observations) lines += o.timeline.sats.size();
  e.summary = {{"satellites", names},
               {"epochs", observations.front().timeline.epochs},
               {"step_s", span.step.toSeconds()},
               {"duration_s", observations.front().timeline.duration_s},
               {"gnss_satellites", observations.front().timeline.sats.size()},
               {"lines_of_sight", lines},
               {"packets", e.document.size()},
               {"frame", "MoonME (referenceFrame FIXED)"},
               {"stage_times_s", {{"tables", tables_s}, {"propagate_observe", pipeline_s - tables_s},
                                  {"czml", secondsSince(t0) - pipeline_s}}}};
  return e;
}

std::uintmax_t writeCzml(const json& document, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::string text = "[\n";
  for (std::size_t i = 0; i < document.size(); ++i) text += document[i].dump() + (i + 1 < document.size() ? ",\n" : "\n");
  text += "]\n";
  writeFileAtomically(dir / "scene.czml", text);
  return text.size();
}

}  // namespace lnss::czml
