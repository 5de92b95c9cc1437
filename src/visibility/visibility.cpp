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
#include "line_lanes.hpp"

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
  gps = GpsStateTable(t0, h, static_cast<std::size_t>(n) + 1, nodes);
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

GpsStateTable::GpsStateTable(double t0_s, double step_s, std::size_t node_count, const std::vector<std::vector<PosVel>>& nodes)
    : t0_s_(t0_s), h_s_(step_s), sats_(nodes.size()), nodes_(node_count) {
  if (nodes_ < 2 || !(h_s_ > 0)) throw UsageError("GpsStateTable: needs >= 2 nodes and a positive step");
  for (const auto& n : nodes)
    if (n.size() != nodes_) throw UsageError("GpsStateTable: every satellite needs the same nodes");
  data_.resize(nodes_ * 6 * sats_);
  for (std::size_t i = 0; i < nodes_; ++i)
    for (std::size_t k = 0; k < sats_; ++k)
      for (int c = 0; c < 3; ++c) {
        data_[(i * 6 + static_cast<std::size_t>(c)) * sats_ + k] = nodes[k][i].position_m[c];
        data_[(i * 6 + 3 + static_cast<std::size_t>(c)) * sats_ + k] = nodes[k][i].velocity_mps[c];
      }
}

PosVel GpsStateTable::at(std::size_t sat, double t_s) const {
  // The lanes' Hermite step (line_lanes.cpp transmit, without light time): interp::apply per
  // component.
  const interp::GridPoint g = locate(t_s);  // clamped to the end intervals
  const interp::CubicHermite w = interp::cubicHermite(g.s, h_s_);
  const double* a = node(g.interval);
  const double* b = node(g.interval + 1);
  const std::size_t S = sats_, k = sat;
  PosVel out;
  for (std::size_t c = 0; c < 3; ++c) {
    out.position_m[c] = interp::apply(w.value, a[c * S + k], a[(c + 3) * S + k], b[c * S + k], b[(c + 3) * S + k]);
    out.velocity_mps[c] = interp::apply(w.derivative, a[c * S + k], a[(c + 3) * S + k], b[c * S + k], b[(c + 3) * S + k]);
  }
  return out;
}

PosVel VisibilityModel::lnssGcrf(double t_s) const {
  return lnss_.state(env_->start + Duration::seconds(t_s)) + env_->moon.state(t_s);
}

PosVel VisibilityModel::gpsGcrf(std::size_t sat, double t_s) const { return env_->gps.at(sat, t_s); }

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

namespace {

// What the lines of an epoch share, for the lanes: the GPS table's interval and weights at the
// Earth-centre light time, the LNSS state, the Sun and the body centres.
lanes::EpochInputs epochInputs(const SharedTables& env, bool light_time, double t_s, const PosVel& L,
                               const Eigen::Vector3d& sun, const Eigen::Vector3d& moon_c) {
  lanes::EpochInputs e;
  e.light_time = light_time;
  e.dt1_s = light_time ? L.position_m.norm() / kC : 0.0;
  const interp::GridPoint g = env.gps.locate(t_s - e.dt1_s);
  e.w = interp::cubicHermite(g.s, env.gps.step_s());
  e.node_a = env.gps.node(g.interval);
  e.node_b = env.gps.node(g.interval + 1);
  e.stride = env.gps.satellites();
  for (int c = 0; c < 3; ++c) {
    e.lnss[c] = L.position_m[c];
    e.lnss[3 + c] = L.velocity_mps[c];
    e.sun[c] = sun[c];
    e.earth_c[c] = 0.0;  // the Earth mesh is centred on the GCRF origin
    e.moon_c[c] = moon_c[c];
  }
  return e;
}

lanes::Shells laneShells(const shapes::BoundingShells& s) {
  return {s.endpoint_margin_m, s.earth_in_m, s.earth_out_m, s.moon_in_m, s.moon_out_m};
}

// A shells verdict pair (lanes::shells' flag): blocked by the Earth or the Moon, or not blocked
// and whether the occluder must still see it. The Earth is tested before the Moon
// (occluder.hpp): a Moon verdict counts only when the Earth's is Clear; anything undecided goes
// to the occluder whole.
struct ShellOutcome {
  Block block;
  bool needs_occluder;
};
ShellOutcome shellOutcome(std::uint8_t flag) {
  const auto e = static_cast<shapes::ShellVerdict>(flag & 3), m = static_cast<shapes::ShellVerdict>(flag >> 2);
  if (e == shapes::ShellVerdict::Blocked) return {Block::Earth, false};
  if (e == shapes::ShellVerdict::Clear && m == shapes::ShellVerdict::Blocked) return {Block::Moon, false};
  return {Block::None, e == shapes::ShellVerdict::Straddles || m == shapes::ShellVerdict::Straddles};
}

// Lane j's geometry into a sample (range, rate, ends).
void setGeometry(LosSample& s, const lanes::Lanes& x, std::size_t j, const PosVel& L) {
  s.range_m = x.range_m[j];
  s.range_rate_mps = x.rate_mps[j];
  s.gps_m = Eigen::Vector3d(x.gx[j], x.gy[j], x.gz[j]);
  s.lnss_m = L.position_m;
}

// A batch sample of lane j: every field set, as LosSample{} followed by setGeometry would leave
// it (no angles or link budget yet; setLink adds them). Field by field: assigning LosSample{}
// compiled to a `rep stos` that took 40 % of the batch's own time on a 1 s grid.
void freshSample(LosSample& s, const lanes::Lanes& x, std::size_t j, const PosVel& L) {
  s.block = Block::None;
  setGeometry(s, x, j, L);
  s.tx_off_boresight_rad = s.tx_azimuth_rad = s.rx_off_boresight_rad = 0.0;
  s.link = link::LinkTerms{};
  s.link_known = true;
  s.needs_occluder = true;
}

}  // namespace

