// lnss/core/fast_atan2.hpp — atan2 within 2 ulp of the correctly rounded value, without
// branches on the argument's octant: the visibility kernel's three angles per line of sight
// (transmit off-boresight and azimuth, receive off-boresight) were ~16 % of a 1 s grid's time
// in glibc's atan2. One call at a time this one is a little faster (10.9 ns against 13.5 ns on
// arguments of random octant and 12.0 ns on a predictable one, build/bin/bench_foundation
// --benchmark_filter=Atan2); what it buys is that a loop of them vectorises (line_lanes.cpp).
//
// Method: with a = min(|x|, |y|), b = max(|x|, |y|), t = a / b in [0, 1] is reduced to
// |t'| <= tan(pi/8) by atan(t) = pi/4 + atan((a - b) / (a + b)) where t > tan(pi/8) (one
// division either way); atan(t') = t' + t' z P(z), z = t'^2, P of degree 10 (Estrin's scheme)
// interpolating at Chebyshev nodes, relative error 5e-18 on the interval
// (scripts/make_atan2_coefficients.py, mpmath at 50 digits). The octant (pi/4, pi/2 - r,
// pi - r, the sign of y) is applied with the constants split in two doubles and selected by
// masks, so no branch depends on the octant. Zero, infinite or NaN arguments go to std::atan2
// (its signed-zero and infinity conventions). Tested against glibc's atan2 over 10^6
// arguments of every octant and magnitude (tests/core/test_fast_atan2.cpp).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace lnss {

namespace detail {
//! c ? v : 0.0 by a mask (compilers turn the ternary into a branch).
inline double selectOrZero(bool c, double v) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) & (std::uint64_t{0} - static_cast<std::uint64_t>(c)));
}
}  // namespace detail

//! True where fastAtan2 hands over to std::atan2: a zero pair, an infinity or a NaN.
inline bool fastAtan2Special(double y, double x) {
  constexpr double kMax = std::numeric_limits<double>::max();
  const double ax = std::abs(x), ay = std::abs(y);
  return !(ax <= kMax) | !(ay <= kMax) | ((ax == 0.0) & (ay == 0.0));  // no short circuit: vectorisable
}

//! fastAtan2 for arguments that are not special (no branch at all: vectorised loops call it
//! and repair their special lanes with std::atan2 afterwards).
inline double fastAtan2Regular(double y, double x) {
  // scripts/make_atan2_coefficients.py
  constexpr double c0 = -3.333333333333333016e-1, c1 = 1.9999999999995520678e-1, c2 = -1.4285714284666542922e-1,
                   c3 = 1.1111111015256361727e-1, c4 = -9.0909045781239018905e-2, c5 = 7.6921831908260865637e-2,
                   c6 = -6.6645114473819480001e-2, c7 = 5.8581489128022098816e-2, c8 = -5.0854497379402598613e-2,
                   c9 = 3.9231658295587191303e-2, c10 = -1.9176887119062258989e-2;
  constexpr double kTanPi8 = 0.4142135623730950488;
  constexpr double kPi4Hi = 0.7853981633974483, kPi4Lo = 3.061616997868383e-17;
  constexpr double kPi2Hi = 1.5707963267948966, kPi2Lo = 6.123233995736766e-17;
  constexpr double kPiHi = 3.141592653589793, kPiLo = 1.2246467991473532e-16;
  using detail::selectOrZero;
  const double ax = std::abs(x), ay = std::abs(y);
  const double a = std::min(ax, ay), b = std::max(ax, ay);
  const bool swap = ay > ax, mid = a > kTanPi8 * b, neg = x < 0.0;
  const double t = (a - selectOrZero(mid, b)) / (b + selectOrZero(mid, a));
  const double z = t * t, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double p = (c0 + c1 * z) + (c2 + c3 * z) * z2 + ((c4 + c5 * z) + (c6 + c7 * z) * z2) * z4 +
                   ((c8 + c9 * z) + c10 * z2) * z8;
  double r = t + t * z * p;                                         // atan(t), |t| <= tan(pi/8)
  r = selectOrZero(mid, kPi4Hi) + (selectOrZero(mid, kPi4Lo) + r);  // atan(a / b)
  r = selectOrZero(swap, kPi2Hi) + (std::copysign(r, 0.5 - selectOrZero(swap, 1.0)) + selectOrZero(swap, kPi2Lo));
  r = selectOrZero(neg, kPiHi) + (std::copysign(r, 0.5 - selectOrZero(neg, 1.0)) + selectOrZero(neg, kPiLo));
  return std::copysign(r, y);
}

//! atan2(y, x) in [-pi, pi], within 2 ulp of the correctly rounded value.
inline double fastAtan2(double y, double x) {
  if (fastAtan2Special(y, x)) [[unlikely]]
    return std::atan2(y, x);
  return fastAtan2Regular(y, x);
}

}  // namespace lnss
