// The observe stage: the visibility timeline on the paper's scenes (pipeline::Environment,
// real meshes), over short spans: event edges against a
// brute-force 1 ms scan, light time and range rate against their definitions, the tracking
// rule, grid vs exact metrics, the attitude tables against the frame service, and the
// schedule written and read back exactly.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/timing/schedule.hpp"
#include "lnss/pipeline/body_shapes.hpp"
#include "lnss/pipeline/environment.hpp"
#include "lnss/visibility/visibility.hpp"

using namespace lnss;
using namespace lnss::visibility;

namespace {

struct VisRun {
  scene::SceneSettings scene;
  std::unique_ptr<pipeline::Environment> ctx;
  std::unique_ptr<pipeline::BodyShapes> bodies;
  std::unique_ptr<orbit::Trajectory> traj;
  std::unique_ptr<VisibilityModel> model;
  std::unique_ptr<shapes::Occluder> occ;
  Timeline tl;
};

TableSources sources(const VisRun& r) {
  return {r.ctx->gpsOrbits(), r.ctx->gps(), r.ctx->ephemeris(), r.ctx->frames(), r.bodies->earth.frame, r.bodies->moon.frame};
}

VisRun make(const std::string& name, double hours, pipeline::OcclusionEngine engine = pipeline::OcclusionEngine::Embree) {
  VisRun r;
  r.scene = scene::loadScene(std::string(LNSS_SOURCE_DIR) + "/scenes/" + name + ".toml");
  r.scene.scenario.duration = Duration::hours(hours);
  r.ctx = std::make_unique<pipeline::Environment>(r.scene);
  r.bodies = std::make_unique<pipeline::BodyShapes>(pipeline::buildBodyShapes(r.scene));
  const Epoch a = r.scene.scenario.start, b = a + r.scene.scenario.duration;
  r.traj = std::make_unique<orbit::Trajectory>(r.ctx->lnss(r.scene.lnss.front().name).propagate(a, b, Duration::seconds(60)));
  r.model = std::make_unique<VisibilityModel>(std::make_shared<const SharedTables>(sources(r), a, b), *r.traj,
                                              r.ctx->linkBudget());
  r.occ = pipeline::makeOccluder(engine, *r.bodies);
  r.tl = computeTimeline(*r.model, *r.occ, 60.0, hours * 3600.0);
  return r;
}

VisRun& llo() {
  static VisRun r = make("llo", 12.0);
  return r;
}

}  // namespace

