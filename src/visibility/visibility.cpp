#include "lnss/visibility/visibility.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/interpolation.hpp"
#include "lnss/core/units.hpp"
#include "lnss/link/attitude.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/shapes/segment_clip.hpp"

namespace lnss::visibility {
namespace {

constexpr double kC = units::kSpeedOfLight_mps;

}  // namespace

void VisibilitySettings::validate() const {
  std::vector<InputError> e;
  if (!(refine_tolerance_s > 0 && refine_tolerance_s <= 10)) e.emplace_back("visibility", 0, "refine_tolerance_s", "a tolerance in (0, 10] s");
  if (!std::isfinite(power_offset_db) || std::abs(power_offset_db) > 30) e.emplace_back("visibility", 0, "power_offset_db", "an offset within +-30 dB");
  if (!(gps_node_step_s >= 10 && gps_node_step_s <= 900)) e.emplace_back("visibility", 0, "gps_node_step_s", "a step in [10, 900] s");
  if (!e.empty()) throw InputError::combine(e);
}

std::string_view toString(Block b) {
  switch (b) {
    case Block::None: return "none";
    case Block::Earth: return "earth";
    case Block::Moon: return "moon";
    case Block::GpsBody: return "gps_body";
  }
  return "?";
}

std::string_view toString(EmptyCause c) {
  switch (c) {
    case EmptyCause::None: return "visible";
    case EmptyCause::Occulted: return "occulted";
    case EmptyCause::LinkLimited: return "link_limited";
    case EmptyCause::ShortTrack: return "short_track";
  }
  return "?";
}

struct SharedTables::Bodies {
  BodyStateTable moon, sun;
  std::optional<RotationTable> earth_rot, moon_rot;
  std::vector<std::vector<PosVel>> gps_ecef;  //!< [node][satellite], at t0 + h i
  Bodies(const TableSources& src, const Epoch& start, const Epoch& stop, double t0, double h, int n) {
    // The attitude tables are serial (one frame-service call per node), so they run beside the
    // Moon and Sun tables and the GPS states (which need no attitude until they are rotated).
    // Cubic Hermite between nodes: Moon (1800 s) within 3 mm of the ephemeris (measured in
    // test_visibility; 1/90 of the GPS tables' 0.25 m); Sun (1 h) ~1 m, used only for the
    // yaw-steering direction.
    const Epoch a = start - Duration::seconds(kRotationLead_s), b = stop + Duration::hours(1);
    const double span_s = (stop - start).toSeconds();
    // GPS satellites first, then Galileo (TableSources::satellites is in that order).
    std::vector<int> gps_prns, galileo_prns;
    for (const gnss::GpsSatellite& g : src.satellites)
      (g.system == gnss::GnssSystem::Galileo ? galileo_prns : gps_prns).push_back(g.prn);
    if (!galileo_prns.empty() && !src.galileo_orbits)
      throw UsageError("SharedTables: Galileo satellites without a Galileo orbit provider");
    for (std::size_t i = 0; i < src.satellites.size(); ++i)
      if ((src.satellites[i].system == gnss::GnssSystem::Galileo) != (i >= gps_prns.size()))
        throw UsageError("SharedTables: the satellites must list GPS before Galileo");
    gps_ecef.assign(static_cast<std::size_t>(n) + 1, std::vector<PosVel>(src.satellites.size()));
    tbb::parallel_invoke(
        [&] { earth_rot.emplace(src.frames, src.earth_fixed, FrameId::GCRF, a, b, Duration::hours(1)); },
        [&] { moon_rot.emplace(src.frames, src.moon_fixed, FrameId::GCRF, a, b, Duration::hours(1)); },
        [&] {
          // Margins of two nodes: the Sun is read 1.3 s before reception, and the run's span
          // stays off the one-sided differences at the end nodes (body_state_table.hpp).
          moon = BodyStateTable(src.ephemeris, Body::Moon, Body::Earth, start, 0.0, span_s, 3600.0, 1800.0);
          sun = BodyStateTable(src.ephemeris, Body::Sun, Body::Earth, start, 0.0, span_s, 7200.0, 3600.0);
        },
        [&] {
          tbb::parallel_for(0, n + 1, [&](int i) {
            const Epoch t = start + Duration::seconds(t0 + h * i);
            std::span<PosVel> out(gps_ecef[static_cast<std::size_t>(i)]);
            src.gps_orbits.statesEcef(gps_prns, t, out.first(gps_prns.size()));
            if (!galileo_prns.empty()) src.galileo_orbits->statesEcef(galileo_prns, t, out.subspan(gps_prns.size()));
          });
        });
  }
};

namespace {
int gpsNodeCount(const Epoch& start, const Epoch& stop, double h) {
  if (!(h >= 10 && h <= 900)) throw InputError("visibility", 0, "gps_node_step_s", "a step in [10, 900] s");
  return static_cast<int>(std::ceil(((stop - start).toSeconds() + 2 * h) / h));
}
}  // namespace

SharedTables::SharedTables(const TableSources& src, const Epoch& start_in, const Epoch& stop_in, double h)
    : SharedTables(src, start_in, stop_in, h, Bodies(src, start_in, stop_in, -h, h, gpsNodeCount(start_in, stop_in, h))) {}

SharedTables::SharedTables(const TableSources& src, const Epoch& start_in, const Epoch& stop_in, double h, Bodies&& b)
    : start(start_in),
      stop(stop_in),
      gps_node_step_s(h),
      sats(src.satellites),
      moon(std::move(b.moon)),
      sun(std::move(b.sun)),
      earth_rot(std::move(*b.earth_rot)),
      moon_rot(std::move(*b.moon_rot)) {
  if (src.earth_fixed != FrameId::ITRF) throw UsageError("SharedTables: the Earth mesh must be ITRF-fixed");
  for (const gnss::GpsSatellite& s : sats) link::GpsTransmitters::blockIndex(s.block);  // refuses unknown blocks up front
  // GPS tables: ECEF states from the constellation's provider, rotated to GCRF with the
  // Earth attitude table (r_G = R r_E, v_G = R (v_E + w x r_E)); cubic Hermite between
  // nodes (300 s: h^4/384 max|x^(4)| = 0.25 m for a 12 h orbit). Light time reaches ~1.4 s
  // before the first reception epoch: one node of margin.
  const double t0 = -h;
  const int n = static_cast<int>(b.gps_ecef.size()) - 1;
  std::vector<std::vector<PosVel>> nodes(sats.size(), std::vector<PosVel>(static_cast<std::size_t>(n) + 1));
  const Eigen::Vector3d w(0, 0, constants::kEarthRotationRate_radps);
  tbb::parallel_for(0, n + 1, [&](int i) {
    const double t_s = t0 + h * i;
    const Eigen::Matrix3d R = earthRotation(t_s);
    const std::vector<PosVel>& ecef = b.gps_ecef[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < sats.size(); ++k) {
      const PosVel& e = ecef[k];
      nodes[k][i] = {R * e.position_m, R * (e.velocity_mps + w.cross(e.position_m))};
    }
  });
  gps.reserve(sats.size());
  for (std::size_t k = 0; k < sats.size(); ++k) gps.emplace_back(t0, h, std::move(nodes[k]));
}

VisibilityModel::VisibilityModel(std::shared_ptr<const SharedTables> env, const orbit::Trajectory& lnss_mci,
                                 const link::LinkBudget& link, VisibilitySettings settings)
    : env_(std::move(env)), lnss_(lnss_mci), link_(link), settings_(settings) {
  settings_.validate();
  if (lnss_mci.frame() != FrameId::MoonInertial) throw UsageError("VisibilityModel: the LNSS trajectory must be MoonInertial");
  const auto [l0, l1] = lnss_mci.span();
  if (l0 > env_->start || l1 < env_->stop)
    throw CoverageError(lnss_mci.dataset(), (l0 > env_->start ? env_->start : env_->stop).toIso8601(TimeScale::UTC),
                        l0.toIso8601(TimeScale::UTC) + " .. " + l1.toIso8601(TimeScale::UTC));
}

UniformHermiteTable::UniformHermiteTable(double t0_s, double step_s, std::vector<PosVel> nodes)
    : t0_s_(t0_s), h_s_(step_s), n_(std::move(nodes)) {
  if (n_.size() < 2 || !(h_s_ > 0)) throw UsageError("UniformHermiteTable: needs >= 2 nodes and a positive step");
}

PosVel UniformHermiteTable::at(double t_s) const {
  const interp::GridPoint g = locate(t_s);  // clamped to the end intervals
  return at(g, interp::cubicHermite(g.s, h_s_));
}

PosVel UniformHermiteTable::at(const interp::GridPoint& g, const interp::CubicHermite& w) const {
  const PosVel& a = n_[g.interval];
  const PosVel& b = n_[g.interval + 1];
  return {interp::apply(w.value, a.position_m, a.velocity_mps, b.position_m, b.velocity_mps),
          interp::apply(w.derivative, a.position_m, a.velocity_mps, b.position_m, b.velocity_mps)};
}

PosVel VisibilityModel::lnssGcrf(double t_s) const {
  return lnss_.state(env_->start + Duration::seconds(t_s)) + env_->moon.state(t_s);
}

PosVel VisibilityModel::gpsGcrf(std::size_t sat, double t_s) const { return env_->gps[sat].at(t_s); }

shapes::EpochPoses VisibilityModel::poses(double t_s, const PosVel& lnss) const {
  // The Earth where the signal passes it (about |r_LNSS|/c before reception); the Moon at
  // reception (the lines pass the Moon within ~0.2 s of it; it turns by < 1 mm meanwhile).
  const double te = t_s - (settings_.light_time ? lnss.position_m.norm() / kC : 0.0);
  return {shapes::BodyPose{env_->earthRotation(te), Eigen::Vector3d::Zero()},
          shapes::BodyPose{env_->moonRotation(t_s), env_->moon.position_m(t_s)}};
}

Eigen::Vector3d VisibilityModel::sunAt(double t_s) const {
  // For the yaw-steering azimuth only: taken once per epoch ~1.3 s before reception (the Sun
  // direction seen from a GPS satellite turns by 1e-5 rad per second at most).
  return env_->sun.position_m(t_s - 1.3);
}

PosVel VisibilityModel::transmitter(const PosVel& G1, const PosVel& L, double dt1_s) const {
  // Light time: t_tx = t_rx - |r_L(t_rx) - r_G(t_tx)| / c by one fixed-point step from the
  // Earth-centre light time dt1 = |r_L|/c, which is within 0.09 s (26 560 km / c) of the
  // solution: the step contracts the error by |v_G| / c = 1.3e-5, to 1.2e-6 s, i.e. < 5 mm of
  // GPS motion. The state at the stepped time comes from G1 = r_G(t_rx - dt1) by a second-order
  // Taylor step with the two-body acceleration (|tau| < 0.09 s: the J2 part left out moves the
  // GPS satellite by < 5 um and its velocity by < 1e-4 m/s), not by a second table lookup.
  PosVel G = G1;
  const double tau_s = dt1_s - (L.position_m - G.position_m).norm() / kC;
  const double r2 = G.position_m.squaredNorm();
  const Eigen::Vector3d acc = (-constants::kEarthGm_m3ps2 / (r2 * std::sqrt(r2))) * G.position_m;
  G.position_m += tau_s * G.velocity_mps + (0.5 * tau_s * tau_s) * acc;
  G.velocity_mps += tau_s * acc;
  return G;
}

bool VisibilityModel::lineGeometry(LosSample& s, const PosVel& G, const PosVel& L) const {
  const Eigen::Vector3d d = L.position_m - G.position_m;
  s.range_m = d.norm();
  s.gps_m = G.position_m;
  s.lnss_m = L.position_m;
  const Eigen::Vector3d u = d / s.range_m;
  // d(range)/dt_rx with dt_tx/dt_rx = 1 - rangerate/c: rate = u.(v_L - v_G) / (1 - u.v_G/c).
  s.range_rate_mps = settings_.light_time ? u.dot(L.velocity_mps - G.velocity_mps) / (1.0 - u.dot(G.velocity_mps) / kC)
                                          : u.dot(L.velocity_mps - G.velocity_mps);
  // The back hemisphere of the Earth-deck panel looks through the satellite's own bus: no
  // signal, no link budget (C/N0 -inf; about half of all lines from the Moon end here). The
  // angle from the nadir boresight -r_G exceeds 90 deg exactly when r_G.(r_L - r_G) > 0, so
  // these lines skip the yaw-steering frame, the azimuth and the receive angle (left 0).
  if (G.position_m.dot(d) > 0.0) {
    s.block = Block::GpsBody;
    s.link.cn0_dbhz = -std::numeric_limits<double>::infinity();
    return false;
  }
  return true;
}

void VisibilityModel::lineLink(LosSample& s, std::size_t k, const Eigen::Vector3d& sun) const {
  const Eigen::Vector3d d = s.lnss_m - s.gps_m;
  const link::BodyAngles a = link::gpsBodyAngles(s.gps_m, sun, s.lnss_m);
  s.tx_off_boresight_rad = a.off_boresight_rad;
  s.tx_azimuth_rad = a.azimuth_rad;
  s.rx_off_boresight_rad = link::offBoresight(-s.lnss_m, -d);
  s.link = link_.evaluate(env_->sats[k].block, s.tx_off_boresight_rad, s.tx_azimuth_rad, s.rx_off_boresight_rad, s.range_m,
                          settings_.power_offset_db);
}

PosVel VisibilityModel::transmitterAt(double t_s, std::size_t k, const PosVel& L) const {
  if (!settings_.light_time) return gpsGcrf(k, t_s);
  const double dt1_s = L.position_m.norm() / kC;
  return transmitter(gpsGcrf(k, t_s - dt1_s), L, dt1_s);
}

LosSample VisibilityModel::line(double t_s, std::size_t k, const PosVel& L, const Eigen::Vector3d& sun,
                                shapes::Occluder* single) const {
  const PosVel G = transmitterAt(t_s, k, L);
  LosSample s;
  if (!lineGeometry(s, G, L)) {
    s.tx_off_boresight_rad = link::offBoresight(-G.position_m, L.position_m - G.position_m);
    return s;
  }
  lineLink(s, k, sun);
  if (single && s.block == Block::None) {
    const shapes::Segment seg{G.position_m, L.position_m};
    shapes::Blocker b = shapes::Blocker::None;
    single->occluded(std::span<const shapes::Segment>(&seg, 1), std::span<shapes::Blocker>(&b, 1));
    if (b == shapes::Blocker::Earth) s.block = Block::Earth;
    if (b == shapes::Blocker::Moon) s.block = Block::Moon;
  }
  return s;
}

void VisibilityModel::batch(double t_s, std::span<LosSample> out, shapes::EpochPoses& p,
                            const shapes::BoundingShells* shells) const {
  // One epoch, every satellite: the LNSS state, poses, Sun and the GPS tables' node interval
  // and Hermite weights are computed once (every GPS table shares one grid), then each line
  // as line() computes it. A GPS-bus line keeps only its block and C/N0 (line() reports its
  // range and transmit angle too); with shells, a line they block skips its link budget and
  // one they clear skips the occluder.
  const PosVel L = lnssGcrf(t_s);
  p = poses(t_s, L);
  const Eigen::Vector3d sun = sunAt(t_s);
  const double dt1_s = settings_.light_time ? L.position_m.norm() / kC : 0.0;
  const std::vector<UniformHermiteTable>& gps = env_->gps;
  if (out.empty()) return;
  const interp::GridPoint g = gps.front().locate(t_s - dt1_s);
  const interp::CubicHermite w = interp::cubicHermite(g.s, gps.front().step_s());
  const Eigen::Vector3d& earth_c = p.earth.translation_m;
  const Eigen::Vector3d& moon_c = p.moon.translation_m;
  for (std::size_t k = 0; k < out.size(); ++k) {
    LosSample& s = out[k];
    const PosVel G1 = gps[k].at(g, w);
    const PosVel G = settings_.light_time ? transmitter(G1, L, dt1_s) : G1;
    // The GPS-bus test first (lineGeometry's): such a line (about half) needs nothing else.
    if (G.position_m.dot(L.position_m - G.position_m) > 0.0) {
      s.block = Block::GpsBody;
      s.link = link::LinkTerms{};
      s.link.cn0_dbhz = -std::numeric_limits<double>::infinity();
      s.link_known = true;
      s.needs_occluder = false;
      continue;
    }
    s = LosSample{};
    lineGeometry(s, G, L);
    if (shells && !shellStep(s, earth_c, moon_c, *shells)) continue;
    lineLink(s, k, sun);
  }
  // An epoch where no line can be trackable (the occluder only removes lines) may be empty, and
  // its cause needs the link budgets the shells skipped (GridScan::above): they are computed
  // here, where the epoch's quantities are at hand.
  if (!shells) return;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out[k].block == Block::None && out[k].link.cn0_dbhz > cn0ThresholdDbhz(k)) return;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (!out[k].link_known) {
      lineLink(out[k], k, sun);
      out[k].link_known = true;
    }
}

