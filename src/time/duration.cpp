#include "lnss/time/duration.hpp"

#include <cmath>

#include "lnss/core/units.hpp"

namespace lnss {

Duration Duration::fromParts(std::int64_t whole_s, double fraction_s) {
  const double fl = std::floor(fraction_s);
  whole_s += static_cast<std::int64_t>(fl);
  fraction_s -= fl;
  if (fraction_s >= 1.0) {  // rounding of a tiny negative fraction
    whole_s += 1;
    fraction_s = 0.0;
  }
  return Duration(whole_s, fraction_s);
}

Duration Duration::seconds(double s) {
  const double w = std::floor(s);
  return fromParts(static_cast<std::int64_t>(w), s - w);
}
Duration Duration::minutes(double min) { return seconds(min * units::kMinute); }
Duration Duration::hours(double h) { return seconds(h * units::kHour); }
Duration Duration::days(double d) { return seconds(d * units::kDay); }

Duration Duration::operator*(std::int64_t k) const {
  // Whole part exactly; the fraction product may carry into the whole part.
  const double f = fraction_s_ * static_cast<double>(k);
  const double fw = std::floor(f);
  return fromParts(whole_s_ * k + static_cast<std::int64_t>(fw), f - fw);
}

std::int64_t Duration::operator/(const Duration& step) const {
  const double ratio = toSeconds() / step.toSeconds();
  auto n = static_cast<std::int64_t>(std::floor(ratio));
  // Correct a floor that double rounding put one step off.
  if (step * (n + 1) <= *this) ++n;
  if (step * n > *this) --n;
  return n;
}

}  // namespace lnss
