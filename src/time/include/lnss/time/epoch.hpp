// lnss/time/epoch.hpp — one instant of time, independent of any time scale.
//
// Concept (after Orekit's AbsoluteDate and hifitime's Epoch): an Epoch is an immutable value,
// whole seconds since J2000.0 *TAI* (2000-01-01T12:00:00 TAI) plus a double fraction in [0, 1).
// That keeps ~1e-16 s resolution over any span, and makes TT (TAI + 32.184 s) and GPST
// (TAI - 19 s) exact offsets. UTC (leap seconds), TDB (periodic TDB-TT) go through ERFA
// (eraDat, eraDtdb). Time scales appear only at the edges:
//
//   Epoch t0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
//   Epoch t1 = t0 + Duration::days(1.0);
//   Jd2 jd = t1.toJd2(TimeScale::TDB);        // {jd1, jd2} for ERFA / ephemerides
//   std::string s = t1.toIso8601(TimeScale::UTC, 3);   // "2025-11-10T00:00:00.000"
//
// UT1 is not a scale of the Epoch: it needs Earth orientation data, which the frames module
// owns (UT1 = UTC + dUT1 from its EOP settings).
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>

#include "lnss/time/duration.hpp"

namespace lnss {

enum class TimeScale { TAI, TT, GPST, UTC, TDB };

//! "TAI", "TT", "GPST", "UTC", "TDB".
std::string_view toString(TimeScale scale);
//! Parses a scale name (case-sensitive, also "GPS" for GPST); throws InputError otherwise.
TimeScale timeScaleFromString(std::string_view name);

//! A two-part Julian Date (jd1 + jd2), the ERFA convention; jd1 holds the whole days.
struct Jd2 {
  double jd1;
  double jd2;
};

//! A calendar date and time of day, in some scale (second may reach 60.x at a UTC leap second).
struct CalendarDate {
  int year;
  int month;   //!< 1..12
  int day;     //!< 1..31
  int hour;    //!< 0..23
  int minute;  //!< 0..59
  double second;  //!< [s], 0 <= second < 60 (61 during a UTC leap second)
};

class Epoch {
 public:
  //! J2000.0 TAI (2000-01-01T12:00:00 TAI).
  constexpr Epoch() = default;

  //! From a calendar date in `scale`; throws InputError naming the bad field.
  static Epoch fromCalendar(const CalendarDate& date, TimeScale scale);
  //! From a two-part Julian Date in `scale` (jd1 + jd2, any split).
  static Epoch fromJd2(double jd1, double jd2, TimeScale scale);
  //! Seconds since J2000.0 (2000-01-01T12:00:00) counted in `scale` (UTC not allowed).
  static Epoch fromSecondsSinceJ2000(std::int64_t whole_s, double fraction_s, TimeScale scale);
  //! GPS week (full, not modulo 1024) and seconds of week, GPST.
  static Epoch fromGpsWeekSeconds(int week, double seconds_of_week);
  /*! ISO 8601: "YYYY-MM-DD[Thh:mm[:ss[.fff…]]][Z]" or day-of-year "YYYY-DDD[Thh:mm:ss…]", with
   *  'T' or one space between date and time, and an optional trailing scale name
   *  (" UTC", " TDB", ...; "Z" means UTC). Without one the epoch is in `default_scale`.
   *  Throws InputError naming the field (year, month, day, hour, ...) and what was expected. */
  static Epoch parse(std::string_view text, TimeScale default_scale);

  CalendarDate toCalendar(TimeScale scale) const;
  Jd2 toJd2(TimeScale scale) const;
  //! ISO 8601 "YYYY-MM-DDThh:mm:ss[.f]" with `decimals` digits of seconds (no scale suffix).
  std::string toIso8601(TimeScale scale, int decimals = 3) const;
  //! Seconds since J2000.0 counted in `scale` as one double (for analytic models, ~1e-7 s).
  double secondsSinceJ2000(TimeScale scale) const;
  //! Julian centuries of TT since J2000.0 (for IAU rotation and precession models).
  double julianCenturiesTT() const;
  //! Full GPS week and seconds of week (GPST).
  void toGpsWeekSeconds(int& week, double& seconds_of_week) const;
  //! TAI - UTC at this instant [s] (leap seconds; fractional before 1972), from eraDat.
  double taiMinusUtc_s() const;

  Epoch operator+(const Duration& d) const;
  Epoch operator-(const Duration& d) const { return *this + (-d); }
  Duration operator-(const Epoch& o) const;

  auto operator<=>(const Epoch&) const = default;
  bool operator==(const Epoch&) const = default;

 private:
  constexpr Epoch(std::int64_t w, double f) : tai_whole_s_(w), tai_fraction_s_(f) {}
  static Epoch fromTai(std::int64_t whole_s, double fraction_s);
  //! (this scale) - TAI at this instant [s].
  double offsetFromTai_s(TimeScale scale) const;

  std::int64_t tai_whole_s_ = 0;  //!< [s] since J2000.0 TAI
  double tai_fraction_s_ = 0.0;   //!< [s], in [0, 1)
};

//! A regular grid of epochs [start, start + n*step]; `inclusive` says whether stop is included.
struct TimeGrid {
  Epoch start;
  Duration step;
  std::int64_t count;  //!< number of epochs
  Epoch at(std::int64_t i) const { return start + step * i; }
  static TimeGrid inclusive(const Epoch& start, const Epoch& stop, const Duration& step);
  static TimeGrid exclusive(const Epoch& start, const Epoch& stop, const Duration& step);
};

}  // namespace lnss
