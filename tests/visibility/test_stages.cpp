// The timeline stages on an analytic line model: no scene, no mesh, no ephemeris. Two
// satellites whose C/N0 is a sinusoid in time and a Moon that crosses satellite 0's line in a
// known window, so every edge, interval and metric has a closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "lnss/shapes/analytic_occluder.hpp"
#include "lnss/visibility/visibility.hpp"

using namespace lnss;
using namespace lnss::visibility;

namespace {

constexpr double kPi = std::numbers::pi;
// C/N0 of satellite k: 20 + 10 sin(w t + phase_k) dB-Hz against a 15 dB-Hz threshold, so it is
// above the threshold while sin(w t + phase_k) > -1/2, i.e. outside [7pi/6, 11pi/6] mod 2pi.
constexpr double kW = 2 * kPi / 3600.0;  // one cycle per hour
constexpr double kPhase[2] = {0.1, 1.0};  // no crossing on a grid epoch (a knife edge in double)
// The Moon sits on satellite 0's line during [kBlock0, kBlock1] and far away otherwise; in that
// window satellite 0 is above the threshold and satellite 1 below it (sin(w t + 1) < -1/2 for
// t in [1527, 2728] s; sin(w t + 0.1) > -1/2 for t < 2043 s).
constexpr double kBlock0 = 1610.0, kBlock1 = 1910.0;

class SineModel final : public LineModel {
 public:
  std::size_t satelliteCount() const override { return 2; }
  void evaluateLines(double t_s, std::span<LosSample> out, shapes::EpochPoses& poses) const override {
    for (std::size_t k = 0; k < 2; ++k) out[k] = line(t_s, k);
    poses = posesAt(t_s);
  }
  LosSample evaluateLine(double t_s, std::size_t sat, shapes::EpochPoses& poses) const override {
    poses = posesAt(t_s);
    return line(t_s, sat);
  }
  double cn0ThresholdDbhz(std::size_t) const override { return 15.0; }
  double minTrackDuration_s() const override { return 40.0; }
  double refineTolerance_s() const override { return 1e-3; }

