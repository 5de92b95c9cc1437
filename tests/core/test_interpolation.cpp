// The interpolation kernels (lnss/core/interpolation.hpp).
//
// Oracle: closed form. (1) Polynomials each kernel must reproduce exactly: cubic Hermite all of
// degree <= 3, quintic Hermite degree <= 5, Lagrange over n abscissae degree <= n - 1, with their
// derivatives. (2) One degree above, the interpolation remainder, also in closed form: for
// f(t) = t^(2k) on [0, h] the Hermite interpolant matching k derivatives misses by exactly
// t^k (t - h)^k (f^(2k) / (2k)! = 1 in the remainder formula), and for f(t) = t^n the Lagrange
// polynomial through n abscissae misses by prod_j (t - x_j). (3) The node data come back bit for
// bit (every weight is exactly 0 or 1 there).
//
// Tolerance: a row is a sum of 4 (cubic), 6 (quintic) or n (Lagrange) products; each weight
// is a polynomial in s of <= 6 terms of magnitude <= 31 on [0, 1] (n products of ratios for
// Lagrange), so its absolute rounding error is below ~200 eps. The bound used is
// 1000 eps * sum_i |w_i y_i|-scale, i.e. 1000 eps times the sum of the data's magnitudes in the
// row's units (|y|, h |y'|, h^2 |y''| over h^r for the r-th derivative row): ~2e-13 relative,
// seven orders of magnitude below the remainder a wrong basis leaves in test (2).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "lnss/core/interpolation.hpp"

using namespace lnss;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kH_s = 300.0;  // an interval of the toolkit's tables (GPS nodes, OEM steps)

// A polynomial c0 + c1 t + ... and its derivatives, evaluated by Horner.
struct Poly {
  std::vector<double> c;
  double operator()(double t, int derivative = 0) const {
    double v = 0.0;
    for (std::size_t k = c.size(); k-- > static_cast<std::size_t>(derivative);) {
      double f = 1.0;
      for (int d = 0; d < derivative; ++d) f *= static_cast<double>(k - static_cast<std::size_t>(d));
      v = v * t + f * c[k];
    }
    return v;
  }
};

// Coefficients giving terms of comparable size on [0, 300 s] (a lunar orbit in metres).
const Poly kCubic{{1.2e6, 1.5e3, -0.8, 2.0e-3}};
const Poly kQuintic{{1.2e6, 1.5e3, -0.8, 2.0e-3, -4.0e-6, 7.0e-9}};

// 1000 eps times the row's data scale (see the file comment).
double cubicTol(const Poly& f, int row) {
  const double scale = std::abs(f(0)) + std::abs(f(kH_s)) + kH_s * (std::abs(f(0, 1)) + std::abs(f(kH_s, 1)));
  return 1000 * kEps * scale / std::pow(kH_s, row);
}
double quinticTol(const Poly& f, int row) {
  const double scale = std::abs(f(0)) + std::abs(f(kH_s)) + kH_s * (std::abs(f(0, 1)) + std::abs(f(kH_s, 1))) +
                       kH_s * kH_s * (std::abs(f(0, 2)) + std::abs(f(kH_s, 2)));
  return 1000 * kEps * scale / std::pow(kH_s, row);
}

double cubicRow(const interp::CubicWeights& w, const Poly& f) {
  return interp::apply(w, f(0), f(0, 1), f(kH_s), f(kH_s, 1));
}
double quinticRow(const interp::QuinticWeights& w, const Poly& f) {
  return interp::apply(w, f(0), f(0, 1), f(0, 2), f(kH_s), f(kH_s, 1), f(kH_s, 2));
}

const double kAbscissae[] = {-0.1, 0.0, 0.13, 0.5, 0.77, 1.0, 1.2};  // s, extrapolation included

}  // namespace

TEST(CubicHermite, ExactForCubicsAndTheirDerivatives) {
  for (const Poly& f : {Poly{{3.0}}, Poly{{3.0, -2.0}}, Poly{{1.0, 0.5, -0.25}}, kCubic}) {
    for (double s : kAbscissae) {
      const interp::CubicHermite w = interp::cubicHermite(s, kH_s);
      const double t = s * kH_s;
      EXPECT_NEAR(cubicRow(w.value, f), f(t), cubicTol(f, 0)) << "s = " << s;
      EXPECT_NEAR(cubicRow(w.derivative, f), f(t, 1), cubicTol(f, 1)) << "s = " << s;
    }
  }
}

