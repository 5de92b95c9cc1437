// The timeline in four stages (visibility.hpp): scan the grid, refine the edges, the access
// intervals, the metrics. Each stage sees the model only through LineModel.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/relativity/light_time.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::visibility {
namespace {

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

Block blockOf(shapes::Blocker b, Block otherwise) {
  if (b == shapes::Blocker::Earth) return Block::Earth;
  if (b == shapes::Blocker::Moon) return Block::Moon;
  return otherwise;
}

}  // namespace

GridScan scanGrid(const LineModel& model, shapes::Occluder& occ, double step_s, std::size_t N, TimelineRows which_rows) {
  GridScan g;
  const std::size_t S = model.satelliteCount();
  g.epochs = N;
  g.sats = S;
  g.step_s = step_s;
  std::vector<double> thr(S);  // per satellite: each system has its own tracking threshold
  for (std::size_t k = 0; k < S; ++k) thr[k] = model.cn0ThresholdDbhz(k);
  g.trackable.assign(N * S, 0);
  g.above.assign(N * S, 0);
  g.unblocked_count.assign(N, 0);
  // The occluder's bounding shells, tested per line in the batch: most lines are decided there
  // by distance alone, and only those in a shell's band reach the occluder.
  const std::optional<shapes::BoundingShells> shells = occ.shells();
  const auto keep = [which_rows](bool trackable) {
    return which_rows == TimelineRows::Unblocked || (which_rows == TimelineRows::Trackable && trackable);
  };
  // In chunks of epochs: lines and link budgets in parallel (TBB), then one occlusion batch per
  // chunk (the engines thread it themselves).
  constexpr std::size_t kChunk = 2048;
  std::vector<LosSample> buf(kChunk * S);
  std::vector<shapes::EpochPoses> poses(kChunk);
  std::vector<shapes::Segment> segs;
  std::vector<std::uint32_t> pose_index, line_index;
  std::vector<shapes::Blocker> blockers;
  std::vector<LosSample> last(S);  // the previous chunk's last epoch
  for (std::size_t c0 = 0; c0 < N; c0 += kChunk) {
    const std::size_t n = std::min(kChunk, N - c0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t j = r.begin(); j != r.end(); ++j) {
        const double t_s = static_cast<double>(c0 + j) * step_s;
        const std::span<LosSample> out(&buf[j * S], S);
        if (shells) model.evaluateLinesShelled(t_s, out, poses[j], *shells);
        else model.evaluateLines(t_s, out, poses[j]);
      }
    });
    // The chunk's bookkeeping in parallel too (per-epoch counts, then prefix offsets), so that
    // only the occlusion batch itself is one call.
    std::vector<std::size_t> nseg(n + 1, 0), nrow(n + 1, 0);
    const auto perEpoch = [&](auto&& f) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t j = r.begin(); j != r.end(); ++j) f(j);
      });
    };
    const auto toOcclude = [](const LosSample& b) { return b.block == Block::None && b.needs_occluder; };
    perEpoch([&](std::size_t j) {
      for (std::size_t k = 0; k < S; ++k) nseg[j + 1] += toOcclude(buf[j * S + k]);
    });
    for (std::size_t j = 0; j < n; ++j) nseg[j + 1] += nseg[j];
    segs.resize(nseg[n]);
    pose_index.resize(nseg[n]);
    line_index.resize(nseg[n]);
    perEpoch([&](std::size_t j) {
      std::size_t q = nseg[j];
      for (std::size_t k = 0; k < S; ++k) {
        const LosSample& b = buf[j * S + k];
        if (!toOcclude(b)) continue;
        segs[q] = {b.gps_m, b.lnss_m};
        pose_index[q] = static_cast<std::uint32_t>(j);
        line_index[q++] = static_cast<std::uint32_t>(j * S + k);
      }
    });
    blockers.assign(segs.size(), shapes::Blocker::None);
    if (!segs.empty()) occ.occludedPosed(segs, pose_index, std::span<const shapes::EpochPoses>(poses.data(), n), blockers);
    perEpoch([&](std::size_t j) {
      const std::size_t i = c0 + j;
      for (std::size_t q = nseg[j]; q < nseg[j + 1]; ++q) buf[line_index[q]].block = blockOf(blockers[q], Block::None);
      bool any_trackable = false, any_unknown = false;
      for (std::size_t k = 0; k < S; ++k) {
        const LosSample& s = buf[j * S + k];
        g.above[i * S + k] = s.link_known && s.link.cn0_dbhz > thr[k] && s.block != Block::GpsBody;
        any_unknown |= !s.link_known;
        if (s.block != Block::None) continue;
        g.trackable[i * S + k] = s.link.cn0_dbhz > thr[k];
        any_trackable |= g.trackable[i * S + k] != 0;
        ++g.unblocked_count[i];
        nrow[j + 1] += keep(g.trackable[i * S + k] != 0);
      }
      // Where nothing is trackable, whether a blocked line was above the threshold names the
      // epoch's cause if it turns out empty (computeMetrics): the link budgets the shells skipped.
      if (!any_trackable && any_unknown) {
        shapes::EpochPoses p;
        for (std::size_t k = 0; k < S; ++k)
          if (!buf[j * S + k].link_known)
            g.above[i * S + k] = model.evaluateLine(static_cast<double>(i) * step_s, k, p).link.cn0_dbhz > thr[k];
      }
    });
    // The lines on either side of each change of trackable state (the first epoch of a chunk
    // compares with the last of the previous one, whose lines `last` keeps).
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = c0 + j;
      if (i == 0) continue;
      for (std::size_t k = 0; k < S; ++k) {
        if (g.trackable[i * S + k] == g.trackable[(i - 1) * S + k]) continue;
        const LosSample& before = j > 0 ? buf[(j - 1) * S + k] : last[k];
        const LosSample& after = buf[j * S + k];
        g.edge_ends.push_back({(i - 1) * S + k, before.link.cn0_dbhz, before.block == Block::None});
        g.edge_ends.push_back({i * S + k, after.link.cn0_dbhz, after.block == Block::None});
      }
    }
    std::copy(buf.begin() + static_cast<std::ptrdiff_t>((n - 1) * S), buf.begin() + static_cast<std::ptrdiff_t>(n * S), last.begin());
    for (std::size_t j = 0; j < n; ++j) nrow[j + 1] += nrow[j];
    const std::size_t base = g.rows.size();
    g.rows.resize(base + nrow[n]);  // unwritten (Timeline::Rows): every new row is written below
    perEpoch([&](std::size_t j) {
      const std::size_t i = c0 + j;
      std::size_t q = base + nrow[j];
      for (std::size_t k = 0; k < S; ++k) {
        const LosSample& s = buf[j * S + k];
        if (s.block != Block::None || !keep(g.trackable[i * S + k] != 0)) continue;
        const Eigen::Vector3f u = (s.gps_m - s.lnss_m).normalized().cast<float>();
        g.rows[q++] = {static_cast<int>(i), static_cast<int>(k), false,
                       {s.link.cn0_dbhz, s.range_m, s.range_rate_mps, s.tx_off_boresight_rad, s.tx_azimuth_rad,
                        s.rx_off_boresight_rad, s.link.tx_gain_dbi, s.link.rx_gain_dbi, {u(0), u(1), u(2)},
                        static_cast<float>(relativity::shapiroDelay_m(s.gps_m, s.lnss_m, Eigen::Vector3d::Zero(),
                                                                      constants::kEarthGm_m3ps2))}};
      }
    });
    // Room for the rest of the rows at the rate of the chunks so far (one reallocation, not a
    // doubling of a ~200 MB vector near the end).
    if (c0 == 0 && n < N) g.rows.reserve(g.rows.size() * (N + n - 1) / n * 21 / 20 + S);
  }
  // By index, each line once (a line between two changes is the end of both).
  std::sort(g.edge_ends.begin(), g.edge_ends.end(), [](const GridScan::EdgeEnd& a, const GridScan::EdgeEnd& b) { return a.index < b.index; });
  g.edge_ends.erase(std::unique(g.edge_ends.begin(), g.edge_ends.end(),
                                [](const GridScan::EdgeEnd& a, const GridScan::EdgeEnd& b) { return a.index == b.index; }),
                    g.edge_ends.end());
  g.lines_of_sight = N * S;
  return g;
}

