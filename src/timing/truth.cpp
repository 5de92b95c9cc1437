#include "lnss/timing/truth.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <unsupported/Eigen/FFT>

#include "lnss/core/units.hpp"
#include "lnss/timing/process_noise.hpp"

namespace lnss::timing {

double paperDrift_mps(const ClockModel& clock) {
  return units::kSpeedOfLight_mps * clock.tdev_per_day_s / units::kDay;
}

ClockTruth paperTruth(const ClockModel& clock, double step_s, std::size_t n_steps, double bias0_m) {
  ClockTruth t;
  t.step_s = step_s;
  const double d = paperDrift_mps(clock);
  t.bias_m.resize(n_steps + 1);
  t.drift_mps.assign(n_steps + 1, d);
  for (std::size_t k = 0; k <= n_steps; ++k) t.bias_m[k] = bias0_m + d * step_s * static_cast<double>(k);
  return t;
}

std::vector<double> flickerFrequency(double h_m1, std::size_t n, std::uint64_t seed) {
  std::vector<double> y(n, 0.0);
  if (h_m1 <= 0.0 || n == 0) return y;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, std::sqrt(std::numbers::pi * h_m1));
  // Kasdin & Walter 1992: impulse response of (1 - z^-1)^(-alpha/2), alpha = 1:
  // g_0 = 1, g_j = g_{j-1} (j - 1 + alpha/2) / j.
  std::size_t nfft = 1;
  while (nfft < 2 * n) nfft <<= 1;
  std::vector<double> g(nfft, 0.0), w(nfft, 0.0);
  g[0] = 1.0;
  for (std::size_t j = 1; j < n; ++j) g[j] = g[j - 1] * (static_cast<double>(j) - 0.5) / static_cast<double>(j);
  for (std::size_t j = 0; j < n; ++j) w[j] = gauss(rng);
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> G, W;
  fft.fwd(G, g);
  fft.fwd(W, w);
  for (std::size_t i = 0; i < G.size(); ++i) G[i] *= W[i];
  std::vector<double> conv;
  fft.inv(conv, G);  // Eigen's inverse is scaled by 1/nfft
  for (std::size_t i = 0; i < n; ++i) y[i] = conv[i];
  return y;
}

ClockTruth stochasticTruth(const ClockModel& clock, double step_s, std::size_t n_steps, std::uint64_t seed,
                           const Eigen::Vector2d& x0, bool add_paper_drift) {
  ClockTruth t;
  t.step_s = step_s;
  t.bias_m.resize(n_steps + 1);
  t.drift_mps.resize(n_steps + 1);
  // Independent streams for the Markov part and the flicker part.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x7275u};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr double c = units::kSpeedOfLight_mps;
  // Exact white FM + random-walk FM discretisation (eq. 2), in metres.
  const Eigen::Matrix2d Q = processNoiseExact_s(clock.h0, clock.h_m2, step_s) * (c * c);
  const double l22 = std::sqrt(Q(1, 1));
  const double l21 = l22 > 0.0 ? Q(0, 1) / l22 : 0.0;
  const double l11 = std::sqrt(std::max(Q(0, 0) - l21 * l21, 0.0));
  const double d0 = add_paper_drift ? paperDrift_mps(clock) : 0.0;
  const std::vector<double> y_ff = flickerFrequency(clock.h_m1, n_steps + 1, seed ^ 0x9e3779b97f4a7c15ULL);

  double bias = x0(0), drift = x0(1) + d0;  // Markov part (m, m/s)
  double flicker_phase_m = 0.0;             // integral of c * y_ff
  for (std::size_t k = 0; k <= n_steps; ++k) {
    t.bias_m[k] = bias + flicker_phase_m;
    t.drift_mps[k] = drift + c * y_ff[k];
    const double z1 = gauss(rng), z2 = gauss(rng);
    bias += drift * step_s + l11 * z1 + l21 * z2;
    drift += l22 * z2;
    flicker_phase_m += c * y_ff[k] * step_s;  // y_ff[k]: mean frequency over [t_k, t_k+1]
  }
  return t;
}

}  // namespace lnss::timing