void VisibilityModel::setLink(LosSample& s, std::size_t sat, double tx_off, double tx_az, double rx_off) const {
  s.tx_off_boresight_rad = tx_off;
  s.tx_azimuth_rad = tx_az;
  s.rx_off_boresight_rad = rx_off;
  s.link = link_.evaluate(env_->sats[sat].block, tx_off, tx_az, rx_off, s.range_m, settings_.power_offset_db);
}

void VisibilityModel::batch(double t_s, std::span<LosSample> out, shapes::EpochPoses& p,
                            const shapes::BoundingShells* shells) const {
  // One epoch, every satellite, in lanes (line_lanes.hpp): the LNSS state, poses, Sun and the
  // GPS table's interval and Hermite weights once, then the transmitters and the GPS-bus test
  // of all lines, the geometry of the lines that leave the bus side, the shells' verdicts, and
  // the angles and link budgets of the lines left. A GPS-bus line keeps only its block and
  // C/N0 (evaluateLine reports its range and transmit angle too); with shells, a line they
  // block skips its link budget and one they clear skips the occluder.
  const PosVel L = lnssGcrf(t_s);
  p = poses(t_s, L);
  const Eigen::Vector3d sun = sunAt(t_s);
  if (out.empty()) return;
  const lanes::EpochInputs e = epochInputs(*env_, settings_.light_time, t_s, L, sun, p.moon.translation_m);
  const std::optional<lanes::Shells> sh = shells ? std::optional<lanes::Shells>(laneShells(*shells)) : std::nullopt;
  lanes::Lanes x, y;
  for (std::size_t k0 = 0; k0 < out.size(); k0 += lanes::kLanes) {
    x.n = std::min(lanes::kLanes, out.size() - k0);
    lanes::transmit(e, k0, x);
    for (std::size_t j = 0; j < x.n; ++j) {
      if (!x.flag[j]) continue;
      LosSample& s = out[x.sat[j]];
      s.block = Block::GpsBody;
      s.link = link::LinkTerms{};
      s.link.cn0_dbhz = -std::numeric_limits<double>::infinity();
      s.link_known = true;
      s.needs_occluder = false;
    }
    lanes::compact(x, y, [](std::uint8_t bus) { return bus == 0; });
    lanes::geometry(e, y);
    lanes::Lanes* go = &y;
    if (sh) {
      lanes::shells(e, *sh, y);
      for (std::size_t j = 0; j < y.n; ++j) {
        LosSample& s = out[y.sat[j]];
        freshSample(s, y, j, L);
        const ShellOutcome o = shellOutcome(y.flag[j]);
        s.block = o.block;
        s.needs_occluder = o.needs_occluder;
        if (o.block != Block::None) s.link_known = false;
      }
      lanes::compact(y, x, [](std::uint8_t f) { return shellOutcome(f).block == Block::None; });
      go = &x;
    } else {
      for (std::size_t j = 0; j < y.n; ++j) {
        freshSample(out[y.sat[j]], y, j, L);
      }
    }
    lanes::angles(e, *go);
    for (std::size_t j = 0; j < go->n; ++j) setLink(out[go->sat[j]], go->sat[j], go->tx_off_rad[j], go->tx_az_rad[j], go->rx_off_rad[j]);
  }
  // An epoch where no line can be trackable (the occluder only removes lines) may be empty, and
  // its cause needs the link budgets the shells skipped (GridScan::above): they are computed
  // here, where the epoch's quantities are at hand.
  if (!shells) return;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out[k].block == Block::None && out[k].link.cn0_dbhz > cn0ThresholdDbhz(k)) return;
  for (std::size_t k0 = 0; k0 < out.size(); k0 += lanes::kLanes) {
    x.n = 0;
    for (std::size_t k = k0; k < std::min(out.size(), k0 + lanes::kLanes); ++k) {
      if (out[k].link_known) continue;
      x.sat[x.n] = static_cast<std::uint32_t>(k);
      x.gx[x.n] = out[k].gps_m.x(), x.gy[x.n] = out[k].gps_m.y(), x.gz[x.n] = out[k].gps_m.z();
      ++x.n;
    }
    lanes::angles(e, x);
    for (std::size_t j = 0; j < x.n; ++j) {
      LosSample& s = out[x.sat[j]];
      setLink(s, x.sat[j], x.tx_off_rad[j], x.tx_az_rad[j], x.rx_off_rad[j]);
      s.link_known = true;
    }
  }
}