TEST(CubicHermite, QuarticRemainderIsClosedForm) {
  // f = t^4: f - p = t^2 (t - h)^2, (f - p)' = 2 t (t - h) (2 t - h).
  const Poly f{{0, 0, 0, 0, 1}};
  for (double s : kAbscissae) {
    const interp::CubicHermite w = interp::cubicHermite(s, kH_s);
    const double t = s * kH_s;
    EXPECT_NEAR(f(t) - cubicRow(w.value, f), t * t * (t - kH_s) * (t - kH_s), cubicTol(f, 0));
    EXPECT_NEAR(f(t, 1) - cubicRow(w.derivative, f), 2 * t * (t - kH_s) * (2 * t - kH_s), cubicTol(f, 1));
  }
}

TEST(CubicHermite, ReproducesTheNodesBitForBit) {
  const Eigen::Vector3d p0(1.1e6, -2.3e6, 0.7e6), v0(1.2e3, 0.4e3, -0.9e3);
  const Eigen::Vector3d p1(1.4e6, -2.1e6, 0.5e6), v1(0.9e3, 0.8e3, -1.1e3);
  const interp::CubicHermite a = interp::cubicHermite(0.0, kH_s), b = interp::cubicHermite(1.0, kH_s);
  EXPECT_EQ(interp::apply(a.value, p0, v0, p1, v1), p0);
  EXPECT_EQ(interp::apply(a.derivative, p0, v0, p1, v1), v0);
  EXPECT_EQ(interp::apply(b.value, p0, v0, p1, v1), p1);
  EXPECT_EQ(interp::apply(b.derivative, p0, v0, p1, v1), v1);
}

TEST(QuinticHermite, ExactForQuinticsAndTwoDerivatives) {
  for (const Poly& f : {Poly{{3.0}}, kCubic, Poly{{0.0, 1.0, 0.0, 0.0, 1e-7}}, kQuintic}) {
    for (double s : kAbscissae) {
      const interp::QuinticHermite w = interp::quinticHermite(s, kH_s);
      const double t = s * kH_s;
      EXPECT_NEAR(quinticRow(w.value, f), f(t), quinticTol(f, 0)) << "s = " << s;
      EXPECT_NEAR(quinticRow(w.derivative, f), f(t, 1), quinticTol(f, 1)) << "s = " << s;
      EXPECT_NEAR(quinticRow(w.second, f), f(t, 2), quinticTol(f, 2)) << "s = " << s;
    }
  }
}

TEST(QuinticHermite, SexticRemainderIsClosedForm) {
  // f = t^6: f - p = t^3 (t - h)^3 = (t (t - h))^3, (f - p)' = 3 (t (t - h))^2 (2 t - h),
  // (f - p)'' = 6 t (t - h) (2 t - h)^2 + 6 (t (t - h))^2.
  const Poly f{{0, 0, 0, 0, 0, 0, 1}};
  for (double s : kAbscissae) {
    const interp::QuinticHermite w = interp::quinticHermite(s, kH_s);
    const double t = s * kH_s, q = t * (t - kH_s), r = 2 * t - kH_s;
    EXPECT_NEAR(f(t) - quinticRow(w.value, f), q * q * q, quinticTol(f, 0));
    EXPECT_NEAR(f(t, 1) - quinticRow(w.derivative, f), 3 * q * q * r, quinticTol(f, 1));
    EXPECT_NEAR(f(t, 2) - quinticRow(w.second, f), 6 * q * r * r + 6 * q * q, quinticTol(f, 2));
  }
}

TEST(QuinticHermite, ReproducesTheNodesBitForBit) {
  const Eigen::Vector3d p0(1.1e6, -2.3e6, 0.7e6), v0(1.2e3, 0.4e3, -0.9e3), a0(-0.4, 0.9, -0.2);
  const Eigen::Vector3d p1(1.4e6, -2.1e6, 0.5e6), v1(0.9e3, 0.8e3, -1.1e3), a1(-0.6, 0.7, 0.1);
  const interp::QuinticHermite a = interp::quinticHermite(0.0, kH_s), b = interp::quinticHermite(1.0, kH_s);
  EXPECT_EQ(interp::apply(a.value, p0, v0, a0, p1, v1, a1), p0);
  EXPECT_EQ(interp::apply(a.derivative, p0, v0, a0, p1, v1, a1), v0);
  EXPECT_EQ(interp::apply(a.second, p0, v0, a0, p1, v1, a1), a0);
  EXPECT_EQ(interp::apply(b.value, p0, v0, a0, p1, v1, a1), p1);
  EXPECT_EQ(interp::apply(b.derivative, p0, v0, a0, p1, v1, a1), v1);
  EXPECT_EQ(interp::apply(b.second, p0, v0, a0, p1, v1, a1), a1);
}