std::vector<EdgeBracket> findEdges(const GridScan& g) {
  const std::size_t S = g.sats, N = g.epochs;
  std::vector<EdgeBracket> edges;
  const auto end = [&g](std::size_t index) -> const GridScan::EdgeEnd* {
    const auto it = std::lower_bound(g.edge_ends.begin(), g.edge_ends.end(), index,
                                     [](const GridScan::EdgeEnd& e, std::size_t x) { return e.index < x; });
    return it != g.edge_ends.end() && it->index == index ? &*it : nullptr;
  };
  for (std::size_t k = 0; k < S; ++k)
    for (std::size_t i = 1; i < N; ++i)
      if (g.trackable[i * S + k] != g.trackable[(i - 1) * S + k]) {
        EdgeBracket e{k, static_cast<double>(i - 1) * g.step_s, static_cast<double>(i) * g.step_s,
                      g.trackable[(i - 1) * S + k] != 0};
        const GridScan::EdgeEnd* a = end((i - 1) * S + k);
        const GridScan::EdgeEnd* b = end(i * S + k);
        if (a && b) {
          e.ends_known = true;
          e.lo_cn0_dbhz = a->cn0_dbhz;
          e.hi_cn0_dbhz = b->cn0_dbhz;
          e.lo_unblocked = a->unblocked;
          e.hi_unblocked = b->unblocked;
        }
        edges.push_back(e);
      }
  return edges;
}