bool VisibilityModel::shellStep(LosSample& s, const Eigen::Vector3d& earth_c, const Eigen::Vector3d& moon_c,
                                const shapes::BoundingShells& shells) const {
  const Eigen::Vector3d d = s.lnss_m - s.gps_m;
  const shapes::InnerSpan span = shapes::innerSpan(s.range_m, shells.endpoint_margin_m);
  const shapes::ShellVerdict e = shapes::shellVerdict(s.gps_m - earth_c, d, span, shells.earth_in_m, shells.earth_out_m);
  const shapes::ShellVerdict m = e == shapes::ShellVerdict::Blocked
                                     ? shapes::ShellVerdict::Clear
                                     : shapes::shellVerdict(s.gps_m - moon_c, d, span, shells.moon_in_m, shells.moon_out_m);
  // The Earth is tested before the Moon (occluder.hpp): a Moon verdict counts only when the
  // Earth's is Clear; anything undecided goes to the occluder whole.
  if (e == shapes::ShellVerdict::Blocked || (e == shapes::ShellVerdict::Clear && m == shapes::ShellVerdict::Blocked)) {
    s.block = e == shapes::ShellVerdict::Blocked ? Block::Earth : Block::Moon;
    s.link_known = false;
    s.needs_occluder = false;
    return false;
  }
  s.needs_occluder = e == shapes::ShellVerdict::Straddles || m == shapes::ShellVerdict::Straddles;
  return true;
}

