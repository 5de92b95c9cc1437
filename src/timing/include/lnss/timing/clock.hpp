// lnss/timing/clock.hpp — onboard clock models: power-law (h-coefficient) noise and TDEV.
//
// Concept: the fractional-frequency noise of an oscillator as the one-sided power spectral
// density S_y(f) = h0 + h_-1 / f + h_-2 / f^2 (white FM, flicker FM, random-walk FM; IEEE
// Std 1139-2008; Barnes et al. 1971). Its Allan variance is
//   sigma_y^2(tau) = h0 / (2 tau) + 2 ln2 h_-1 + (2 pi^2 / 3) h_-2 tau          (1)
// (Barnes et al. 1971, Table I; NIST SP 1065 Table 2; van Dierendonck et al. 1984 eq. 5).
// Conventions: h in [s] (h0), [1] (h_-1), [1/s] (h_-2) for y dimensionless; TDEV per day in
// seconds (Table 2 of the paper heads the column "us" but the magnitudes are seconds, see
// DESIGN.md).
//
//   ClockModel csac = builtinClock("CSAC");
//   double adev = std::sqrt(allanVariance(csac, 100.0));
//   ClockModel mine = clockFromAllanDeviation("mine", {{1, 3e-10}, {10, 1e-10}, {100, 3.5e-11}}, 0.0);
//   std::vector<ClockModel> table = parseClockTable(toml_text, "clocks.toml");
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lnss::timing {

struct ClockModel {
  std::string name;
  double h0 = 0.0;              //!< [s] white FM coefficient
  double h_m1 = 0.0;            //!< [1] flicker FM coefficient (h_-1)
  double h_m2 = 0.0;            //!< [1/s] random-walk FM coefficient (h_-2)
  double tdev_per_day_s = 0.0;  //!< [s] time deviation after one day (paper's truth drift)
  //! Throws InputError naming every bad field (negative or non-finite h, empty name, all zero).
  void validate(const std::string& file = "clock") const;
};

/*! The paper's five clocks, Table 2 of the case study (Bhamidipati et al., "LNSS time transfer
 *  from Earth-GPS", SWaP / TDEV from Schmittberger & Scherer 2020, h from their ADEV plots):
 *  CSAC, MAC, PRS-10, RAFS, DSAC, in increasing SWaP. */
const std::vector<ClockModel>& builtinClocks();
//! One built-in clock by name (case-insensitive); throws UsageError listing the known names.
ClockModel builtinClock(std::string_view name);
//! Finds `name` (case-insensitive) in `clocks`; throws UsageError listing the known names.
ClockModel findClock(const std::vector<ClockModel>& clocks, std::string_view name);

//! Allan variance (1) of the model at averaging time tau_s [s] (dimensionless).
double allanVariance(const ClockModel& clock, double tau_s);

struct AdevPoint {
  double tau_s;  //!< [s] averaging time
  double adev;   //!< [1] Allan deviation sigma_y(tau)
};

/*! Given:    points  >= 3 Allan deviation points at distinct tau (from a data sheet or a plot)
 *  Returned: the clock whose h0, h_-1, h_-2 >= 0 minimise sum ((model - adev^2)/adev^2)^2,
 *            the relative least squares of (1) in the Allan variance (each point weighs alike
 *            whatever its magnitude, as on a log-log plot).
 *  Notes:    (1) is linear in h; non-negativity is enforced exactly by solving every subset of
 *            free coefficients (3 unknowns: 7 subsets) and keeping the best feasible one (an
 *            exact NNLS for this size). Throws InputError naming `field` (e.g.
 *            "clocks[2].adev") for too few points, duplicate tau, tau <= 0, adev <= 0, NaN. */
ClockModel clockFromAllanDeviation(std::string name, const std::vector<AdevPoint>& points,
                                   double tdev_per_day_s, const std::string& file = "clock",
                                   const std::string& field = "adev");

/*! A clock table in TOML:
 *    [[clocks]]
 *    name = "CSAC"
 *    h0 = 1.3e-20        # [s]      white FM
 *    h_m1 = 1.0e-24      # [1]      flicker FM
 *    h_m2 = 3.7e-29      # [1/s]    random-walk FM
 *    tdev_per_day_s = 1.5e-6
 *  or, instead of h0/h_m1/h_m2, `adev = [[tau_s, adev], ...]` (fitted, see above).
 *  Unknown keys, missing fields, bad values and repeated names throw InputError naming the
 *  file, line and field. */
std::vector<ClockModel> parseClockTable(std::string_view toml_text, const std::string& file);
std::vector<ClockModel> readClockTable(const std::string& path);

}  // namespace lnss::timing