// Oracle: a brute-force scan of the trackable predicate every 1 ms around each edge (the
// issue's definition); the edge must lie within the refinement tolerance (1 ms) of the first
// sample where the predicate flips.
TEST(Visibility, IntervalEdgesMatchABruteForceMillisecondScan) {
  VisRun& r = llo();
  int checked = 0;
  for (std::size_t k = 0; k < r.tl.sats.size() && checked < 8; ++k) {
    for (const Interval& iv : r.tl.trackable[k].intervals()) {
      for (const double edge : {iv.start_s, iv.stop_s}) {
        if (edge <= 0.0 || edge >= r.tl.duration_s || checked >= 8) continue;
        const double a = edge - 0.25, b = edge + 0.25;
        bool prev = r.model->trackable(r.model->evaluateOne(a, k, *r.occ), k);
        double flip = NAN;
        for (double t = a + 1e-3; t <= b; t += 1e-3) {
          const bool cur = r.model->trackable(r.model->evaluateOne(t, k, *r.occ), k);
          if (cur != prev) {
            flip = t;
            break;
          }
          prev = cur;
        }
        ASSERT_FALSE(std::isnan(flip)) << "no transition within 0.25 s of the edge at " << edge;
        EXPECT_LE(std::abs(flip - edge), 1.5e-3) << r.tl.sats[k].id() << " edge " << edge;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 6);
}

// Oracles: range = c (t_rx - t_tx) by construction of the light-time solution, checked
// against the GPS table at t_tx; range rate against a central difference of the range over
// +-0.5 s (cubic-Hermite tables: O(h^2) difference error ~1e-6 m/s).
TEST(Visibility, LightTimeAndRangeRateFollowTheirDefinitions) {
  VisRun& r = llo();
  for (std::size_t k = 0; k < r.tl.sats.size(); k += 5) {
    const double t = 1234.5;
    const LosSample s = r.model->evaluateOne(t, k, *r.occ);
    const double t_tx = t - s.range_m / units::kSpeedOfLight_mps;
    const Eigen::Vector3d g = r.model->gpsGcrf(k, t_tx).position_m;
    EXPECT_LT((g - s.gps_m).norm(), 0.02);  // 5 mm x iteration margin
    EXPECT_NEAR((r.model->lnssGcrf(t).position_m - g).norm(), s.range_m, 0.02);
    const double rp = r.model->evaluateOne(t + 0.5, k, *r.occ).range_m, rm = r.model->evaluateOne(t - 0.5, k, *r.occ).range_m;
    EXPECT_NEAR(s.range_rate_mps, rp - rm, 1e-3);
  }
}

TEST(Visibility, TrackingRuleAndMetricsAreConsistent) {
  VisRun& r = llo();
  const double min_s = r.ctx->linkBudget().receiver().min_track_duration_s;
  for (const IntervalSet& a : r.tl.access)
    for (const Interval& i : a.intervals()) EXPECT_GE(i.duration_s(), min_s);
  for (const Timeline::Row& row : r.tl.rows) {
    if (row.visible) {
      EXPECT_GT(row.los.cn0_dbhz, r.ctx->linkBudget().receiver().cn0_threshold_dbhz);
      EXPECT_TRUE(r.tl.access[row.sat].contains(row.epoch * 60.0));
    }
  }
  const Metrics& m = r.tl.metrics;
  // LLO at 100 km: the Moon hides the Earth for ~40 % of each 2 h orbit.
  EXPECT_GT(m.empty_occulted, 0);
  EXPECT_GT(m.visible_ge1_percent, 40.0);
  EXPECT_LT(m.visible_ge1_percent, 80.0);
  // Grid vs exact: they differ by the sampling of the ~12 interval edges of a 12 h span,
  // at most one step (60 s) each: 12 x 60 s / 43200 s = 1.7 %.
  EXPECT_NEAR(m.visible_ge1_percent, m.visible_ge1_percent_exact, 1.7);
  EXPECT_NEAR(m.max_ecop_s, m.max_ecop_exact_s, 60.0);
}

// Oracle: the FrameService (IAU 2006/2000A ITRF, IAU WGCCRE Moon) at off-node epochs; the
// slerp tables must stay within 1e-8 rad (6 cm at the Earth's surface, far inside the 1 m
// line-of-sight budget); measured 8e-10 / 2.4e-9 rad (rotation_table.hpp).
TEST(Visibility, AttitudeTablesReproduceTheFrameService) {
  VisRun& r = llo();
  const Epoch a = r.scene.scenario.start;
  const RotationTable earth(r.ctx->frames(), FrameId::ITRF, FrameId::GCRF, a, a + Duration::days(1), Duration::hours(1));
  const RotationTable moon(r.ctx->frames(), FrameId::MoonME, FrameId::GCRF, a, a + Duration::days(1), Duration::hours(1));
  double worst_e = 0, worst_m = 0;
  for (double t = 0; t < 86400; t += 1111.1) {
    const Epoch e = a + Duration::seconds(t);
    const auto ang = [](const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return Eigen::AngleAxisd(A.transpose() * B).angle(); };
    worst_e = std::max(worst_e, ang(earth.rotation(t), r.ctx->frames().rotation(FrameId::ITRF, FrameId::GCRF, e)));
    worst_m = std::max(worst_m, ang(moon.rotation(t), r.ctx->frames().rotation(FrameId::MoonME, FrameId::GCRF, e)));
  }
  std::printf("slerp attitude tables: Earth %.2e rad, Moon %.2e rad\n", worst_e, worst_m);
  EXPECT_LT(worst_e, 1e-8);
  EXPECT_LT(worst_m, 1e-8);
}

// The schedule reads back exactly: the timing module's strict reader (the filter's input path)
// parses every row, and each value equals the quantized in-memory row bit for bit
// (docs/schedule-format.md).
TEST(Visibility, ScheduleReadsBackLosslessly) {
  VisRun& r = llo();
  const timing::Schedule back = timing::parseSchedule(scheduleCsv(r.tl), "llo/schedule.csv");
  ASSERT_EQ(back.rows.size(), r.tl.rows.size());
  ASSERT_TRUE(back.start.has_value());
  EXPECT_LT(std::abs((*back.start - r.tl.start).toSeconds()), 1e-6);
  for (std::size_t i = 0; i < back.rows.size(); ++i) {
    const timing::ScheduleRow want = scheduleRow(r.tl, r.tl.rows[i]);
    const timing::ScheduleRow& got = back.rows[i];
    ASSERT_EQ(got.t_s, want.t_s);
    ASSERT_EQ(got.prn, want.prn);
    ASSERT_EQ(got.block, want.block);
    ASSERT_EQ(got.block, r.tl.sats[r.tl.rows[i].sat].block);
    ASSERT_EQ(got.visible, want.visible);
    const double a[] = {got.cn0_dbhz, got.range_m, got.range_rate_mps, got.off_boresight_deg, got.tx_azimuth_deg,
                        got.rx_off_boresight_deg, got.tx_gain_dbi, got.rx_gain_dbi};
    const double w[] = {want.cn0_dbhz, want.range_m, want.range_rate_mps, want.off_boresight_deg, want.tx_azimuth_deg,
                        want.rx_off_boresight_deg, want.tx_gain_dbi, want.rx_gain_dbi};
    for (int j = 0; j < 8; ++j) ASSERT_EQ(a[j], w[j]) << "row " << i << " column " << 5 + j;
  }
}

// The study keeps only the rows of lines trackable on the grid. Oracle: the full (unblocked)
// timeline: the same metrics and intervals, every visible row the same, and no visible row
// dropped.
TEST(Visibility, TrackableRowsKeepEveryVisibleRow) {
  VisRun& r = llo();
  const Timeline t = computeTimeline(*r.model, *r.occ, 60.0, 12 * 3600.0, TimelineRows::Trackable);
  EXPECT_LT(t.rows.size(), r.tl.rows.size());
  EXPECT_EQ(t.visible_count, r.tl.visible_count);
  EXPECT_EQ(t.metrics.max_ecop_exact_s, r.tl.metrics.max_ecop_exact_s);
  std::vector<Timeline::Row> a, b;
  for (const auto& x : r.tl.rows)
    if (x.visible) a.push_back(x);
  for (const auto& x : t.rows)
    if (x.visible) b.push_back(x);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].epoch, b[i].epoch);
    ASSERT_EQ(a[i].sat, b[i].sat);
    ASSERT_EQ(a[i].los.cn0_dbhz, b[i].los.cn0_dbhz);
    ASSERT_EQ(a[i].los.range_m, b[i].los.range_m);
  }
}

