// lnss/timing/metrics.hpp — lunar UERE and the chi-square bounds used by consistency checks.
//
//   double uere_m = lunarUere_m(12.0);                       // DESIGN.md defaults
//   double hi = chiSquareQuantile(0.975, 200.0);             // NEES upper bound
#pragma once

namespace lnss::timing {

struct UereBudget {
  double group_delay_sigma_m = 0.15;  //!< [m] s_gd, the paper (as Earth-GPS)
  double ephemeris_sigma_m = 3.0;     //!< [m] s_eph, the paper (10x Earth-GPS)
  double receiver_sigma_m = 0.1;      //!< [m] s_rec, the paper (as Earth-GPS)
};

//! sqrt(s_clk^2 + s_gd^2 + s_eph^2 + s_rec^2) [m], the paper's eq. (1), s_clk = RMS bias [m].
double lunarUere_m(double clock_sigma_m, const UereBudget& b = {});

//! Standard normal quantile (Acklam's rational approximation refined by one Halley step on
//! std::erfc; |error| < 1e-12 for p in (1e-300, 1)).
double normalQuantile(double p);
//! Chi-square quantile with `dof` degrees of freedom (> 0, real): Wilson-Hilferty cube-root
//! normal approximation refined by Newton steps on the regularised incomplete gamma function
//! (relative error < 1e-10 for dof >= 1).
double chiSquareQuantile(double p, double dof);
//! Regularised lower incomplete gamma P(a, x) (series / continued fraction, Numerical Recipes
//! 3rd ed. sec. 6.2).
double regularizedGammaP(double a, double x);

}  // namespace lnss::timing
