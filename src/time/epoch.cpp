#include "lnss/time/epoch.hpp"

#include <erfa.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "lnss/core/error.hpp"
#include "civil_days.hpp"
#include "lnss/core/text.hpp"
#include "lnss/core/units.hpp"

namespace lnss {
namespace {

using time_detail::civilFromDays;
using time_detail::daysFromCivil;

constexpr double kTtMinusTai_s = 32.184;  // IAU 1991 / IERS Conventions, exact
constexpr double kTaiMinusGpst_s = 19.0;  // IS-GPS-200 §3.3.4, exact
constexpr std::int64_t kSecondsPerDay = 86400;
constexpr std::int64_t kDaysUnixToJ2000 = 10957;    // 1970-01-01 -> 2000-01-01
constexpr std::int64_t kJ2000NoonOffset_s = 43200;  // J2000.0 is at 12:00

bool isLeapYear(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }
int daysInMonth(int y, int m) {
  static constexpr std::array<int, 12> kDays{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return (m == 2 && isLeapYear(y)) ? 29 : kDays[static_cast<std::size_t>(m - 1)];
}

// Label seconds since J2000 (noon) of the start of civil day `days` (since 1970).
std::int64_t dayStartLabel(std::int64_t days) {
  return (days - kDaysUnixToJ2000) * kSecondsPerDay - kJ2000NoonOffset_s;
}

// TAI - UTC [s] at UTC civil day `days`, fraction of day fd (ERFA eraDat, which knows the
// leap-second table and the pre-1972 drift formulas).
double deltaAt(std::int64_t days, double fd) {
  int y = 0, m = 0, d = 0;
  civilFromDays(days, y, m, d);
  double dat = 0.0;
  const int status = eraDat(y, m, d, std::clamp(fd, 0.0, 1.0), &dat);
  // eraDat answers "dubious" (1) both before 1960, where UTC is undefined, and after its
  // table's horizon, where the last leap second still holds: only the first is an error.
  if (status < 0 || y < 1960) {
    throw InputError("", 0, "epoch", "a UTC date from 1960-01-01 on",
                     "got year " + std::to_string(y));
  }
  return dat;  // status 1 ("dubious year", after ERFA's table horizon) is accepted.
}

[[noreturn]] void parseFail(std::string_view text, const std::string& field,
                            const std::string& expected) {
  throw InputError("", 0, field, expected, "in epoch '" + std::string(text) + "'");
}

}  // namespace

std::string_view toString(TimeScale scale) {
  switch (scale) {
    case TimeScale::TAI: return "TAI";
    case TimeScale::TT: return "TT";
    case TimeScale::GPST: return "GPST";
    case TimeScale::UTC: return "UTC";
    case TimeScale::TDB: return "TDB";
  }
  return "?";
}

TimeScale timeScaleFromString(std::string_view name) {
  if (name == "TAI") return TimeScale::TAI;
  if (name == "TT") return TimeScale::TT;
  if (name == "GPST" || name == "GPS") return TimeScale::GPST;
  if (name == "UTC" || name == "Z") return TimeScale::UTC;
  if (name == "TDB") return TimeScale::TDB;
  throw InputError("", 0, "time scale", "one of TAI, TT, GPST, UTC, TDB",
                   "got '" + std::string(name) + "'");
}

Epoch Epoch::fromTai(std::int64_t whole_s, double fraction_s) {
  const Duration d = Duration::fromParts(whole_s, fraction_s);
  return Epoch(d.wholeSeconds(), d.fractionSeconds());
}

double Epoch::offsetFromTai_s(TimeScale scale) const {
  switch (scale) {
    case TimeScale::TAI: return 0.0;
    case TimeScale::TT: return kTtMinusTai_s;
    case TimeScale::GPST: return -kTaiMinusGpst_s;
    case TimeScale::UTC: return -taiMinusUtc_s();
    case TimeScale::TDB: {
      // TDB - TT at the geocentre (eraDtdb with zero topocentric terms), argument TT ~ TDB.
      const Jd2 tt = toJd2(TimeScale::TT);
      return kTtMinusTai_s + eraDtdb(tt.jd1, tt.jd2, 0.0, 0.0, 0.0, 0.0);
    }
  }
  return 0.0;
}

Epoch Epoch::fromSecondsSinceJ2000(std::int64_t whole_s, double fraction_s, TimeScale scale) {
  if (scale == TimeScale::UTC) {
    throw Error("Epoch::fromSecondsSinceJ2000: UTC has leap seconds; use fromCalendar");
  }
  Epoch e = fromTai(whole_s, fraction_s);  // the label, read as TAI for a first guess
  // TDB's offset depends on the instant: fixed-point iteration converges in two steps
  // (d(TDB-TT)/dt ~ 1e-10).
  for (int it = 0; it < 3; ++it) {
    const double off = e.offsetFromTai_s(scale);
    e = fromTai(whole_s, fraction_s - off);
    if (scale != TimeScale::TDB) break;
  }
  return e;
}

Epoch Epoch::fromCalendar(const CalendarDate& c, TimeScale scale) {
  if (c.month < 1 || c.month > 12) {
    throw InputError("", 0, "month", "1..12", "got " + std::to_string(c.month));
  }
  if (c.day < 1 || c.day > daysInMonth(c.year, c.month)) {
    throw InputError("", 0, "day",
                     "1.." + std::to_string(daysInMonth(c.year, c.month)) + " for " +
                         std::to_string(c.year) + "-" + std::to_string(c.month),
                     "got " + std::to_string(c.day));
  }
  if (c.hour < 0 || c.hour > 23) {
    throw InputError("", 0, "hour", "0..23", "got " + std::to_string(c.hour));
  }
  if (c.minute < 0 || c.minute > 59) {
    throw InputError("", 0, "minute", "0..59", "got " + std::to_string(c.minute));
  }
  const std::int64_t days = daysFromCivil(c.year, c.month, c.day);
  double max_second = 60.0;
  if (scale == TimeScale::UTC && c.hour == 23 && c.minute == 59) {
    // A leap second makes this minute longer by (dAT(next day) - dAT(today)).
    max_second += std::max(0.0, std::round(deltaAt(days + 1, 0.0) - deltaAt(days, 1.0)));
  }
  if (!(c.second >= 0.0 && c.second < max_second)) {
    throw InputError("", 0, "second",
                     max_second > 60.0 ? "0 <= second < 61 (leap second)" : "0 <= second < 60",
                     "got " + std::to_string(c.second));
  }
  const double whole_sec = std::floor(c.second);
  const std::int64_t label_whole = dayStartLabel(days) + c.hour * 3600 + c.minute * 60 +
                                   static_cast<std::int64_t>(whole_sec);
  const double label_frac = c.second - whole_sec;
  if (scale != TimeScale::UTC) return fromSecondsSinceJ2000(label_whole, label_frac, scale);

  const double fd = (c.hour * 3600.0 + c.minute * 60.0 + c.second) / units::kDay;
  const double dat = deltaAt(days, fd);
  const double dat_whole = std::floor(dat);
  return fromTai(label_whole + static_cast<std::int64_t>(dat_whole),
                 label_frac + (dat - dat_whole));
}

double Epoch::taiMinusUtc_s() const {
  // Find the UTC day D with taiStart(D) <= t < taiStart(D+1), where taiStart(D) is the TAI
  // instant of D 00:00:00 UTC; a leap second lengthens D to 86401 s.
  const double guess_dat = 37.0;
  const auto label_guess = static_cast<double>(tai_whole_s_) - guess_dat;
  std::int64_t day = static_cast<std::int64_t>(
      std::floor((label_guess + kJ2000NoonOffset_s) / kSecondsPerDay)) + kDaysUnixToJ2000;
  auto tai_start = [](std::int64_t d) {
    return static_cast<double>(dayStartLabel(d)) + deltaAt(d, 0.0);
  };
  const double t = static_cast<double>(tai_whole_s_) + tai_fraction_s_;
  for (int it = 0; it < 4; ++it) {
    if (t < tai_start(day)) {
      --day;
    } else if (t >= tai_start(day + 1)) {
      ++day;
    } else {
      break;
    }
  }
  // Pre-1972 UTC drifts within the day: iterate on the fraction of day.
  double dat = deltaAt(day, 0.0);
  for (int it = 0; it < 2; ++it) {
    const double sod = t - dat - static_cast<double>(dayStartLabel(day));
    dat = deltaAt(day, sod / units::kDay);
  }
  return dat;
}

Epoch Epoch::fromJd2(double jd1, double jd2, TimeScale scale) {
  if (scale == TimeScale::UTC) {
    int y = 0, m = 0, d = 0, ihmsf[4] = {0, 0, 0, 0};
    // 9 decimals of seconds: ERFA's D2dtf resolves the leap-second-day convention for us.
    if (eraD2dtf("UTC", 9, jd1, jd2, &y, &m, &d, ihmsf) < 0) {
      throw InputError("", 0, "julian date", "a date ERFA can convert", "");
    }
    return fromCalendar({y, m, d, ihmsf[0], ihmsf[1], ihmsf[2] + ihmsf[3] * 1e-9}, scale);
  }
  // Split into whole days from J2000 and a day fraction, keeping the precision of each part.
  const double a = jd1 - 2451545.0;
  const double b = jd2;
  const double da = std::floor(a), db = std::floor(b);
  const double whole_days = da + db;
  const double frac_days = (a - da) + (b - db);
  const double frac_s = frac_days * units::kDay;
  const double frac_whole = std::floor(frac_s);
  return fromSecondsSinceJ2000(
      static_cast<std::int64_t>(whole_days) * kSecondsPerDay + static_cast<std::int64_t>(frac_whole),
      frac_s - frac_whole, scale);
}

Epoch Epoch::fromGpsWeekSeconds(int week, double seconds_of_week) {
  // GPS week 0 began 1980-01-06T00:00:00 GPST (IS-GPS-200 §6.2.4).
  const std::int64_t gps0 = dayStartLabel(daysFromCivil(1980, 1, 6));
  const double whole = std::floor(seconds_of_week);
  return fromSecondsSinceJ2000(gps0 + static_cast<std::int64_t>(week) * 7 * kSecondsPerDay +
                                   static_cast<std::int64_t>(whole),
                               seconds_of_week - whole, TimeScale::GPST);
}

void Epoch::toGpsWeekSeconds(int& week, double& seconds_of_week) const {
  const std::int64_t gps0 = dayStartLabel(daysFromCivil(1980, 1, 6));
  const std::int64_t s = tai_whole_s_ - static_cast<std::int64_t>(kTaiMinusGpst_s) - gps0;
  const std::int64_t w = (s >= 0 ? s : s - 604799) / 604800;
  week = static_cast<int>(w);
  seconds_of_week = static_cast<double>(s - w * 604800) + tai_fraction_s_;
}

CalendarDate Epoch::toCalendar(TimeScale scale) const {
  std::int64_t whole = 0;
  double frac = 0.0;
  std::int64_t leap_extra = 0;
  if (scale == TimeScale::UTC) {
    const double dat = taiMinusUtc_s();
    const double dat_whole = std::floor(dat);
    const Duration label = Duration::fromParts(tai_whole_s_ - static_cast<std::int64_t>(dat_whole),
                                               tai_fraction_s_ - (dat - dat_whole));
    whole = label.wholeSeconds();
    frac = label.fractionSeconds();
    // Inside a leap second the label runs into the next day: keep it on 23:59:60.
    const std::int64_t day =
        (whole + kJ2000NoonOffset_s >= 0 ? (whole + kJ2000NoonOffset_s) / kSecondsPerDay
                                          : (whole + kJ2000NoonOffset_s - 86399) / kSecondsPerDay) +
        kDaysUnixToJ2000;
    if (whole == dayStartLabel(day) && deltaAt(day, 0.0) > dat + 0.5) {
      whole -= 1;
      leap_extra = 1;
    }
  } else {
    const double off = offsetFromTai_s(scale);
    const double off_whole = std::floor(off);
    const Duration label = Duration::fromParts(tai_whole_s_ + static_cast<std::int64_t>(off_whole),
                                               tai_fraction_s_ + (off - off_whole));
    whole = label.wholeSeconds();
    frac = label.fractionSeconds();
  }
  const std::int64_t shifted = whole + kJ2000NoonOffset_s;
  const std::int64_t days_j2000 =
      shifted >= 0 ? shifted / kSecondsPerDay : (shifted - (kSecondsPerDay - 1)) / kSecondsPerDay;
  const std::int64_t sod = shifted - days_j2000 * kSecondsPerDay;
  CalendarDate c{};
  civilFromDays(days_j2000 + kDaysUnixToJ2000, c.year, c.month, c.day);
  c.hour = static_cast<int>(sod / 3600);
  c.minute = static_cast<int>((sod % 3600) / 60);
  c.second = static_cast<double>(sod % 60 + leap_extra) + frac;
  return c;
}

Jd2 Epoch::toJd2(TimeScale scale) const {
  if (scale == TimeScale::UTC) {
    const CalendarDate c = toCalendar(scale);
    double d1 = 0.0, d2 = 0.0;
    eraDtf2d("UTC", c.year, c.month, c.day, c.hour, c.minute, c.second, &d1, &d2);
    return {d1, d2};
  }
  const double off = offsetFromTai_s(scale);
  const double off_whole = std::floor(off);
  const Duration label = Duration::fromParts(tai_whole_s_ + static_cast<std::int64_t>(off_whole),
                                             tai_fraction_s_ + (off - off_whole));
  const std::int64_t w = label.wholeSeconds();
  const std::int64_t days = w >= 0 ? w / kSecondsPerDay : (w - (kSecondsPerDay - 1)) / kSecondsPerDay;
  const double rem_s = static_cast<double>(w - days * kSecondsPerDay) + label.fractionSeconds();
  return {2451545.0 + static_cast<double>(days), rem_s / units::kDay};
}

double Epoch::secondsSinceJ2000(TimeScale scale) const {
  if (scale == TimeScale::UTC) {
    const Jd2 jd = toJd2(scale);
    return ((jd.jd1 - 2451545.0) + jd.jd2) * units::kDay;
  }
  const double off = offsetFromTai_s(scale);
  return static_cast<double>(tai_whole_s_) + (tai_fraction_s_ + off);
}

double Epoch::julianCenturiesTT() const {
  const Jd2 jd = toJd2(TimeScale::TT);
  return ((jd.jd1 - 2451545.0) + jd.jd2) / 36525.0;
}

std::string Epoch::toIso8601(TimeScale scale, int decimals) const {
  decimals = std::clamp(decimals, 0, 12);
  CalendarDate c = toCalendar(scale);
  // Round the seconds to the requested digits, carrying into minutes/hours/days if needed.
  const double scale10 = std::pow(10.0, decimals);
  double sec = std::round(c.second * scale10) / scale10;
  const double minute_len = (scale == TimeScale::UTC && c.second >= 60.0) ? 61.0 : 60.0;
  if (sec >= minute_len && minute_len == 60.0) {
    const Epoch rounded = *this + Duration::seconds(sec - c.second);
    c = rounded.toCalendar(scale);
    sec = std::round(c.second * scale10) / scale10;
  }
  char buf[64];
  if (decimals > 0) {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%0*.*f", c.year, c.month, c.day,
                  c.hour, c.minute, decimals + 3, decimals, sec);
  } else {
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d", c.year, c.month, c.day,
                  c.hour, c.minute, static_cast<int>(sec));
  }
  return buf;
}