namespace {

// The lines of satellites sat[e] at times t_s[e], occluded in one batch (the engines thread it).
struct EdgeSamples {
  std::vector<LosSample> line;
  std::vector<shapes::EpochPoses> poses;
  std::vector<shapes::Segment> segs;
  std::vector<std::uint32_t> idx;
  std::vector<shapes::Blocker> blockers;

  void evaluate(const LineModel& model, shapes::Occluder& occ, const std::vector<double>& t_s,
                const std::vector<std::size_t>& sat) {
    const std::size_t n = t_s.size();
    line.resize(n);
    poses.resize(n);
    // With the engine's shells, the lines they decide need neither poses nor the engine.
    const std::optional<shapes::BoundingShells> shells = occ.shells();
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t e) {
      line[e] = shells ? model.evaluateLineShelled(t_s[e], sat[e], poses[e], *shells) : model.evaluateLine(t_s[e], sat[e], poses[e]);
    });
    segs.clear();
    idx.clear();
    for (std::size_t e = 0; e < n; ++e)
      if (line[e].block == Block::None && line[e].needs_occluder) {
        segs.push_back({line[e].gps_m, line[e].lnss_m});
        idx.push_back(static_cast<std::uint32_t>(e));
      }
    blockers.assign(segs.size(), shapes::Blocker::None);
    if (!segs.empty()) occ.occludedPosed(segs, idx, poses, blockers);
    for (std::size_t q = 0; q < segs.size(); ++q) line[idx[q]].block = blockOf(blockers[q], line[idx[q]].block);
  }
};

std::size_t bisectEdges(const LineModel& model, shapes::Occluder& occ, std::vector<EdgeBracket>& edges) {
  const double tol = model.refineTolerance_s();
  std::size_t lines = 0;
  EdgeSamples mid;
  std::vector<double> t(edges.size());
  std::vector<std::size_t> sat(edges.size());
  for (std::size_t e = 0; e < edges.size(); ++e) sat[e] = edges[e].sat;
  // Every edge starts one grid step wide, so all halve together: each step evaluates every
  // midpoint in parallel and sends their lines to the occluder in one batch.
  while (!edges.empty() && edges.front().hi_s - edges.front().lo_s > tol) {
    for (std::size_t e = 0; e < edges.size(); ++e) t[e] = edges[e].edge_s();
    mid.evaluate(model, occ, t, sat);
    for (std::size_t e = 0; e < edges.size(); ++e)
      (model.trackable(mid.line[e], edges[e].sat) == edges[e].before ? edges[e].lo_s : edges[e].hi_s) = t[e];
    lines += edges.size();
  }
  return lines;
}