// Oracle: the Environment's ephemeris between table nodes, at s = 0.21, 0.5 and 0.79 of each
// interval (where the cubic Hermite's error terms peak). The Moon table (1800 s nodes,
// BodyStateTable: differenced node velocities) must stay within 5 mm, 1/50 of the GPS tables'
// 0.25 m. Measured ~1 mm (tests/ephem: 1.0 mm over 61 days). With ERFA's own node velocities
// (before) it was 2.75 mm at the midpoints, the only points tested then, but up to 0.55 m near
// s = 0.21 over 61 days: eraMoon98's velocity is 3 mm/s off the derivative of its position.
TEST(Visibility, MoonTableReproducesTheEphemeris) {
  VisRun& r = llo();
  const SharedTables env(sources(r), r.tl.start, r.tl.start + Duration::days(2), 300.0);
  double worst_m = 0;
  for (double t0 = 0.0; t0 < 2 * 86400.0; t0 += 1800.0)
    for (double f : {0.21, 0.5, 0.79}) {
      const double t = t0 + f * 1800.0;
      const PosVel want = r.ctx->bodyState(Body::Moon, Body::Earth, r.tl.start + Duration::seconds(t));
      worst_m = std::max(worst_m, (env.moon.position_m(t) - want.position_m).norm());
    }
  std::printf("Moon table, worst error between nodes: %.2e m\n", worst_m);
  EXPECT_LT(worst_m, 5e-3);
  // The coverage rule: one hour either side of the run, CoverageError beyond.
  EXPECT_NO_THROW(env.moon.state(-3600.0));
  EXPECT_THROW(env.moon.state(-3600.5), CoverageError);
  EXPECT_THROW(env.sun.state(2 * 86400.0 + 7200.5), CoverageError);
}

