// The timeline as one HDF5 file (columnar, for numpy/h5py, pandas, MATLAB h5read): the same
// columns as schedule.csv, intervals.csv and timeline.csv, each a compound dataset, chunked;
// optionally byte-shuffled and deflated (level 1: 61-day ELFO 142 -> 73 MB, 0.5 -> 2.7 s to
// write; the CSV is 176 MB). The values are the CSV's quantized values (scheduleRow), so a reader gets exactly the
// numbers schedule.csv holds. Written to a temporary name and renamed (HDF5 writes in place).
#include <hdf5.h>

#include <utility>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/visibility/records.hpp"

namespace lnss::visibility {
namespace {

//! An HDF5 handle closed on scope exit.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id; }
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw InputError(file.string(), 0, "--out", "an HDF5 file that can be written", what);
}

hid_t stringType(std::size_t n) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, n);
  H5Tset_strpad(t, H5T_STR_NULLPAD);
  return t;
}

template <class Record>
void writeTable(hid_t file, const char* name, hid_t type, const std::vector<Record>& rows, const std::filesystem::path& path,
                bool compress) {
  const hsize_t n = rows.size();
  const hsize_t chunk = std::max<hsize_t>(1, std::min<hsize_t>(n, 65536));
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (n > 0) {
    H5Pset_chunk(plist, 1, &chunk);
    if (compress) {
      H5Pset_shuffle(plist);
      H5Pset_deflate(plist, 1);
    }
  }
  Handle set(H5Dcreate2(file, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT), H5Dclose);
  if (set < 0) fail(path, std::string("cannot create dataset ") + name);
  if (n > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) < 0) fail(path, std::string("cannot write ") + name);
}

void attribute(hid_t obj, const char* name, const std::string& value) {
  Handle t(stringType(std::max<std::size_t>(1, value.size())), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj, name, t, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5Awrite(a, t, value.data());
}

void attribute(hid_t obj, const char* name, double value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
}

}  // namespace

void writeTimelineHdf5(const Timeline& tl, const std::filesystem::path& file, bool with_schedule, bool compress) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors come back as codes, reported below
  const std::filesystem::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
  {
    Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (f < 0) fail(file, "cannot create " + tmp.string());
    attribute(f, "format", std::string(kHdf5Format));
    attribute(f, "schedule_format", std::string(kScheduleFormat));
    attribute(f, "start_utc", tl.start.toIso8601(TimeScale::UTC, 3) + "Z");
    attribute(f, "step_s", tl.step_s);
    Handle s8(stringType(8), H5Tclose), s12(stringType(12), H5Tclose);
    if (with_schedule) {
      Handle t(H5Tcreate(H5T_COMPOUND, sizeof(ScheduleRecord)), H5Tclose);
      H5Tinsert(t, "t_s", HOFFSET(ScheduleRecord, t_s), H5T_NATIVE_DOUBLE);
      H5Tinsert(t, "epoch", HOFFSET(ScheduleRecord, epoch), H5T_NATIVE_INT32);
      H5Tinsert(t, "prn", HOFFSET(ScheduleRecord, prn), H5T_NATIVE_INT16);
      H5Tinsert(t, "block", HOFFSET(ScheduleRecord, block), s8);
      H5Tinsert(t, "system", HOFFSET(ScheduleRecord, system), s8);
      H5Tinsert(t, "visible", HOFFSET(ScheduleRecord, visible), H5T_NATIVE_UINT8);
      for (const auto& [name, offset] :
           {std::pair{"cn0_dbhz", HOFFSET(ScheduleRecord, cn0_dbhz)}, std::pair{"range_m", HOFFSET(ScheduleRecord, range_m)},
            std::pair{"range_rate_mps", HOFFSET(ScheduleRecord, range_rate_mps)},
            std::pair{"off_boresight_deg", HOFFSET(ScheduleRecord, off_boresight_deg)},
            std::pair{"tx_azimuth_deg", HOFFSET(ScheduleRecord, tx_azimuth_deg)},
            std::pair{"rx_off_boresight_deg", HOFFSET(ScheduleRecord, rx_off_boresight_deg)},
            std::pair{"tx_gain_dbi", HOFFSET(ScheduleRecord, tx_gain_dbi)}, std::pair{"rx_gain_dbi", HOFFSET(ScheduleRecord, rx_gain_dbi)}})
        H5Tinsert(t, name, offset, H5T_NATIVE_DOUBLE);
      std::vector<ScheduleRecord> rows(tl.rows.size());
      fillScheduleRecords(tl, rows.data());
      writeTable(f, "schedule", t, rows, file, compress);
    }
    {
      Handle t(H5Tcreate(H5T_COMPOUND, sizeof(IntervalRecord)), H5Tclose);
      H5Tinsert(t, "prn", HOFFSET(IntervalRecord, prn), H5T_NATIVE_INT16);
      H5Tinsert(t, "block", HOFFSET(IntervalRecord, block), s8);
      H5Tinsert(t, "system", HOFFSET(IntervalRecord, system), s8);
      H5Tinsert(t, "start_t_s", HOFFSET(IntervalRecord, start_t_s), H5T_NATIVE_DOUBLE);
      H5Tinsert(t, "stop_t_s", HOFFSET(IntervalRecord, stop_t_s), H5T_NATIVE_DOUBLE);
      H5Tinsert(t, "duration_s", HOFFSET(IntervalRecord, duration_s), H5T_NATIVE_DOUBLE);
      writeTable(f, "intervals", t, intervalRecords(tl), file, compress);
    }
    {
      Handle t(H5Tcreate(H5T_COMPOUND, sizeof(EpochRecord)), H5Tclose);
      H5Tinsert(t, "t_s", HOFFSET(EpochRecord, t_s), H5T_NATIVE_DOUBLE);
      H5Tinsert(t, "visible_count", HOFFSET(EpochRecord, visible_count), H5T_NATIVE_UINT8);
      H5Tinsert(t, "unblocked_count", HOFFSET(EpochRecord, unblocked_count), H5T_NATIVE_UINT8);
      H5Tinsert(t, "empty_cause", HOFFSET(EpochRecord, empty_cause), s12);
      writeTable(f, "timeline", t, epochRecords(tl), file, compress);
    }
    if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) fail(file, "cannot flush " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    fail(file, "cannot rename the temporary file");
  }
}

}  // namespace lnss::visibility
