#include "lnss/timing/allan.hpp"

#include <stdexcept>

namespace lnss::timing {

double overlappingAllanVariance(std::span<const double> x, double tau0_s, std::size_t m) {
  const std::size_t n = x.size();
  if (m == 0 || n < 2 * m + 1) throw std::invalid_argument("overlappingAllanVariance: need N >= 2m + 1");
  double sum = 0.0;
  for (std::size_t i = 0; i + 2 * m < n; ++i) {
    const double d = x[i + 2 * m] - 2.0 * x[i + m] + x[i];
    sum += d * d;
  }
  const double tau = static_cast<double>(m) * tau0_s;
  return sum / (2.0 * static_cast<double>(n - 2 * m) * tau * tau);
}

double overlappingAvarEdf(PowerLawNoise noise, std::size_t n_phase, std::size_t m_avg) {
  const double N = static_cast<double>(n_phase);
  const double m = static_cast<double>(m_avg);
  switch (noise) {
    case PowerLawNoise::WhiteFm:
      return (3.0 * (N - 1.0) / (2.0 * m) - 2.0 * (N - 2.0) / N) * 4.0 * m * m / (4.0 * m * m + 5.0);
    case PowerLawNoise::FlickerFm:
      if (m_avg == 1) return 2.0 * (N - 2.0) * (N - 2.0) / (2.3 * N - 4.9);
      return 5.0 * N * N / (4.0 * m * (N + 3.0 * m));
    case PowerLawNoise::RandomWalkFm:
      return (N - 2.0) / m * ((N - 1.0) * (N - 1.0) - 3.0 * m * (N - 1.0) + 4.0 * m * m) /
             ((N - 3.0) * (N - 3.0));
  }
  return 0.0;
}

}  // namespace lnss::timing