// Oracle: the constellation's provider itself (SGP4 here), rotated to GCRF by the frame
// service, at the tables' mid-node times over two days for every satellite. Cubic Hermite at
// 300 s: h^4/384 max|x^(4)| = 0.25 m for a 12 h orbit, plus the attitude table's 8e-10 rad
// (2 cm at GPS radius): bound 0.5 m (measured 0.36 m). Velocity: measured 0.073 m/s at the
// worst mid-node (3e-6 m/s at the nodes), well above the 3 mm/s a smooth 12 h orbit gives, so
// the provider's own series (SGP4/SDP4) is less smooth than that; bound 0.1 m/s (the range
// rate's use: Doppler-level, not the filter's noise). This test caught the attitude tables
// being read an hour off (their nodes start an hour before the run).
TEST(Visibility, GpsTablesReproduceTheProvider) {
  VisRun& r = llo();
  const SharedTables env(sources(r), r.tl.start, r.tl.start + Duration::days(2));
  // The Earth and Moon attitudes themselves, against the frame service at the same epochs.
  for (double t : {0.0, 4321.0, 86400.0}) {
    const Epoch e = r.tl.start + Duration::seconds(t);
    EXPECT_LT((env.earthRotation(t) - r.ctx->frames().rotation(FrameId::ITRF, FrameId::GCRF, e)).norm(), 1e-8);
    EXPECT_LT((env.moonRotation(t) - r.ctx->frames().rotation(r.bodies->moon.frame, FrameId::GCRF, e)).norm(), 1e-8);
  }
  const Eigen::Vector3d w(0, 0, constants::kEarthRotationRate_radps);
  double worst_m = 0, worst_mps = 0;
  for (double t = 150.0; t < 2 * 86400.0; t += 300.0 * 7) {
    const Epoch e = r.tl.start + Duration::seconds(t);
    const Eigen::Matrix3d R = r.ctx->frames().rotation(FrameId::ITRF, FrameId::GCRF, e);
    for (std::size_t k = 0; k < env.sats.size(); ++k) {
      const PosVel x = r.ctx->gpsOrbits().stateEcef(env.sats[k].prn, e);
      const PosVel g = env.gps.at(k, t);
      worst_m = std::max(worst_m, (g.position_m - R * x.position_m).norm());
      worst_mps = std::max(worst_mps, (g.velocity_mps - R * (x.velocity_mps + w.cross(x.position_m))).norm());
    }
  }
  std::printf("GPS tables, worst mid-node error: %.2e m, %.2e m/s\n", worst_m, worst_mps);
  EXPECT_LT(worst_m, 0.5);
  EXPECT_LT(worst_mps, 0.1);
}

