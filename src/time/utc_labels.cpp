#include "lnss/time/utc_labels.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "lnss/core/error.hpp"
#include "civil_days.hpp"

namespace lnss {
namespace {

using time_detail::civilFromDays;
using time_detail::daysFromCivil;

constexpr std::int64_t kDay_ms = 86'400'000;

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
    const std::int64_t day0 = daysFromCivil(c.year, c.month, c.day);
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