LosSample VisibilityModel::single(double t_s, std::size_t k, const PosVel& L, const shapes::BoundingShells* shells) const {
  // One lane through the batch's stages: the same arithmetic as the batch's line.
  const lanes::EpochInputs e = epochInputs(*env_, settings_.light_time, t_s, L, sunAt(t_s), env_->moon.position_m(t_s));
  lanes::Lanes x;
  x.n = 1;
  lanes::transmit(e, k, x);
  const bool bus = x.flag[0] != 0;
  lanes::geometry(e, x);
  LosSample s;
  setGeometry(s, x, 0, L);
  if (bus) {
    s.block = Block::GpsBody;
    s.link.cn0_dbhz = -std::numeric_limits<double>::infinity();
    s.tx_off_boresight_rad = link::offBoresight(-s.gps_m, s.lnss_m - s.gps_m);
    s.needs_occluder = false;
    return s;
  }
  if (shells) {
    lanes::shells(e, laneShells(*shells), x);
    const ShellOutcome o = shellOutcome(x.flag[0]);
    s.block = o.block;
    s.needs_occluder = o.needs_occluder;
    if (o.block != Block::None) {
      s.link_known = false;
      return s;
    }
  }
  lanes::angles(e, x);
  setLink(s, k, x.tx_off_rad[0], x.tx_az_rad[0], x.rx_off_rad[0]);
  return s;
}

LosSample VisibilityModel::evaluateLineShelled(double t_s, std::size_t k, shapes::EpochPoses& p,
                                               const shapes::BoundingShells& shells) const {
  // As evaluateLine, with the shells first: the poses (two attitude interpolations) only for a
  // line the occluder must see.
  const PosVel L = lnssGcrf(t_s);
  LosSample s = single(t_s, k, L, &shells);
  if (s.block == Block::None && s.needs_occluder) p = poses(t_s, L);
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
  return single(t_s, sat, L, nullptr);
}

LosSample VisibilityModel::evaluateOne(double t_s, std::size_t sat, shapes::Occluder& occ) const {
  const PosVel L = lnssGcrf(t_s);
  const shapes::EpochPoses p = poses(t_s, L);
  occ.setPoses(p.earth, p.moon);
  LosSample s = single(t_s, sat, L, nullptr);
  if (s.block == Block::None) {
    const shapes::Segment seg{s.gps_m, s.lnss_m};
    shapes::Blocker b = shapes::Blocker::None;
    occ.occluded(std::span<const shapes::Segment>(&seg, 1), std::span<shapes::Blocker>(&b, 1));
    if (b == shapes::Blocker::Earth) s.block = Block::Earth;
    if (b == shapes::Blocker::Moon) s.block = Block::Moon;
  }
  return s;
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