// The GPS tables take all satellites of an instant in one call (one Earth rotation); that
// path must give exactly the per-satellite states (its oracle: stateEcef, bit for bit).
TEST(Visibility, BatchedGpsStatesEqualSingleStates) {
  VisRun& r = llo();
  const gnss::GpsOrbitProvider& orbits = r.ctx->gpsOrbits();
  const std::vector<int> prns = orbits.prns();
  std::vector<PosVel> batch(prns.size());
  for (int i = 0; i < 5; ++i) {
    const Epoch t = r.tl.start + Duration::hours(7.3 * i);
    orbits.statesEcef(prns, t, batch);
    for (std::size_t k = 0; k < prns.size(); ++k) {
      const PosVel one = orbits.stateEcef(prns[k], t);
      ASSERT_EQ(batch[k].position_m, one.position_m) << "PRN " << prns[k];
      ASSERT_EQ(batch[k].velocity_mps, one.velocity_mps) << "PRN " << prns[k];
    }
  }
  const std::vector<int> bad{prns.front(), 99};
  std::vector<PosVel> out(2);
  EXPECT_THROW(orbits.statesEcef(bad, r.tl.start, out), CoverageError);
}

// The schedule's fixed-decimal writer against its oracle, std::to_chars(fixed) of the quantized
// value: identical text for values over the columns' ranges (ranges to 4.2e8 m, negative values, -0.0,
// halves that round away), and for values outside the integer path (it falls back).
TEST(Visibility, FixedDecimalWriterMatchesToChars) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(-9.0, 8.7);
  const auto check = [](double v, int d) {
    const double q = quantize(v, d);
    std::string got, got_q;
    appendFixed(got, v, d);    // the writer rounds v itself ...
    appendFixed(got_q, q, d);  // ... and a quantized value reads back as itself
    ASSERT_EQ(got, got_q) << v << " at " << d << " decimals";
    char buf[400];
    const auto r = std::to_chars(buf, buf + sizeof buf, q, std::chars_format::fixed, d);
    ASSERT_EQ(got, std::string(buf, r.ptr)) << v << " at " << d << " decimals";
  };
  for (int i = 0; i < 200000; ++i) {
    const double v = (i % 2 ? -1.0 : 1.0) * std::pow(10.0, mag(rng));
    check(v, i % 7);
  }
  for (const double v : {0.0, -0.0, -0.00004, 0.00005, -0.5, 0.5, 1.5, 2.5, 99.99995, 4.2e8, -3.7e8, 1e30, -1e300})
    for (int d = 0; d <= 9; ++d) check(v, d);
}

// Engines: the analytic ellipsoid/sphere and the Embree meshes give the same timeline apart
// from lines within the tessellation band of a limb (level-6 meshes: sagitta < 0.5 km, i.e.
// < 0.3 s of LLO motion per edge), so the exact coverage agrees to 0.05 %.
TEST(Visibility, AnalyticAndEmbreeEnginesAgree) {
  VisRun& e = llo();
  VisRun a = make("llo", 12.0, pipeline::OcclusionEngine::Analytic);
  EXPECT_NEAR(a.tl.metrics.visible_ge1_percent_exact, e.tl.metrics.visible_ge1_percent_exact, 0.05);
  EXPECT_NEAR(a.tl.metrics.visible_ge4_percent_exact, e.tl.metrics.visible_ge4_percent_exact, 0.05);
  EXPECT_EQ(a.tl.metrics.access_intervals, e.tl.metrics.access_intervals);
}

namespace {
// The same engine with its bounding shells hidden: every unblocked line goes to it whole.
class WithoutShells final : public shapes::Occluder {
 public:
  explicit WithoutShells(shapes::Occluder& inner) : inner_(inner) {}
  void setPoses(const shapes::BodyPose& e, const shapes::BodyPose& m) override { inner_.setPoses(e, m); }
  void occluded(std::span<const shapes::Segment> s, std::span<shapes::Blocker> out) const override { inner_.occluded(s, out); }
  void occludedPosed(std::span<const shapes::Segment> s, std::span<const std::uint32_t> i,
                     std::span<const shapes::EpochPoses> p, std::span<shapes::Blocker> out) const override {
    inner_.occludedPosed(s, i, p, out);
  }
  std::string_view name() const override { return "without-shells"; }

