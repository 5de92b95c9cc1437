#include <algorithm>
#include <charconv>
#include <cstring>
#include <exception>
#include <thread>
#include <cmath>
#include <fstream>
#include <tbb/parallel_for.h>

#include "lnss/core/atomic_file.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/time/utc_labels.hpp"
#include "lnss/visibility/visibility.hpp"

namespace lnss::visibility {
namespace {

// Shortest fixed-notation representation that reads back to the same double (never an
// exponent: lnss-schedule/2 and /3, docs/schedule-format.md).
void put(std::string& o, double v) {
  char buf[400];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  o.append(buf, r.ptr);
}
constexpr double kPow10[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
}  // namespace

// Two decimal digits per table entry: "00", "01", ... "99".
constexpr char kDigitPairs[] =
    "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
    "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

// The schedule's columns carry a documented resolution (quantize()). With k = round(v 10^d)
// (|k| < 2^53), the quantized value q = k / 10^d lies within half an ulp of k / 10^d, so
// writing k's digits with the point inserted gives the same text as
// std::to_chars(quantize(v), fixed, d) (including "-0.000" where q is a negative zero: exactly
// when v is negative or -0) at a fraction of its cost. Writes at most 400 chars.
char* writeFixed(char* out, double v, int decimals) {
  if (decimals < 0 || decimals > 9) return std::to_chars(out, out + 400, v, std::chars_format::fixed, decimals).ptr;
  if (!(std::abs(v) < 1e15 / kPow10[decimals]))  // not a schedule value: the general path
    return std::to_chars(out, out + 400, quantize(v, decimals), std::chars_format::fixed, decimals).ptr;
  std::uint64_t a = static_cast<std::uint64_t>(std::llabs(std::llround(v * kPow10[decimals])));
  char buf[32];
  char* const e = buf + sizeof buf;
  char* p = e;
  int d = decimals;
  for (; d >= 2; d -= 2, a /= 100) std::memcpy(p -= 2, kDigitPairs + 2 * (a % 100), 2);
  if (d == 1) {
    *--p = static_cast<char>('0' + a % 10);
    a /= 10;
  }
  if (decimals > 0) *--p = '.';
  for (; a >= 100; a /= 100) std::memcpy(p -= 2, kDigitPairs + 2 * (a % 100), 2);
  if (a >= 10) std::memcpy(p -= 2, kDigitPairs + 2 * a, 2);
  else *--p = static_cast<char>('0' + a);
  if (std::signbit(v)) *--p = '-';
  const std::size_t n = static_cast<std::size_t>(e - p);
  std::memcpy(out, p, n);
  return out + n;
}

void appendFixed(std::string& o, double v, int decimals) {
  char buf[400];
  o.append(buf, static_cast<std::size_t>(writeFixed(buf, v, decimals) - buf));
}

namespace {
void put(std::string& o, int v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  o.append(buf, r.ptr);
}

UtcGridLabels utcStrings(const Timeline& tl) { return UtcGridLabels(tl.start, tl.step_s, static_cast<std::size_t>(tl.epochs)); }

std::string utcAt(const Timeline& tl, double t_s) {
  return (tl.start + Duration::seconds(t_s)).toIso8601(TimeScale::UTC, 3) + "Z";
}

}  // namespace

namespace {

// The numeric columns after `visible`, in file order, with their resolution (decimals).
struct Column {
  double timing::ScheduleRow::*field;
  int decimals;
};
constexpr Column kColumns[] = {
    {&timing::ScheduleRow::cn0_dbhz, 4},          {&timing::ScheduleRow::range_m, 4},
    {&timing::ScheduleRow::range_rate_mps, 5},    {&timing::ScheduleRow::off_boresight_deg, 6},
    {&timing::ScheduleRow::tx_azimuth_deg, 6},    {&timing::ScheduleRow::rx_off_boresight_deg, 6},
    {&timing::ScheduleRow::tx_gain_dbi, 4},       {&timing::ScheduleRow::rx_gain_dbi, 4}};

}  // namespace

namespace {
// A schedule row before its columns are quantized.
timing::ScheduleRow rawScheduleRow(const Timeline& tl, const Timeline::Row& r) {
  const Timeline::RowTerms& s = r.los;
  timing::ScheduleRow o;
  o.t_s = r.epoch * tl.step_s;
  o.prn = tl.sats[r.sat].prn;
  o.block = tl.sats[r.sat].block;
  o.system = tl.sats[r.sat].system;
  o.visible = r.visible;
  o.cn0_dbhz = s.cn0_dbhz;
  o.range_m = s.range_m;
  o.range_rate_mps = s.range_rate_mps;
  o.off_boresight_deg = s.tx_off_boresight_rad / units::kDegree;
  o.tx_azimuth_deg = s.tx_azimuth_rad / units::kDegree;
  o.rx_off_boresight_deg = s.rx_off_boresight_rad / units::kDegree;
  o.tx_gain_dbi = s.tx_gain_dbi;
  o.rx_gain_dbi = s.rx_gain_dbi;
  return o;
}
}  // namespace

timing::ScheduleRow scheduleRow(const Timeline& tl, const Timeline::Row& r) {
  timing::ScheduleRow o = rawScheduleRow(tl, r);
  for (const Column& c : kColumns) o.*c.field = quantize(o.*c.field, c.decimals);
  return o;
}

double quantize(double v, int decimals) {
  return std::round(v * kPow10[decimals]) / kPow10[decimals];
}

namespace {

constexpr std::size_t kScheduleBlock = 16384;  // rows per formatted block (~2 MB)

std::size_t scheduleBlocks(const Timeline& tl) { return (tl.rows.size() + kScheduleBlock - 1) / kScheduleBlock; }

// Schedule rows of blocks [b0, b1), formatted in parallel, one string per block.
std::vector<std::string> formatBlocks(const Timeline& tl, const UtcGridLabels& utc, std::size_t b0, std::size_t b1) {
  constexpr std::size_t kBlock = kScheduleBlock;
  std::vector<std::string> parts(b1 - b0);
  tbb::parallel_for(b0, b1, [&](std::size_t b) {
    std::string& o = parts[b - b0];
    o.reserve(kBlock * 130);
    const std::size_t end = std::min(tl.rows.size(), (b + 1) * kBlock);
    char line[4096];  // a row is < 200 chars; each number is bounded by writeFixed's 400
    for (std::size_t i = b * kBlock; i < end; ++i) {
      const timing::ScheduleRow r = rawScheduleRow(tl, tl.rows[i]);  // writeFixed rounds as quantize()
      const std::string_view u = utc[static_cast<std::size_t>(tl.rows[i].epoch)];
      char* w = std::copy(u.begin(), u.end(), line);
      *w++ = ',';
      w = std::to_chars(w, line + sizeof line, r.t_s, std::chars_format::fixed).ptr;  // no exponent (/2)
      *w++ = ',';
      w = std::to_chars(w, line + sizeof line, r.prn).ptr;
      *w++ = ',';
      const std::string_view blk = gnss::toString(r.block);
      w = std::copy(blk.begin(), blk.end(), w);
      *w++ = ',';
      *w++ = r.visible ? '1' : '0';
      for (const Column& c : kColumns) {
        *w++ = ',';
        w = writeFixed(w, r.*c.field, c.decimals);
      }
      *w++ = ',';
      const std::string_view sys = gnss::toString(r.system);
      w = std::copy(sys.begin(), sys.end(), w);
      *w++ = '\n';
      o.append(line, static_cast<std::size_t>(w - line));
    }
  });
  return parts;
}

}  // namespace

std::string scheduleCsv(const Timeline& tl) {
  std::string o = std::string(timing::kScheduleHeader) + "\n";
  for (const std::string& p : formatBlocks(tl, utcStrings(tl), 0, scheduleBlocks(tl))) o += p;
  return o;
}

std::vector<IntervalRow> intervalRows(const Timeline& tl) {
  std::vector<IntervalRow> out;
  for (std::size_t k = 0; k < tl.sats.size(); ++k)
    for (const Interval& i : tl.access[k].intervals())
      out.push_back({tl.sats[k].prn, tl.sats[k].block, tl.sats[k].system, i.start_s, i.stop_s, i.duration_s()});
  return out;
}

std::string intervalsCsv(const Timeline& tl) {
  std::string o = "prn,block,start_utc,stop_utc,start_t_s,stop_t_s,duration_s,system\n";
  for (const IntervalRow& r : intervalRows(tl)) {
    put(o, r.prn);
    o += ',';
    o += gnss::toString(r.block);
    o += ',' + utcAt(tl, r.start_t_s) + ',' + utcAt(tl, r.stop_t_s) + ',';
    put(o, r.start_t_s);
    o += ',';
    put(o, r.stop_t_s);
    o += ',';
    put(o, r.duration_s);
    o += ',';
    o += gnss::toString(r.system);
    o += '\n';
  }
  return o;
}

namespace {
constexpr const char* kTimelineHeader = "utc,t_s,visible_count,unblocked_count,empty_cause\n";

// timeline.csv's rows of epochs [i0, i1).
std::string timelineRows(const Timeline& tl, const UtcGridLabels& utc, int i0, int i1) {
  std::string o;
  o.reserve(static_cast<std::size_t>(i1 - i0) * 48);
  for (int i = i0; i < i1; ++i) {
    o += utc[static_cast<std::size_t>(i)];
    o += ',';
    put(o, i * tl.step_s);
    o += ',';
    put(o, static_cast<int>(tl.visible_count[i]));
    o += ',';
    put(o, static_cast<int>(tl.unblocked_count[i]));
    o += ',';
    o += toString(tl.cause[i]);
    o += '\n';
  }
  return o;
}

// The rows in blocks of 65 536 epochs (a 1 s grid of 61 days has 5.3 M), blocks [b0, b1)
// formatted in parallel.
constexpr int kTimelineBlock = 65536;
std::size_t timelineBlockCount(const Timeline& tl) {
  return static_cast<std::size_t>((tl.epochs + kTimelineBlock - 1) / kTimelineBlock);
}
std::vector<std::string> timelineBlocks(const Timeline& tl, const UtcGridLabels& utc, std::size_t b0, std::size_t b1) {
  std::vector<std::string> parts(b1 - b0);
  tbb::parallel_for(b0, b1, [&](std::size_t b) {
    const int i0 = static_cast<int>(b) * kTimelineBlock;
    parts[b - b0] = timelineRows(tl, utc, i0, std::min(tl.epochs, i0 + kTimelineBlock));
  });
  return parts;
}

std::string timelineCsv(const Timeline& tl, const UtcGridLabels& utc) {
  std::string o = kTimelineHeader;
  for (const std::string& p : timelineBlocks(tl, utc, 0, timelineBlockCount(tl))) o += p;
  return o;
}

// Blocks [0, n) into `out`, streamed: a writer thread writes one batch of 8 blocks while the
// next batch is formatted, so that only two batches are held (a 1 s grid's timeline.csv is
// 242 MB, its schedule GBs: first touching them whole cost more than formatting them).
template <class Format>
void streamBlocks(AtomicFileWriter& out, std::size_t n, Format format) {
  constexpr std::size_t kBatch = 8;
  std::vector<std::string> cur = format(0, std::min(kBatch, n)), next;
  for (std::size_t b = kBatch;; b += kBatch) {
    std::exception_ptr failed;
    std::thread writer([&] {
      try {
        for (const std::string& p : cur) out.write(p);
      } catch (...) {
        failed = std::current_exception();
      }
    });
    std::exception_ptr format_failed;  // the writer is joined before anything propagates
    try {
      if (b < n) next = format(b, std::min(b + kBatch, n));
    } catch (...) {
      format_failed = std::current_exception();
    }
    writer.join();
    if (failed) std::rethrow_exception(failed);
    if (format_failed) std::rethrow_exception(format_failed);
    if (b >= n) break;
    cur.swap(next);
  }
}
}  // namespace

std::string timelineCsv(const Timeline& tl) { return timelineCsv(tl, utcStrings(tl)); }

nlohmann::json summaryJson(const Timeline& tl) {
  const Metrics& m = tl.metrics;
  nlohmann::json j;
  j["schedule_format"] = kScheduleFormat;
  j["start_utc"] = tl.start.toIso8601(TimeScale::UTC, 3) + "Z";
  j["step_s"] = tl.step_s;
  j["duration_s"] = tl.duration_s;
  j["epochs"] = tl.epochs;
  std::size_t n_gps = 0;
  for (const gnss::GpsSatellite& g : tl.sats) n_gps += g.system == gnss::GnssSystem::Gps;
  j["gps_satellites"] = n_gps;
  j["gnss_satellites"] = tl.sats.size();
  j["visible_ge1_percent"] = m.visible_ge1_percent;
  j["visible_ge4_percent"] = m.visible_ge4_percent;
  j["max_ecop_s"] = m.max_ecop_s;
  j["ecop_count"] = m.ecop_count;
  j["mean_visible_count"] = m.mean_visible;
  j["max_visible_count"] = m.max_visible;
  j["exact"] = {{"visible_ge1_percent", m.visible_ge1_percent_exact},
                {"visible_ge4_percent", m.visible_ge4_percent_exact},
                {"max_ecop_s", m.max_ecop_exact_s},
                {"mean_ecop_s", m.mean_ecop_exact_s},
                {"ecop_count", m.ecop_count_exact},
                {"ecop_histogram_min", {{"lt_5", m.ecop_histogram[0]}, {"5_15", m.ecop_histogram[1]},
                                        {"15_30", m.ecop_histogram[2]}, {"30_60", m.ecop_histogram[3]},
                                        {"ge_60", m.ecop_histogram[4]}}},
                {"access_intervals", m.access_intervals}};
  j["empty_epochs"] = {{"total", m.empty_epochs}, {"occulted", m.empty_occulted},
                       {"link_limited", m.empty_link_limited}, {"short_track", m.empty_short_track}};
  // Per system, when the run has more than one: the same metrics over its satellites alone.
  if (!tl.by_system.empty()) {
    nlohmann::json bs = nlohmann::json::object();
    for (const SystemMetrics& sm : tl.by_system) {
      const Metrics& q = sm.metrics;
      bs[std::string(gnss::toString(sm.system))] = {
          {"satellites", sm.satellites},
          {"cn0_threshold_dbhz", sm.cn0_threshold_dbhz},
          {"visible_ge1_percent", q.visible_ge1_percent},
          {"visible_ge4_percent", q.visible_ge4_percent},
          {"max_ecop_s", q.max_ecop_s},
          {"ecop_count", q.ecop_count},
          {"mean_visible_count", q.mean_visible},
          {"max_visible_count", q.max_visible},
          {"exact", {{"visible_ge1_percent", q.visible_ge1_percent_exact},
                     {"visible_ge4_percent", q.visible_ge4_percent_exact},
                     {"max_ecop_s", q.max_ecop_exact_s},
                     {"mean_ecop_s", q.mean_ecop_exact_s},
                     {"ecop_count", q.ecop_count_exact},
                     {"access_intervals", q.access_intervals}}}};
    }
    j["by_system"] = bs;
  }
  j["lines_of_sight"] = tl.lines_of_sight;
  j["stage_times_s"] = {{"geometry_and_link", tl.times.geometry_s}, {"events", tl.times.events_s},
                        {"metrics", tl.times.metrics_s}};
  return j;
}

void writeTimelineFiles(const Timeline& tl, const std::filesystem::path& dir, bool with_schedule) {
  const UtcGridLabels utc = utcStrings(tl);  // once for both per-epoch files
  if (with_schedule) {
    AtomicFileWriter out(dir / "schedule.csv");
    out.write(std::string(timing::kScheduleHeader) + "\n");
    streamBlocks(out, scheduleBlocks(tl), [&](std::size_t b0, std::size_t b1) { return formatBlocks(tl, utc, b0, b1); });
    out.commit();
  }
  writeFileAtomically(dir / "intervals.csv", intervalsCsv(tl));
  AtomicFileWriter timeline(dir / "timeline.csv");
  timeline.write(kTimelineHeader);
  streamBlocks(timeline, timelineBlockCount(tl), [&](std::size_t b0, std::size_t b1) { return timelineBlocks(tl, utc, b0, b1); });
  timeline.commit();
}

}  // namespace lnss::visibility
