#include "lnss/visibility/records.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <string_view>

namespace lnss::visibility {
namespace {

template <std::size_t N>
void copyText(char (&dst)[N], std::string_view s) {
  std::memset(dst, 0, N);
  std::memcpy(dst, s.data(), std::min(N, s.size()));
}

}  // namespace

void fillScheduleRecords(const Timeline& tl, ScheduleRecord* out) {
  tbb::parallel_for(std::size_t{0}, tl.rows.size(), [&](std::size_t i) {
    const Timeline::Row& r = tl.rows[i];
    const timing::ScheduleRow s = scheduleRow(tl, r);
    ScheduleRecord& d = out[i];
    d.t_s = s.t_s;
    d.epoch = r.epoch;
    d.prn = static_cast<std::int16_t>(s.prn);
    copyText(d.block, gnss::toString(s.block));
    copyText(d.system, gnss::toString(s.system));
    d.visible = s.visible;
    d.cn0_dbhz = s.cn0_dbhz;
    d.range_m = s.range_m;
    d.range_rate_mps = s.range_rate_mps;
    d.off_boresight_deg = s.off_boresight_deg;
    d.tx_azimuth_deg = s.tx_azimuth_deg;
    d.rx_off_boresight_deg = s.rx_off_boresight_deg;
    d.tx_gain_dbi = s.tx_gain_dbi;
    d.rx_gain_dbi = s.rx_gain_dbi;
  });
}

std::vector<IntervalRecord> intervalRecords(const Timeline& tl) {
  std::vector<IntervalRecord> v;
  for (const IntervalRow& i : intervalRows(tl)) {
    IntervalRecord& r = v.emplace_back();
    r.prn = static_cast<std::int16_t>(i.prn);
    copyText(r.block, gnss::toString(i.block));
    copyText(r.system, gnss::toString(i.system));
    r.start_t_s = i.start_t_s;
    r.stop_t_s = i.stop_t_s;
    r.duration_s = i.duration_s;
  }
  return v;
}

std::vector<EpochRecord> epochRecords(const Timeline& tl) {
  std::vector<EpochRecord> v(static_cast<std::size_t>(tl.epochs));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].t_s = static_cast<double>(i) * tl.step_s;
    v[i].visible_count = tl.visible_count[i];
    v[i].unblocked_count = tl.unblocked_count[i];
    copyText(v[i].empty_cause, toString(tl.cause[i]));
  }
  return v;
}

}  // namespace lnss::visibility