 private:
  shapes::Occluder& inner_;
};
}  // namespace

// Oracle: the engine itself on every line. The grid scan tests the engine's bounding shells in
// the line batch and skips the link budget of lines they block (segment_clip.hpp); the timeline
// must be the same as when the engine sees every unblocked line and every link budget is
// computed: rows, counts, causes of empty epochs (which read the skipped budgets back) and
// metrics, exactly. Both scenes, so that Earth and Moon blocks are both exercised.
TEST(Visibility, ShellPretestInTheScanChangesNothing) {
  static VisRun elfo = make("elfo", 24.0);
  for (const char* name : {"llo", "elfo"}) {
    VisRun& r = std::string(name) == "llo" ? llo() : elfo;
    ASSERT_TRUE(r.occ->shells().has_value()) << name;
    WithoutShells plain(*r.occ);
    const Timeline a = computeTimeline(*r.model, plain, 60.0, r.tl.duration_s);
    const Timeline& b = r.tl;
    ASSERT_EQ(a.rows.size(), b.rows.size()) << name;
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      ASSERT_EQ(a.rows[i].epoch, b.rows[i].epoch);
      ASSERT_EQ(a.rows[i].sat, b.rows[i].sat);
      ASSERT_EQ(a.rows[i].visible, b.rows[i].visible);
      ASSERT_EQ(a.rows[i].los.cn0_dbhz, b.rows[i].los.cn0_dbhz);
      ASSERT_EQ(a.rows[i].los.range_m, b.rows[i].los.range_m);
    }
    EXPECT_EQ(a.unblocked_count, b.unblocked_count) << name;
    EXPECT_EQ(a.visible_count, b.visible_count) << name;
    EXPECT_EQ(a.cause, b.cause) << name;
    EXPECT_EQ(a.metrics.empty_occulted, b.metrics.empty_occulted) << name;
    EXPECT_EQ(a.metrics.empty_link_limited, b.metrics.empty_link_limited) << name;
    EXPECT_EQ(a.metrics.max_ecop_exact_s, b.metrics.max_ecop_exact_s) << name;
    EXPECT_EQ(a.metrics.visible_ge4_percent_exact, b.metrics.visible_ge4_percent_exact) << name;
  }
}