// Root finding on the trackable predicate with C/N0 - threshold as its continuous guide.
// Every sample's predicate decides which end of the bracket it replaces, so the bracket always
// holds the edge; the guide only proposes the next sample. Where the guide is C/N0 (both ends
// unblocked, so the link crosses the threshold there), the proposal is the Anderson-Bjorck
// regula falsi (Anderson & Bjorck 1973, BIT 13: the retained end's value is scaled by
// 1 - f_new / f_replaced, or 1/2, when one end is kept twice, so both ends converge), kept
// tol/2 inside the bracket so that a root near an end closes it, and replaced by a midpoint
// when the bracket did not halve in two samples. Occultation and GPS-bus edges (a mesh gives
// no signed distance) and any sample whose predicate disagrees with its guide are bisected.
std::size_t rootFindEdges(const LineModel& model, shapes::Occluder& occ, std::vector<EdgeBracket>& edges) {
  const double tol = model.refineTolerance_s();
  const std::size_t n = edges.size();
  struct Work {
    double a, b, fa = 0.0, fb = 0.0;  // a: the `before` end, b: the other
    double width_before = 0.0;        // b - a two samples ago
    double width_last = 0.0;
    int kept = 0;                     // +1: a kept last time, -1: b kept
    bool guided = false;
  };
  std::vector<Work> w(n);
  std::vector<double> t;
  std::vector<std::size_t> sat, active;
  EdgeSamples ends;
  std::size_t lines = 0;
  // The guide at both ends of every bracket: from the scan where it kept them, else evaluated.
  std::vector<std::size_t> unknown;
  for (std::size_t e = 0; e < n; ++e)
    if (!edges[e].ends_known) unknown.push_back(e);
  for (const std::size_t e : unknown) {
    t.push_back(edges[e].lo_s);
    sat.push_back(edges[e].sat);
  }
  for (const std::size_t e : unknown) {
    t.push_back(edges[e].hi_s);
    sat.push_back(edges[e].sat);
  }
  if (!unknown.empty()) ends.evaluate(model, occ, t, sat);
  lines += 2 * unknown.size();
  for (std::size_t q = 0; q < unknown.size(); ++q) {
    EdgeBracket& b = edges[unknown[q]];
    const LosSample& lo = ends.line[q];
    const LosSample& hi = ends.line[unknown.size() + q];
    // A sample whose predicate disagrees with the scan's (it cannot, the arithmetic is the
    // same; kept as a guard) leaves the edge to bisection.
    const bool consistent = model.trackable(lo, b.sat) == b.before && model.trackable(hi, b.sat) != b.before;
    b.lo_cn0_dbhz = lo.link.cn0_dbhz;
    b.hi_cn0_dbhz = hi.link.cn0_dbhz;
    b.lo_unblocked = consistent && lo.block == Block::None;
    b.hi_unblocked = consistent && hi.block == Block::None;
  }
  for (std::size_t e = 0; e < n; ++e) {
    const double thr = model.cn0ThresholdDbhz(edges[e].sat);
    w[e].a = edges[e].lo_s;
    w[e].b = edges[e].hi_s;
    w[e].width_before = w[e].width_last = 2.0 * (w[e].b - w[e].a);
    w[e].guided = edges[e].lo_unblocked && edges[e].hi_unblocked;
    w[e].fa = edges[e].lo_cn0_dbhz - thr;
    w[e].fb = edges[e].hi_cn0_dbhz - thr;
    if (w[e].b - w[e].a > tol) active.push_back(e);
  }
  EdgeSamples at;
  while (!active.empty()) {
    t.resize(active.size());
    sat.resize(active.size());
    for (std::size_t q = 0; q < active.size(); ++q) {
      Work& x = w[active[q]];
      const double width = x.b - x.a;
      double c = 0.5 * (x.a + x.b);
      if (x.guided && width <= 0.5 * x.width_before && x.fa != x.fb) {
        c = x.b - x.fb * (x.b - x.a) / (x.fb - x.fa);
        c = std::clamp(c, x.a + 0.5 * tol, x.b - 0.5 * tol);
      }
      t[q] = c;
      sat[q] = edges[active[q]].sat;
    }
    at.evaluate(model, occ, t, sat);
    lines += active.size();
    std::size_t still = 0;
    for (std::size_t q = 0; q < active.size(); ++q) {
      const std::size_t e = active[q];
      Work& x = w[e];
      const LosSample& s = at.line[q];
      const bool same_as_before = model.trackable(s, edges[e].sat) == edges[e].before;
      const double f = s.link.cn0_dbhz - model.cn0ThresholdDbhz(edges[e].sat);
      // The guide must agree with the predicate: an unblocked line, C/N0 on the side it says.
      if (x.guided && (s.block != Block::None || (f > 0.0) != model.trackable(s, edges[e].sat))) x.guided = false;
      x.width_before = x.width_last;
      x.width_last = x.b - x.a;
      if (same_as_before) {  // c replaces a; b is kept
        if (x.kept == -1) x.fb *= (1.0 - f / x.fa) > 0.0 ? 1.0 - f / x.fa : 0.5;
        x.a = t[q];
        x.fa = f;
        x.kept = -1;
      } else {  // c replaces b; a is kept
        if (x.kept == +1) x.fa *= (1.0 - f / x.fb) > 0.0 ? 1.0 - f / x.fb : 0.5;
        x.b = t[q];
        x.fb = f;
        x.kept = +1;
      }
      if (x.b - x.a > tol) active[still++] = e;
    }
    active.resize(still);
  }
  for (std::size_t e = 0; e < n; ++e) {
    edges[e].lo_s = w[e].a;
    edges[e].hi_s = w[e].b;
  }
  return lines;
}

}  // namespace

