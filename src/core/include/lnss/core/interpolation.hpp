// lnss/core/interpolation.hpp — the toolkit's interpolation kernels: cubic and quintic Hermite
// on one interval, and Lagrange over given abscissae. Every table of the toolkit (trajectories,
// third-body and attitude tables, the visibility run's GPS tables, SP3 windows) calls these.
//
// Concept: a kernel turns the abscissa into the weights of the node data; the table that owns
// the nodes finds the interval or window and decides its coverage (these functions never
// throw and extrapolate silently outside [0, h] or the abscissae: that is the table's job).
//
// Conventions
//   * Hermite: the interval is [0, h] (h > 0, in seconds or any unit), s = t / h its
//     normalised abscissa (s in [0, 1] inside). Node data are the values y and their
//     derivatives y' = dy/dt (and y'' for the quintic) at both ends. The weights returned apply
//     to (y0, y0', y1, y1') resp. (y0, y0', y0'', y1, y1', y1''), with the powers of h folded
//     in, and give d/dt (not d/ds) for the derivative rows.
//   * At s = 0 and s = 1 every value weight is exactly 0 or 1 (and every derivative weight of a
//     derivative row likewise): the node data come back bit for bit.
//   * V is any value type with V + V and double * V: double, or an Eigen vector (the result is
//     evaluated into V, never left as an expression).
//   * Lagrange: basis polynomials l_j(t) = prod_{m != j} (t - x_m) / (x_j - x_m) by products,
//     and l_j'(t) by the product rule; O(n^2) per call, no allocation (the caller owns the
//     output spans). Centre and scale the abscissae (node spacing ~1) for conditioning.
//
//   const interp::CubicHermite b = interp::cubicHermite(s, h_s);
//   Eigen::Vector3d r = interp::apply(b.value, r0, v0, r1, v1);
//   Eigen::Vector3d v = interp::apply(b.derivative, r0, v0, r1, v1);
//   double l[4];
//   interp::lagrangeBasis(std::span<const double>(x, 4), t, l);   // sum_j l[j] y_j
//   const interp::UniformGrid g{t0_s, h_s, n};                      // a table's nodes
//   if (!g.covers(t)) throw CoverageError(...);                    // the table's rule
//   const auto [i, s] = g.locate(t);                               // interval i, s in [0, 1]
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace lnss::interp {

//! The largest Lagrange window of the toolkit's tables (degree 32): the size of their stack
//! buffers for lagrangeBasis().
inline constexpr std::size_t kMaxLagrangePoints = 33;

//! Weights of (y0, y0', y1, y1') in one row (value or derivative) of a cubic Hermite interpolant.
struct CubicWeights {
  double y0, dy0, y1, dy1;
};

//! Weights of (y0, y0', y0'', y1, y1', y1'') in one row of a quintic Hermite interpolant.
struct QuinticWeights {
  double y0, dy0, ddy0, y1, dy1, ddy1;
};

//! The cubic Hermite interpolant's value and first-derivative rows.
struct CubicHermite {
  CubicWeights value, derivative;
};

//! The quintic Hermite interpolant's value, first- and second-derivative rows.
struct QuinticHermite {
  QuinticWeights value, derivative, second;
};

//! Where t falls on a uniform grid: interval [t_i, t_i+1] and s = (t - t_i) / step.
struct GridPoint {
  std::size_t interval;
  double s;
};

//! The nodes t_k = first + k step (k = 0 .. nodes - 1, nodes >= 2) of a uniform table.
struct UniformGrid {
  double first = 0.0;     //!< t_0
  double step = 1.0;      //!< > 0
  std::size_t nodes = 0;  //!< >= 2 for locate()

  double last() const { return first + step * static_cast<double>(nodes - 1); }
  //! t_0 <= t <= t_{n-1} (false for NaN and for a grid of fewer than 2 nodes).
  bool covers(double t) const { return nodes >= 2 && t >= first && t <= last(); }
  //! The interval holding t (the first or last one beyond the ends, s then outside [0, 1]).
  GridPoint locate(double t) const {
    const double u = (t - first) / step;
    const double i = std::clamp(std::floor(u), 0.0, static_cast<double>(nodes - 2));
    return {static_cast<std::size_t>(i), u - i};
  }
};

/*! Cubic Hermite basis on [0, h].
 *  Given:    s  t / h (in [0, 1] inside the interval), h  the interval length (> 0)
 *  Returned: the value weights h00, h h10, h01, h h11 and the derivative weights
 *            h00'/h, h10', h01'/h, h11' with h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s,
 *            h01 = -2s^3 + 3s^2, h11 = s^3 - s^2 (' = d/ds).
 *  Notes:    exact (to rounding) for polynomials of degree <= 3; the position error of a
 *            smooth function is <= h^4 / 384 max|y''''|.
 *  Reference: de Boor, A Practical Guide to Splines (2001), ch. IV. */
inline CubicHermite cubicHermite(double s, double h) {
  const double s2 = s * s, s3 = s2 * s;
  const double d00 = 6 * s2 - 6 * s;
  return {{2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * h, -2 * s3 + 3 * s2, (s3 - s2) * h},
          {d00 / h, 3 * s2 - 4 * s + 1, -d00 / h, 3 * s2 - 2 * s}};
}

/*! Quintic Hermite basis on [0, h] (matches y, y', y'' at both ends).
 *  Given:    s  t / h, h  the interval length (> 0)
 *  Returned: value, d/dt and d2/dt2 weights: H0 = 1 - 10s^3 + 15s^4 - 6s^5,
 *            H1 = s - 6s^3 + 8s^4 - 3s^5, H2 = (s^2 - 3s^3 + 3s^4 - s^5) / 2 for the start node,
 *            and their mirror images H5(s) = H0(1-s), H4(s) = -H1(1-s), H3(s) = H2(1-s) for the
 *            end node, times h^k for the k-th derivative datum and over h^r for the r-th row.
 *  Notes:    exact (to rounding) for polynomials of degree <= 5.
 *  Reference: e.g. Montenbruck & Gill, Satellite Orbits (2000), §4.4 (Hermite interpolation). */
inline QuinticHermite quinticHermite(double s, double h) {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  const double hh = h * h;
  const double H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, H5 = 10 * s3 - 15 * s4 + 6 * s5;
  const double H1 = s - 6 * s3 + 8 * s4 - 3 * s5, H4 = -4 * s3 + 7 * s4 - 3 * s5;
  const double H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, H3 = 0.5 * s3 - s4 + 0.5 * s5;
  const double D0 = -30 * s2 + 60 * s3 - 30 * s4, D5 = -D0;
  const double D1 = 1 - 18 * s2 + 32 * s3 - 15 * s4, D4 = -12 * s2 + 28 * s3 - 15 * s4;
  const double D2 = s - 4.5 * s2 + 6 * s3 - 2.5 * s4, D3 = 1.5 * s2 - 4 * s3 + 2.5 * s4;
  const double E0 = -60 * s + 180 * s2 - 120 * s3, E5 = -E0;
  const double E1 = -36 * s + 96 * s2 - 60 * s3, E4 = -24 * s + 84 * s2 - 60 * s3;
  const double E2 = 1 - 9 * s + 18 * s2 - 10 * s3, E3 = 3 * s - 12 * s2 + 10 * s3;
  return {{H0, h * H1, hh * H2, H5, h * H4, hh * H3},
          {D0 / h, D1, h * D2, D5 / h, D4, h * D3},
          {E0 / hh, E1 / h, E2, E5 / hh, E4 / h, E3}};
}

//! One row of a cubic Hermite interpolant: w.y0 y0 + w.dy0 y0' + w.y1 y1 + w.dy1 y1'.
template <class V>
inline V apply(const CubicWeights& w, const V& y0, const V& dy0, const V& y1, const V& dy1) {
  return w.y0 * y0 + w.dy0 * dy0 + w.y1 * y1 + w.dy1 * dy1;
}

//! One row of a quintic Hermite interpolant.
template <class V>
inline V apply(const QuinticWeights& w, const V& y0, const V& dy0, const V& ddy0, const V& y1, const V& dy1,
               const V& ddy1) {
  return w.y0 * y0 + w.dy0 * dy0 + w.ddy0 * ddy0 + w.y1 * y1 + w.dy1 * dy1 + w.ddy1 * ddy1;
}

/*! Lagrange basis over the abscissae x (distinct, any order).
 *  Given:    x  n >= 1 abscissae, t  where to evaluate
 *  Returned: l[j] = l_j(t) (so that p(t) = sum_j l[j] y_j); if dl is not empty, dl[j] = l_j'(t)
 *            (so that p'(t) = sum_j dl[j] y_j). l and dl hold at least n values.
 *  Notes:    exact (to rounding) for polynomials of degree <= n - 1; l_j(x_k) = delta_jk
 *            exactly. */
inline void lagrangeBasis(std::span<const double> x, double t, std::span<double> l, std::span<double> dl = {}) {
  const std::size_t n = x.size();
  const bool derivative = !dl.empty();
  for (std::size_t j = 0; j < n; ++j) {
    double basis = 1.0, slope = 0.0;
    for (std::size_t m = 0; m < n; ++m) {
      if (m == j) continue;
      const double denominator = x[j] - x[m];
      // Product rule, one factor at a time: (p f)' = p' f + p f'.
      if (derivative) slope = slope * (t - x[m]) / denominator + basis / denominator;
      basis *= (t - x[m]) / denominator;
    }
    l[j] = basis;
    if (derivative) dl[j] = slope;
  }
}

}  // namespace lnss::interp