namespace {

// Abscissae as the SP3 table uses them (centred, spacing ~1), deliberately unordered and uneven.
const std::vector<double> kNodes = {-2.0, 0.5, -0.5, 0.0, 3.0, 1.0, 2.2};

struct LagrangeRows {
  double value = 0, derivative = 0, scale = 0;  // scale: sum_j |l_j| |y_j| (and |dl_j| |y_j|)
  double dscale = 0;
};

LagrangeRows lagrange(const Poly& f, double t) {
  std::array<double, interp::kMaxLagrangePoints> l{}, dl{};
  interp::lagrangeBasis(kNodes, t, l, dl);
  LagrangeRows r;
  for (std::size_t j = 0; j < kNodes.size(); ++j) {
    const double y = f(kNodes[j]);
    r.value += l[j] * y;
    r.derivative += dl[j] * y;
    r.scale += std::abs(l[j] * y);
    r.dscale += std::abs(dl[j] * y);
  }
  return r;
}

}  // namespace

TEST(LagrangeBasis, ExactForDegreeBelowTheNodeCount) {
  // 7 abscissae: every polynomial of degree <= 6 and its derivative.
  const Poly f{{0.3, -1.0, 0.5, 2.0, -0.25, 0.1, -0.02}};
  for (double t : {-2.5, -1.7, 0.0, 0.3, 1.5, 2.9, 3.4}) {
    const LagrangeRows r = lagrange(f, t);
    EXPECT_NEAR(r.value, f(t), 1000 * kEps * r.scale) << "t = " << t;
    EXPECT_NEAR(r.derivative, f(t, 1), 1000 * kEps * r.dscale) << "t = " << t;
  }
}

TEST(LagrangeBasis, RemainderOfTheNextDegreeIsTheNodePolynomial) {
  // f = t^7 through 7 abscissae: f - p = w(t) = prod_j (t - x_j), (f - p)' = w'(t).
  const Poly f{{0, 0, 0, 0, 0, 0, 0, 1}};
  for (double t : {-1.7, 0.3, 1.5, 2.9}) {
    double w = 1.0, dw = 0.0;
    for (double x : kNodes) {
      dw = dw * (t - x) + w;
      w *= t - x;
    }
    const LagrangeRows r = lagrange(f, t);
    EXPECT_NEAR(f(t) - r.value, w, 1000 * kEps * r.scale) << "t = " << t;
    EXPECT_NEAR(f(t, 1) - r.derivative, dw, 1000 * kEps * r.dscale) << "t = " << t;
  }
}

TEST(LagrangeBasis, IsTheKroneckerDeltaAtTheNodes) {
  std::array<double, interp::kMaxLagrangePoints> l{}, dl{};
  for (std::size_t k = 0; k < kNodes.size(); ++k) {
    interp::lagrangeBasis(kNodes, kNodes[k], l);
    for (std::size_t j = 0; j < kNodes.size(); ++j) EXPECT_EQ(l[j], j == k ? 1.0 : 0.0);
  }
  // The value-only call gives the same value weights as the call with derivatives.
  interp::lagrangeBasis(kNodes, 0.37, l, dl);
  std::array<double, interp::kMaxLagrangePoints> l2{};
  interp::lagrangeBasis(kNodes, 0.37, l2);
  EXPECT_EQ(l, l2);
}

// Oracle: the definition t_k = first + k step, exact in binary for these numbers. A node starts
// its interval (s = 0) except the last, which ends the last interval (s = 1); beyond the ends the
// end intervals extend (s outside [0, 1]) and covers() is false; an empty grid covers nothing.
TEST(UniformGrid, LocatesIntervalsAndCoversOnlyItsNodes) {
  const interp::UniformGrid g{-600.0, 300.0, 5};  // nodes -600 .. 600
  EXPECT_EQ(g.last(), 600.0);
  EXPECT_TRUE(g.covers(-600.0));
  EXPECT_TRUE(g.covers(600.0));
  EXPECT_FALSE(g.covers(600.5));
  EXPECT_FALSE(g.covers(-600.5));
  EXPECT_FALSE(g.covers(std::nan("")));
  EXPECT_FALSE(interp::UniformGrid{}.covers(0.0));
  const interp::GridPoint a = g.locate(-300.0), b = g.locate(75.0), c = g.locate(600.0), d = g.locate(750.0);
  EXPECT_EQ(a.interval, 1u);
  EXPECT_EQ(a.s, 0.0);
  EXPECT_EQ(b.interval, 2u);
  EXPECT_EQ(b.s, 0.25);
  EXPECT_EQ(c.interval, 3u);
  EXPECT_EQ(c.s, 1.0);
  EXPECT_EQ(d.interval, 3u);
  EXPECT_EQ(d.s, 1.5);
}
