// lnss/visibility/records.hpp — the timeline's tables as fixed-layout records: one row of the
// schedule, of the access intervals and of the per-epoch timeline, with fixed-width NUL-padded
// strings, for the columnar forms (the HDF5 file, visibility/hdf5_output.cpp, and the Python
// package's numpy structured arrays). The values are the CSVs' (scheduleRow's quantized values),
// so every columnar reader sees exactly the numbers the text files hold.
//
//   std::vector<ScheduleRecord> rows(tl.rows.size());
//   fillScheduleRecords(tl, rows.data());   // in parallel (TBB)
#pragma once

#include <cstdint>
#include <vector>

#include "lnss/visibility/visibility.hpp"

namespace lnss::visibility {

struct ScheduleRecord {
  double t_s;          //!< [s] since the run's start
  std::int32_t epoch;  //!< grid index
  std::int16_t prn;
  char block[8];   //!< "IIR-M" ...: 8 bytes, NUL-padded
  char system[8];  //!< "GPS", "Galileo"
  bool visible;
  double cn0_dbhz, range_m, range_rate_mps, off_boresight_deg, tx_azimuth_deg, rx_off_boresight_deg, tx_gain_dbi,
      rx_gain_dbi;
};
struct IntervalRecord {
  std::int16_t prn;
  char block[8];
  char system[8];
  double start_t_s, stop_t_s, duration_s;
};
struct EpochRecord {
  double t_s;
  std::uint8_t visible_count, unblocked_count;
  char empty_cause[12];  //!< toString(EmptyCause), the longest ("link_limited") exactly 12
};

//! Fills out[0 .. tl.rows.size()) with the schedule's rows, in parallel (TBB).
void fillScheduleRecords(const Timeline& tl, ScheduleRecord* out);
std::vector<IntervalRecord> intervalRecords(const Timeline& tl);
std::vector<EpochRecord> epochRecords(const Timeline& tl);

}  // namespace lnss::visibility