// Oracle: the single-line path (one lane of the same kernel, line_lanes.hpp). The scan's batch
// (vectorised lanes, an AVX2 clone where the CPU has it) and the refinement's single lines must
// give the same line bit for bit, or an edge's bracket could disagree with the scan that found
// it: every field of every line that is not in the GPS bus, with and without the shells, at
// 200 epochs of both scenes (Earth, Moon and shell-straddling lines all occur).
TEST(Visibility, BatchLanesEqualSingleLinesBitForBit) {
  static VisRun elfo = make("elfo", 24.0);
  for (const char* name : {"llo", "elfo"}) {
    VisRun& r = std::string(name) == "llo" ? llo() : elfo;
    const shapes::BoundingShells shells = *r.occ->shells();
    const std::size_t S = r.model->satelliteCount();
    std::vector<LosSample> batch(S), shelled(S);
    std::size_t compared = 0, shell_blocked = 0;
    for (int i = 0; i < 200; ++i) {
      const double t = 3.7 + (r.tl.duration_s - 10.0) * i / 200.0;
      shapes::EpochPoses p, q;
      r.model->evaluateLines(t, batch, p);
      r.model->evaluateLinesShelled(t, shelled, q, shells);
      for (std::size_t k = 0; k < S; ++k) {
        shapes::EpochPoses p1;
        const LosSample one = r.model->evaluateLine(t, k, p1);
        const LosSample one_shelled = r.model->evaluateLineShelled(t, k, p1, shells);
        ASSERT_EQ(batch[k].block, one.block) << name << " t " << t << " sat " << k;
        ASSERT_EQ(shelled[k].block, one_shelled.block) << name << " t " << t << " sat " << k;
        // The batch also computes the budgets the shells skipped at an epoch where no line can be
        // trackable (the empty epoch's cause); a single line does not know its epoch.
        ASSERT_TRUE(shelled[k].link_known == one_shelled.link_known || !one_shelled.link_known);
        if (batch[k].block == Block::GpsBody) {
          ASSERT_EQ(batch[k].link.cn0_dbhz, one.link.cn0_dbhz);
          continue;
        }
        LosSample reference = one_shelled;  // with the budget the batch filled in, from the unshelled line
        if (shelled[k].link_known && !one_shelled.link_known) {
          reference.link = one.link;
          reference.tx_off_boresight_rad = one.tx_off_boresight_rad;
          reference.tx_azimuth_rad = one.tx_azimuth_rad;
          reference.rx_off_boresight_rad = one.rx_off_boresight_rad;
          reference.link_known = true;
        }
        using Pair = std::pair<const LosSample*, const LosSample*>;
        for (const auto& [b, o] : {Pair{&batch[k], &one}, Pair{&shelled[k], &reference}}) {
          ASSERT_EQ(b->range_m, o->range_m) << name << " t " << t << " sat " << k;
          ASSERT_EQ(b->range_rate_mps, o->range_rate_mps);
          ASSERT_EQ(b->gps_m, o->gps_m);
          ASSERT_EQ(b->lnss_m, o->lnss_m);
          ASSERT_EQ(b->needs_occluder, o->needs_occluder);
          if (!b->link_known) continue;
          ASSERT_EQ(b->tx_off_boresight_rad, o->tx_off_boresight_rad);
          ASSERT_EQ(b->tx_azimuth_rad, o->tx_azimuth_rad);
          ASSERT_EQ(b->rx_off_boresight_rad, o->rx_off_boresight_rad);
          ASSERT_EQ(b->link.cn0_dbhz, o->link.cn0_dbhz);
        }
        shell_blocked += shelled[k].block != Block::None;
        ++compared;
      }
    }
    EXPECT_GT(compared, 1000u) << name;
    EXPECT_GT(shell_blocked, 0u) << name;
  }
}

// Oracle: the bisection of every edge (the refinement before root finding). On the real scene
// the root finding's brackets hold the same edges (overlapping brackets, midpoints within the
// 1 ms tolerance) in fewer samples.
TEST(Visibility, RootFoundEdgesAreTheBisectedOnes) {
  VisRun& r = llo();
  const GridScan scan = scanGrid(*r.model, *r.occ, 60.0, static_cast<std::size_t>(r.tl.epochs), TimelineRows::Trackable);
  std::vector<EdgeBracket> root = findEdges(scan), bisect = root;
  ASSERT_GT(root.size(), 50u);
  const std::size_t n_root = refineEdges(*r.model, *r.occ, root, EdgeRefinement::RootFinding);
  const std::size_t n_bisect = refineEdges(*r.model, *r.occ, bisect, EdgeRefinement::Bisection);
  EXPECT_LT(n_root, n_bisect);
  for (std::size_t e = 0; e < root.size(); ++e) {
    EXPECT_LE(root[e].hi_s - root[e].lo_s, r.model->refineTolerance_s());
    EXPECT_NEAR(root[e].edge_s(), bisect[e].edge_s(), r.model->refineTolerance_s()) << "edge " << e;
    EXPECT_TRUE(root[e].lo_s < bisect[e].hi_s && bisect[e].lo_s < root[e].hi_s) << "edge " << e;
  }
}
