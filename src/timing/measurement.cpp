#include "lnss/timing/measurement.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"

namespace lnss::timing {
namespace {
constexpr double kL1CaChipRate_hz = 1.023e6;   // IS-GPS-200
constexpr double kL1Frequency_hz = 1575.42e6;  // IS-GPS-200
constexpr double kChipLength_m = units::kSpeedOfLight_mps / kL1CaChipRate_hz;
constexpr double kL1Wavelength_m = units::kSpeedOfLight_mps / kL1Frequency_hz;
}  // namespace

void MeasurementSettings::validate() const {
  std::vector<InputError> p;
  const std::string f = "measurement settings";
  auto positive = [&](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0) p.emplace_back(f, 0, name, "a finite number > 0", "got " + std::to_string(v));
  };
  auto nonneg = [&](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0) p.emplace_back(f, 0, name, "a finite number >= 0", "got " + std::to_string(v));
  };
  positive("dll_bandwidth_hz", dll_bandwidth_hz);
  positive("dll_integration_s", dll_integration_s);
  positive("fll_bandwidth_hz", fll_bandwidth_hz);
  positive("fll_integration_s", fll_integration_s);
  if (!(dll_spacing_chips > 0.0 && dll_spacing_chips <= 1.0))
    p.emplace_back(f, 0, "dll_spacing_chips", "a spacing in (0, 1] chip", "got " + std::to_string(dll_spacing_chips));
  if (!(fll_f_factor >= 1.0 && fll_f_factor <= 2.0))
    p.emplace_back(f, 0, "fll_f_factor", "F in [1, 2]", "got " + std::to_string(fll_f_factor));
  if (dll_bandwidth_hz * dll_integration_s >= 2.0)
    p.emplace_back(f, 0, "dll_bandwidth_hz", "B_L * T < 2 (the jitter formula's loop-stability range)");
  nonneg("sis_range_sigma_m", sis_range_sigma_m);
  nonneg("sis_rate_sigma_mps", sis_rate_sigma_mps);
  nonneg("eph_sigma_m", eph_sigma_m);
  nonneg("eph_velocity_sigma_mps", eph_velocity_sigma_mps);
  if (!p.empty()) throw InputError::combine(p);
}

double cn0Linear_hz(double cn0_dbhz) { return std::pow(10.0, cn0_dbhz / 10.0); }

double dllJitter_m(const MeasurementSettings& s, double cn0_dbhz) {
  const double cn0 = cn0Linear_hz(cn0_dbhz);
  const double B = s.dll_bandwidth_hz, T = s.dll_integration_s, d = s.dll_spacing_chips;
  const double var_chip2 = B * (1.0 - 0.5 * B * T) * d / (2.0 * cn0) * (1.0 + 2.0 / (T * cn0 * (2.0 - d)));
  return kChipLength_m * std::sqrt(var_chip2);
}

double fllJitter_mps(const MeasurementSettings& s, double cn0_dbhz) {
  const double cn0 = cn0Linear_hz(cn0_dbhz);
  const double T = s.fll_integration_s;
  const double sigma_hz = 1.0 / (2.0 * std::numbers::pi * T) *
                          std::sqrt(4.0 * s.fll_f_factor * s.fll_bandwidth_hz / cn0 * (1.0 + 1.0 / (T * cn0)));
  return kL1Wavelength_m * sigma_hz;
}

double pseudorangeSigma_m(const MeasurementSettings& s, double cn0_dbhz) {
  const double dll = dllJitter_m(s, cn0_dbhz);
  return std::sqrt(dll * dll + s.sis_range_sigma_m * s.sis_range_sigma_m + s.eph_sigma_m * s.eph_sigma_m);
}

double rangeRateSigma_mps(const MeasurementSettings& s, double cn0_dbhz) {
  const double fll = fllJitter_mps(s, cn0_dbhz);
  return std::sqrt(fll * fll + s.sis_rate_sigma_mps * s.sis_rate_sigma_mps +
                   s.eph_velocity_sigma_mps * s.eph_velocity_sigma_mps);
}

ClockMeasurement simulateMeasurement(const MeasurementSettings& s, double cn0_dbhz, double true_bias_m,
                                     double true_drift_mps, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  ClockMeasurement m;
  const double sr = pseudorangeSigma_m(s, cn0_dbhz);
  m.pr_variance_m2 = sr * sr;
  m.pr_residual_m = true_bias_m + sr * gauss(rng);
  if (s.use_range_rate) {
    const double sv = rangeRateSigma_mps(s, cn0_dbhz);
    m.rate_variance_m2ps2 = sv * sv;
    m.rate_residual_mps = true_drift_mps + sv * gauss(rng);
    m.has_rate = true;
  }
  return m;
}

}  // namespace lnss::timing