std::size_t refineEdges(const LineModel& model, shapes::Occluder& occ, std::vector<EdgeBracket>& edges,
                        EdgeRefinement method) {
  if (edges.empty()) return 0;
  return method == EdgeRefinement::Bisection ? bisectEdges(model, occ, edges) : rootFindEdges(model, occ, edges);
}

void accessIntervals(const GridScan& g, const std::vector<EdgeBracket>& edges, double min_track_s,
                     std::vector<IntervalSet>& trackable, std::vector<IntervalSet>& access) {
  const std::size_t S = g.sats, N = g.epochs;
  trackable.assign(S, IntervalSet());
  access.assign(S, IntervalSet());
  std::vector<std::vector<Interval>> spans(S);
  std::vector<double> open(S, -1.0);
  for (std::size_t k = 0; k < S; ++k)
    if (g.trackable[k]) open[k] = 0.0;
  for (const EdgeBracket& e : edges) {  // in time order per satellite
    if (!e.before) open[e.sat] = e.edge_s();
    else spans[e.sat].push_back({open[e.sat], e.edge_s()});
  }
  for (std::size_t k = 0; k < S; ++k) {
    if (g.trackable[(N - 1) * S + k]) spans[k].push_back({open[k], static_cast<double>(N - 1) * g.step_s});
    trackable[k] = IntervalSet(std::move(spans[k]));
    access[k] = trackable[k].withMinDuration(min_track_s);
  }
}

namespace {

// The grid and exact metrics of the satellites k with in[k] != 0, from the access intervals;
// `count` receives the visible satellites per epoch. A satellite is visible at a grid epoch
// exactly when an access interval contains it (accesses are trackable spans, whose edges lie
// strictly between grid epochs: the rows' visible flag), so no rows are needed. The causes of
// empty epochs are the caller's (they need the scan).
Metrics metricsOver(const Timeline& tl, std::size_t N, double step_s, const std::vector<std::uint8_t>& in,
                    std::vector<std::uint8_t>& count) {
  Metrics m;
  count.assign(N, 0);
  for (std::size_t k = 0; k < tl.access.size(); ++k) {
    if (!in[k]) continue;
    for (const Interval& iv : tl.access[k].intervals()) {
      // The grid epochs t = i step with start <= t <= stop (IntervalSet::contains).
      std::size_t i = static_cast<std::size_t>(std::max(0.0, std::floor(iv.start_s / step_s) - 1.0));
      while (i < N && static_cast<double>(i) * step_s < iv.start_s) ++i;
      for (; i < N && static_cast<double>(i) * step_s <= iv.stop_s; ++i) ++count[i];
    }
  }
  int ge1 = 0, ge4 = 0, run = 0, max_run = 0;
  double sum_visible = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const int c = count[i];
    sum_visible += c;
    m.max_visible = std::max(m.max_visible, c);
    if (c >= 1) ++ge1;
    if (c >= 4) ++ge4;
    if (c == 0) {
      ++m.empty_epochs;
      if (run == 0) ++m.ecop_count;
      max_run = std::max(max_run, ++run);
    } else {
      run = 0;
    }
  }
  m.visible_ge1_percent = 100.0 * ge1 / static_cast<double>(N);
  m.visible_ge4_percent = 100.0 * ge4 / static_cast<double>(N);
  m.max_ecop_s = max_run * step_s;
  m.mean_visible = sum_visible / static_cast<double>(N);
  const double span = static_cast<double>(N - 1) * step_s;
  std::vector<IntervalSet> access;
  for (std::size_t k = 0; k < tl.access.size(); ++k)
    if (in[k]) access.push_back(tl.access[k]);
  const IntervalSet one = IntervalSet::atLeast(access, 1), four = IntervalSet::atLeast(access, 4);
  m.visible_ge1_percent_exact = 100.0 * one.totalDuration_s() / span;
  m.visible_ge4_percent_exact = 100.0 * four.totalDuration_s() / span;
  const IntervalSet ecop = one.complement(0.0, span);
  m.ecop_count_exact = static_cast<int>(ecop.size());
  m.ecop_histogram.assign(5, 0);
  for (const Interval& e : ecop.intervals()) {
    m.max_ecop_exact_s = std::max(m.max_ecop_exact_s, e.duration_s());
    const double min = e.duration_s() / 60.0;
    ++m.ecop_histogram[min < 5 ? 0 : min < 15 ? 1 : min < 30 ? 2 : min < 60 ? 3 : 4];
  }
  m.mean_ecop_exact_s = ecop.empty() ? 0.0 : ecop.totalDuration_s() / static_cast<double>(ecop.size());
  for (const IntervalSet& x : access) m.access_intervals += static_cast<int>(x.size());
  return m;
}

}  // namespace