LosSample VisibilityModel::evaluateLineShelled(double t_s, std::size_t k, shapes::EpochPoses& p,
                                               const shapes::BoundingShells& shells) const {
  // As evaluateLine, with the shells first: the poses (two attitude interpolations) only for a
  // line the occluder must see.
  const PosVel L = lnssGcrf(t_s);
  const PosVel G = transmitterAt(t_s, k, L);
  LosSample s;
  if (!lineGeometry(s, G, L)) {
    s.needs_occluder = false;
    return s;
  }
  if (!shellStep(s, Eigen::Vector3d::Zero(), env_->moon.position_m(t_s), shells)) return s;
  lineLink(s, k, sunAt(t_s));
  if (s.needs_occluder) p = poses(t_s, L);
  return s;
}

void VisibilityModel::evaluateLines(double t_s, std::span<LosSample> out, shapes::EpochPoses& p) const {
  batch(t_s, out, p, nullptr);
}

void VisibilityModel::evaluateLinesShelled(double t_s, std::span<LosSample> out, shapes::EpochPoses& p,
                                           const shapes::BoundingShells& shells) const {
  batch(t_s, out, p, &shells);
}

void VisibilityModel::evaluate(double t_s, const shapes::Occluder& occ, std::span<LosSample> out) const {
  shapes::EpochPoses p;
  evaluateLines(t_s, out, p);
  std::vector<shapes::Segment> segs;
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k < env_->sats.size(); ++k)
    if (out[k].block == Block::None) {
      segs.push_back({out[k].gps_m, out[k].lnss_m});
      idx.push_back(k);
    }
  std::vector<shapes::Blocker> b(segs.size());
  const std::vector<std::uint32_t> zero(segs.size(), 0);
  occ.occludedPosed(segs, zero, std::span<const shapes::EpochPoses>(&p, 1), b);
  for (std::size_t j = 0; j < idx.size(); ++j) {
    if (b[j] == shapes::Blocker::Earth) out[idx[j]].block = Block::Earth;
    if (b[j] == shapes::Blocker::Moon) out[idx[j]].block = Block::Moon;
  }
}

LosSample VisibilityModel::evaluateLine(double t_s, std::size_t sat, shapes::EpochPoses& p) const {
  const PosVel L = lnssGcrf(t_s);
  p = poses(t_s, L);
  return line(t_s, sat, L, sunAt(t_s), nullptr);
}

LosSample VisibilityModel::evaluateOne(double t_s, std::size_t sat, shapes::Occluder& occ) const {
  const PosVel L = lnssGcrf(t_s);
  const shapes::EpochPoses p = poses(t_s, L);
  occ.setPoses(p.earth, p.moon);
  return line(t_s, sat, L, sunAt(t_s), &occ);
}

Timeline computeTimeline(const VisibilityModel& model, shapes::Occluder& occ, double step_s, double duration_s,
                         TimelineRows rows) {
  Timeline tl = assembleTimeline(model, occ, step_s, duration_s, rows);
  tl.start = model.origin();
  tl.sats = model.satellites();
  std::vector<double> thr(tl.sats.size());
  for (std::size_t k = 0; k < thr.size(); ++k) thr[k] = model.cn0ThresholdDbhz(k);
  tl.by_system = systemMetrics(tl, thr);
  return tl;
}

}  // namespace lnss::visibility
