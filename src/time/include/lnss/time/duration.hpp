// lnss/time/duration.hpp — a span of time that cannot be confused with a number.
//
// Stored as whole seconds (int64) plus a fraction in [0, 1), so that sums of many 60 s steps
// over decades stay exact. Construction is explicit and named:
//
//   Duration step = Duration::seconds(60.0);
//   Duration span = Duration::days(61.0);
//   std::int64_t n = span / step;        // 87840 whole steps
//   double dt_s = step.toSeconds();      // only inside a hot loop
#pragma once

#include <cmath>
#include <compare>
#include <cstdint>

namespace lnss {

class Duration {
 public:
  //! The zero duration.
  constexpr Duration() = default;

  static Duration seconds(double s);
  static Duration minutes(double min);
  static Duration hours(double h);
  static Duration days(double d);
  //! Exact construction from whole seconds and a fraction (normalised, any sign).
  static Duration fromParts(std::int64_t whole_s, double fraction_s);

  double toSeconds() const { return static_cast<double>(whole_s_) + fraction_s_; }
  std::int64_t wholeSeconds() const { return whole_s_; }  //!< floor part [s]
  double fractionSeconds() const { return fraction_s_; }  //!< in [0, 1) [s]

  Duration operator-() const { return fromParts(-whole_s_, -fraction_s_); }
  Duration operator+(const Duration& o) const {
    return fromParts(whole_s_ + o.whole_s_, fraction_s_ + o.fraction_s_);
  }
  Duration operator-(const Duration& o) const {
    return fromParts(whole_s_ - o.whole_s_, fraction_s_ - o.fraction_s_);
  }
  Duration operator*(std::int64_t k) const;
  Duration operator*(double k) const { return seconds(toSeconds() * k); }
  //! Number of whole `step`s in this duration (floor), e.g. grid sizes.
  std::int64_t operator/(const Duration& step) const;
  Duration abs() const { return whole_s_ < 0 ? -*this : *this; }

  auto operator<=>(const Duration&) const = default;
  bool operator==(const Duration&) const = default;

 private:
  constexpr Duration(std::int64_t w, double f) : whole_s_(w), fraction_s_(f) {}
  std::int64_t whole_s_ = 0;  //!< [s]
  double fraction_s_ = 0.0;   //!< [s], in [0, 1)
};

}  // namespace lnss