void computeMetrics(const GridScan& g, Timeline& tl) {
  const std::size_t S = g.sats, N = g.epochs;
  const double step_s = g.step_s;
  for (Timeline::Row& r : tl.rows)
    r.visible = g.trackable[r.epoch * S + r.sat] && tl.access[r.sat].contains(r.epoch * step_s);
  Metrics& m = tl.metrics;
  m = metricsOver(tl, N, step_s, std::vector<std::uint8_t>(S, 1), tl.visible_count);
  tl.cause.assign(N, EmptyCause::None);
  for (std::size_t i = 0; i < N; ++i) {
    if (tl.visible_count[i] != 0) continue;
    bool any_track = false, any_above = false;
    for (std::size_t k = 0; k < S; ++k) {
      any_track |= g.trackable[i * S + k] != 0;
      any_above |= g.above[i * S + k] != 0;
    }
    tl.cause[i] = any_track ? EmptyCause::ShortTrack : any_above ? EmptyCause::Occulted : EmptyCause::LinkLimited;
    if (tl.cause[i] == EmptyCause::ShortTrack) ++m.empty_short_track;
    if (tl.cause[i] == EmptyCause::Occulted) ++m.empty_occulted;
    if (tl.cause[i] == EmptyCause::LinkLimited) ++m.empty_link_limited;
  }
}

std::vector<SystemMetrics> systemMetrics(const Timeline& tl, const std::vector<double>& threshold_dbhz) {
  std::vector<SystemMetrics> out;
  for (const gnss::GnssSystem sys : {gnss::GnssSystem::Gps, gnss::GnssSystem::Galileo}) {
    std::vector<std::uint8_t> in(tl.sats.size(), 0);
    SystemMetrics sm;
    sm.system = sys;
    for (std::size_t k = 0; k < tl.sats.size(); ++k)
      if (tl.sats[k].system == sys) {
        in[k] = 1;
        ++sm.satellites;
        sm.cn0_threshold_dbhz = threshold_dbhz.at(k);
      }
    if (sm.satellites == 0) continue;
    std::vector<std::uint8_t> count;
    sm.metrics = metricsOver(tl, static_cast<std::size_t>(tl.epochs), tl.step_s, in, count);
    out.push_back(std::move(sm));
  }
  if (out.size() < 2) out.clear();  // one system: its metrics are the timeline's
  return out;
}

Timeline assembleTimeline(const LineModel& model, shapes::Occluder& occ, double step_s, double duration_s,
                          TimelineRows rows) {
  if (!(step_s > 0) || !(duration_s > 0))
    throw InputError("scenario", 0, !(step_s > 0) ? "step_s" : "duration_days", "a positive value",
                     "a zero-length span has no timeline");
  Timeline tl;
  tl.step_s = step_s;
  tl.duration_s = duration_s;
  tl.epochs = static_cast<int>(std::floor(duration_s / step_s + 1e-9)) + 1;
  auto t0 = std::chrono::steady_clock::now();
  GridScan scan = scanGrid(model, occ, step_s, static_cast<std::size_t>(tl.epochs), rows);
  tl.rows = std::move(scan.rows);
  tl.unblocked_count = scan.unblocked_count;
  tl.lines_of_sight = scan.lines_of_sight;
  tl.times.geometry_s = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<EdgeBracket> edges = findEdges(scan);
  tl.lines_of_sight += refineEdges(model, occ, edges);
  accessIntervals(scan, edges, model.minTrackDuration_s(), tl.trackable, tl.access);
  tl.times.events_s = seconds(t0);
  t0 = std::chrono::steady_clock::now();
  computeMetrics(scan, tl);
  tl.times.metrics_s = seconds(t0);
  return tl;
}

}  // namespace lnss::visibility