 private:
  // Lines far from the Earth (at the origin); satellite 0's and 1's 1e8 m apart.
  static LosSample line(double t_s, std::size_t k) {
    LosSample s;
    s.gps_m = Eigen::Vector3d(1e9, 1e8 * static_cast<double>(k), 0.0);
    s.lnss_m = s.gps_m + Eigen::Vector3d(1e8, 0.0, 0.0);
    s.range_m = 1e8;
    s.link.cn0_dbhz = 20.0 + 10.0 * std::sin(kW * t_s + kPhase[k]);
    return s;
  }
  static shapes::EpochPoses posesAt(double t_s) {
    shapes::EpochPoses p;
    const bool on_line = t_s >= kBlock0 && t_s <= kBlock1;
    p.moon.translation_m = on_line ? Eigen::Vector3d(1.05e9, 0.0, 0.0) : Eigen::Vector3d(0.0, 0.0, 5e9);
    return p;
  }
};

// Analytic truth: satellite k above the threshold at t.
bool above(double t, std::size_t k) { return std::sin(kW * t + kPhase[k]) > -0.5; }
bool trackableAt(double t, std::size_t k) { return above(t, k) && !(k == 0 && t >= kBlock0 && t <= kBlock1); }

// The edges of satellite k's trackable state in (0, T): the threshold crossings of the sinusoid
// and, for satellite 0, the Moon window.
std::vector<double> analyticEdges(std::size_t k, double T) {
  std::vector<double> e;
  for (int n = -1; n < 10; ++n)
    for (double x : {7 * kPi / 6, 11 * kPi / 6}) {
      const double t = (x + 2 * kPi * n - kPhase[k]) / kW;
      if (t > 0 && t < T) e.push_back(t);
    }
  if (k == 0)
    for (double t : {kBlock0, kBlock1})
      if (above(t, 0)) e.push_back(t);
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

// Oracle: the closed-form crossings t = (x + 2 pi n - phase) / w with sin x = -1/2, and the
// Moon window's ends. Tolerance: the refinement's 1 ms (bisection stops at a bracket <= 1 ms
// wide and reports its midpoint).
TEST(TimelineStages, RefinedEdgesAreTheAnalyticCrossings) {
  const SineModel model;
  shapes::AnalyticOccluder occ(shapes::AnalyticOccluderSettings{});
  const double T = 3 * 3600.0;
  const GridScan scan = scanGrid(model, occ, 60.0, static_cast<std::size_t>(T / 60.0) + 1, TimelineRows::Unblocked);
  for (std::size_t i = 0; i < scan.epochs; ++i)
    for (std::size_t k = 0; k < 2; ++k)
      ASSERT_EQ(scan.trackable[i * 2 + k] != 0, trackableAt(60.0 * static_cast<double>(i), k)) << "epoch " << i << " sat " << k;
  std::vector<EdgeBracket> edges = findEdges(scan);
  refineEdges(model, occ, edges);
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<double> got;
    for (const EdgeBracket& e : edges)
      if (e.sat == k) got.push_back(e.edge_s());
    const std::vector<double> want = analyticEdges(k, T);
    ASSERT_EQ(got.size(), want.size()) << "satellite " << k;
    for (std::size_t j = 0; j < want.size(); ++j) EXPECT_NEAR(got[j], want[j], 1e-3) << "satellite " << k << " edge " << j;
  }
}

// Oracle: the closed-form crossings again, for both refinements. The Moon window's two edges
// (an occultation) are bisected by both; the ten threshold crossings are found by root finding
// on C/N0 - threshold, in fewer samples than the bisection's 16 per edge (60 s / 2^16 < 1 ms).
TEST(TimelineStages, RootFindingAndBisectionFindTheSameEdgesRootFindingInFewerSamples) {
  const SineModel model;
  shapes::AnalyticOccluder occ(shapes::AnalyticOccluderSettings{});
  const double T = 3 * 3600.0;
  const GridScan scan = scanGrid(model, occ, 60.0, static_cast<std::size_t>(T / 60.0) + 1, TimelineRows::Unblocked);
  std::vector<EdgeBracket> root = findEdges(scan), bisect = root;
  const std::size_t n_root = refineEdges(model, occ, root, EdgeRefinement::RootFinding);
  const std::size_t n_bisect = refineEdges(model, occ, bisect, EdgeRefinement::Bisection);
  ASSERT_EQ(root.size(), bisect.size());
  EXPECT_EQ(n_bisect, 16 * bisect.size());
  EXPECT_LT(n_root, n_bisect / 2) << "root finding: " << n_root << " samples for " << root.size() << " edges";
  for (std::size_t e = 0; e < root.size(); ++e) {
    ASSERT_EQ(root[e].sat, bisect[e].sat);
    EXPECT_LE(root[e].hi_s - root[e].lo_s, 1e-3);
    EXPECT_LE(bisect[e].hi_s - bisect[e].lo_s, 1e-3);
    // Both brackets hold the same crossing: their midpoints are within one tolerance.
    EXPECT_NEAR(root[e].edge_s(), bisect[e].edge_s(), 1e-3) << "edge " << e;
    EXPECT_TRUE(root[e].lo_s < bisect[e].hi_s && bisect[e].lo_s < root[e].hi_s) << "the brackets overlap";
  }
}

// Oracle: the analytic predicate on the grid with the minimum-duration rule applied to the
// analytic spans (each span is minutes long, so every span is an access), and the exact
// coverage as the measure of the union of the analytic spans.
TEST(TimelineStages, IntervalsAndMetricsFollowTheAnalyticSpans) {
  const SineModel model;
  shapes::AnalyticOccluder occ(shapes::AnalyticOccluderSettings{});
  const double T = 3 * 3600.0;
  const Timeline tl = assembleTimeline(model, occ, 60.0, T);
  ASSERT_EQ(tl.epochs, 181);
  // Spans of satellite 0 from its analytic edges (trackable at t = 0: sin(0.1) > -1/2).
  const std::vector<double> e0 = analyticEdges(0, T);
  ASSERT_EQ(tl.access[0].size(), (e0.size() + 2) / 2);
  EXPECT_NEAR(tl.access[0].intervals().front().start_s, 0.0, 1e-12);
  EXPECT_NEAR(tl.access[0].intervals().front().stop_s, e0[0], 1e-3);
  // Grid metrics: an epoch counts when some satellite is visible there.
  int ge1 = 0;
  for (int i = 0; i < tl.epochs; ++i) ge1 += trackableAt(60.0 * i, 0) || trackableAt(60.0 * i, 1);
  EXPECT_DOUBLE_EQ(tl.metrics.visible_ge1_percent, 100.0 * ge1 / 181.0);
  EXPECT_EQ(tl.metrics.visible_ge4_percent, 0.0) << "two satellites never make four";
  // Exact coverage: the union of both satellites' spans, measured analytically on a 1 ms scan.
  double covered = 0.0;
  for (double t = 0.0005; t < T; t += 0.001) covered += (trackableAt(t, 0) || trackableAt(t, 1)) ? 0.001 : 0.0;
  EXPECT_NEAR(tl.metrics.visible_ge1_percent_exact, 100.0 * covered / T, 100.0 * 0.02 / T);  // ~12 edges x 1 ms
  // Every row is an unblocked line; the visible flag is the tracking rule.
  for (const Timeline::Row& r : tl.rows) {
    const double t = 60.0 * r.epoch;
    EXPECT_FALSE(r.sat == 0 && t >= kBlock0 && t <= kBlock1) << "a line through the Moon is not a row";
    EXPECT_EQ(r.visible, trackableAt(t, static_cast<std::size_t>(r.sat))) << "t " << t << " sat " << r.sat;
  }
}

// The Moon window on satellite 0 lies where satellite 1 is below the threshold: there the empty
// epochs are caused by the occultation, elsewhere by the link alone.
TEST(TimelineStages, EmptyEpochsNameTheirCause) {
  const SineModel model;
  shapes::AnalyticOccluder occ(shapes::AnalyticOccluderSettings{});
  const Timeline tl = assembleTimeline(model, occ, 60.0, 3 * 3600.0);
  int empty = 0;
  for (int i = 0; i < tl.epochs; ++i) {
    const double t = 60.0 * i;
    const bool any = trackableAt(t, 0) || trackableAt(t, 1);
    if (any) {
      EXPECT_EQ(tl.cause[i], EmptyCause::None);
      continue;
    }
    ++empty;
    const bool occulted = above(t, 0) && t >= kBlock0 && t <= kBlock1;
    EXPECT_EQ(tl.cause[i], occulted ? EmptyCause::Occulted : EmptyCause::LinkLimited) << "t " << t;
  }
  EXPECT_EQ(tl.metrics.empty_epochs, empty);
  EXPECT_GT(tl.metrics.empty_occulted, 0) << "the scenario is built to have occulted empty epochs";
}
