#include "lnss/time/utc_labels.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "lnss/core/error.hpp"

namespace lnss {
namespace {

constexpr std::int64_t kDay_ms = 86'400'000;

// Days since 1970-01-01 of a proleptic Gregorian date, and back (H. Hinnant, "chrono-compatible
// low-level date algorithms", days_from_civil / civil_from_days).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civilFromDays(std::int64_t z, int& y, int& m, int& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2));
}

void digits(char* p, int v, int n) {
  for (int k = n - 1; k >= 0; --k, v /= 10) p[k] = static_cast<char>('0' + v % 10);
}

void label(char* p, std::int64_t day, std::int64_t ms_of_day) {
  int y, mo, d;
  civilFromDays(day, y, mo, d);
  const int ms = static_cast<int>(ms_of_day % 1000), s = static_cast<int>(ms_of_day / 1000);
  digits(p, y, 4);
  p[4] = '-';
  digits(p + 5, mo, 2);
  p[7] = '-';
  digits(p + 8, d, 2);
  p[10] = 'T';
  digits(p + 11, s / 3600, 2);
  p[13] = ':';
  digits(p + 14, s / 60 % 60, 2);
  p[16] = ':';
  digits(p + 17, s % 60, 2);
  p[19] = '.';
  digits(p + 20, ms, 3);
  p[23] = 'Z';
}

std::string slowLabel(const Epoch& start, double t_s) { return (start + Duration::seconds(t_s)).toIso8601(TimeScale::UTC, 3) + "Z"; }

}  // namespace

UtcGridLabels::UtcGridLabels(const Epoch& start, double step_s, std::size_t n) : text_(kWidth * n) {
  if (!(step_s > 0)) throw UsageError("UtcGridLabels: the step must be positive");
  if (n == 0) return;
  const double step_ms = step_s * 1000.0;
  const CalendarDate c = start.toCalendar(TimeScale::UTC);
  const double sec_ms = c.second * 1000.0;
  const Epoch last = start + Duration::seconds(static_cast<double>(n - 1) * step_s);
  arithmetic_ = c.year >= 1000 && c.year <= 9999 && c.second < 60.0 && std::abs(step_ms - std::round(step_ms)) < 1e-6 &&
                std::abs(sec_ms - std::round(sec_ms)) < 1e-6 && start.taiMinusUtc_s() == last.taiMinusUtc_s() &&
                last.toCalendar(TimeScale::UTC).year <= 9999;
  if (arithmetic_) {
    const std::int64_t day0 = daysFromCivil(c.year, static_cast<unsigned>(c.month), static_cast<unsigned>(c.day));
    const std::int64_t ms0 = (static_cast<std::int64_t>(c.hour) * 60 + c.minute) * 60'000 + std::llround(sec_ms);
    const std::int64_t step = std::llround(step_ms);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t t = ms0 + step * static_cast<std::int64_t>(i);
      label(text_.data() + kWidth * i, day0 + t / kDay_ms, t % kDay_ms);
    }
    // The last label as the calendar gives it: a guard on the whole arithmetic.
    const std::string want = slowLabel(start, static_cast<double>(n - 1) * step_s);
    arithmetic_ = want.size() == kWidth && std::memcmp(want.data(), text_.data() + kWidth * (n - 1), kWidth) == 0;
  }
  if (arithmetic_) return;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string s = slowLabel(start, static_cast<double>(i) * step_s);
    if (s.size() != kWidth) throw UsageError("UtcGridLabels: a label outside years 1000-9999: " + s);
    std::memcpy(text_.data() + kWidth * i, s.data(), kWidth);
  }
}

}  // namespace lnss