Epoch Epoch::operator+(const Duration& d) const {
  return fromTai(tai_whole_s_ + d.wholeSeconds(), tai_fraction_s_ + d.fractionSeconds());
}

Duration Epoch::operator-(const Epoch& o) const {
  return Duration::fromParts(tai_whole_s_ - o.tai_whole_s_, tai_fraction_s_ - o.tai_fraction_s_);
}

// ---- ISO 8601 parsing -----------------------------------------------------------------

namespace {

// Reads exactly `n` digits at `pos`, naming `field` on failure.
int readDigits(std::string_view text, std::size_t& pos, std::size_t n, const char* field,
               const char* expected) {
  if (pos + n > text.size()) parseFail(text, field, expected);
  int v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = text[pos + i];
    if (ch < '0' || ch > '9') parseFail(text, field, expected);
    v = v * 10 + (ch - '0');
  }
  pos += n;
  return v;
}

void expectChar(std::string_view text, std::size_t& pos, char ch, const char* field,
                const char* expected) {
  if (pos >= text.size() || text[pos] != ch) parseFail(text, field, expected);
  ++pos;
}

}  // namespace

Epoch Epoch::parse(std::string_view text, TimeScale default_scale) {
  text = lnss::text::trim(text);  // surrounding white space
  if (text.empty()) parseFail(text, "epoch", "an ISO 8601 date such as 2025-11-09T00:00:00");

  TimeScale scale = default_scale;
  // An optional trailing scale name after a space, or 'Z'.
  if (const auto sp = text.rfind(' '); sp != std::string_view::npos) {
    const std::string_view tail = text.substr(sp + 1);
    if (!tail.empty() && std::isalpha(static_cast<unsigned char>(tail.front()))) {
      try {
        scale = timeScaleFromString(tail);
      } catch (const InputError&) {
        parseFail(text, "time scale", "one of TAI, TT, GPST, UTC, TDB after the time");
      }
      text = text.substr(0, sp);
    }
  }
  if (!text.empty() && text.back() == 'Z') {
    scale = TimeScale::UTC;
    text.remove_suffix(1);
  }

  std::size_t pos = 0;
  CalendarDate c{0, 1, 1, 0, 0, 0.0};
  c.year = readDigits(text, pos, 4, "year", "a 4-digit year (YYYY-MM-DD)");
  expectChar(text, pos, '-', "date", "'-' after the year (YYYY-MM-DD or YYYY-DDD)");
  // YYYY-MM-DD or YYYY-DDD (day of year): count the digits that follow.
  std::size_t ndig = 0;
  while (pos + ndig < text.size() && std::isdigit(static_cast<unsigned char>(text[pos + ndig]))) ++ndig;
  if (ndig == 3) {
    const int doy = readDigits(text, pos, 3, "day of year", "3 digits (YYYY-DDD)");
    const int ndays = isLeapYear(c.year) ? 366 : 365;
    if (doy < 1 || doy > ndays) {
      parseFail(text, "day of year", "1.." + std::to_string(ndays) + " for " + std::to_string(c.year));
    }
    int y = 0;
    civilFromDays(daysFromCivil(c.year, 1, 1) + doy - 1, y, c.month, c.day);
  } else {
    c.month = readDigits(text, pos, 2, "month", "a 2-digit month 01..12 (YYYY-MM-DD)");
    if (c.month < 1 || c.month > 12) parseFail(text, "month", "01..12");
    expectChar(text, pos, '-', "date", "'-' after the month (YYYY-MM-DD)");
    c.day = readDigits(text, pos, 2, "day", "a 2-digit day (YYYY-MM-DD)");
    if (c.day < 1 || c.day > daysInMonth(c.year, c.month)) {
      parseFail(text, "day",
                "01.." + std::to_string(daysInMonth(c.year, c.month)) + " for " +
                    std::to_string(c.year) + "-" + std::to_string(c.month));
    }
  }
  if (pos < text.size()) {
    if (text[pos] != 'T' && text[pos] != ' ') parseFail(text, "time", "'T' between date and time");
    ++pos;
    c.hour = readDigits(text, pos, 2, "hour", "a 2-digit hour 00..23 (Thh:mm:ss)");
    if (c.hour > 23) parseFail(text, "hour", "00..23");
    expectChar(text, pos, ':', "time", "':' after the hour (hh:mm:ss)");
    c.minute = readDigits(text, pos, 2, "minute", "a 2-digit minute 00..59");
    if (c.minute > 59) parseFail(text, "minute", "00..59");
    if (pos < text.size()) {
      expectChar(text, pos, ':', "time", "':' after the minute (hh:mm:ss)");
      const int whole = readDigits(text, pos, 2, "second", "a 2-digit second 00..60");
      double frac = 0.0;
      if (pos < text.size()) {
        expectChar(text, pos, '.', "second", "a decimal point or the end after the seconds");
        const std::size_t start = pos;
        double place = 0.1;
        while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
          frac += (text[pos] - '0') * place;
          place *= 0.1;
          ++pos;
        }
        if (pos == start) parseFail(text, "second", "digits after the decimal point");
        if (pos != text.size()) parseFail(text, "epoch", "nothing after the seconds but a time scale");
      }
      c.second = whole + frac;
    }
  }
  try {
    return fromCalendar(c, scale);
  } catch (const InputError& e) {
    parseFail(text, e.field(), e.expected());
  }
}

// ---- TimeGrid ----------------------------------------------------------------------------

TimeGrid TimeGrid::inclusive(const Epoch& start, const Epoch& stop, const Duration& step) {
  if (step <= Duration()) throw Error("TimeGrid: step must be positive");
  return {start, step, (stop - start) / step + 1};
}

TimeGrid TimeGrid::exclusive(const Epoch& start, const Epoch& stop, const Duration& step) {
  if (step <= Duration()) throw Error("TimeGrid: step must be positive");
  const std::int64_t n = (stop - start) / step;
  return {start, step, (start + step * n == stop) ? n : n + 1};
}

}  // namespace lnss
