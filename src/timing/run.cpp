#include "lnss/timing/run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/timing/filter.hpp"

namespace lnss::timing {
namespace {

std::mt19937_64 streamRng(std::uint64_t seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), stream};
  return std::mt19937_64(seq);
}

RunResult runImpl(const TrackingPlan& plan, const ClockModel& clock, const MeasurementSettings& ms,
                  const FilterSettings& fs, std::uint64_t seed, std::vector<double>* nees_sum) {
  const std::size_t n = plan.n_steps;
  const Eigen::Matrix2d P0 = Eigen::Vector2d(fs.initial_bias_sigma_m * fs.initial_bias_sigma_m,
                                             fs.initial_drift_sigma_mps * fs.initial_drift_sigma_mps)
                                 .asDiagonal();
  // Truth: from (0, paper drift), or with draw_initial_truth from N(0, P0) (the filter's
  // prior, for consistency tests) without the deterministic drift.
  Eigen::Vector2d x0_truth(0.0, 0.0);
  if (fs.draw_initial_truth) {
    std::mt19937_64 init_rng = streamRng(seed, 1);
    std::normal_distribution<double> g(0.0, 1.0);
    x0_truth = Eigen::Vector2d(fs.initial_bias_sigma_m * g(init_rng), fs.initial_drift_sigma_mps * g(init_rng));
  }
  ClockTruth truth;
  if (fs.truth == TruthModel::Paper) {
    truth = paperTruth(clock, plan.step_s, n, x0_truth(0));
    if (fs.draw_initial_truth) {
      truth.drift_mps.assign(n + 1, x0_truth(1));
      for (std::size_t k = 0; k <= n; ++k) truth.bias_m[k] = x0_truth(0) + x0_truth(1) * plan.step_s * static_cast<double>(k);
    }
  } else {
    // Its own stream of the run's seed (stream 3; 1 = initial state, 2 = measurement noise).
    std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 3u};
    std::array<std::uint32_t, 2> words{};
    seq.generate(words.begin(), words.end());
    const std::uint64_t truth_seed = (static_cast<std::uint64_t>(words[0]) << 32) | words[1];
    truth = stochasticTruth(clock, plan.step_s, n, truth_seed, x0_truth, !fs.draw_initial_truth);
  }
  ResidualSimulator sim(ms, streamRng(seed, 2));

  RunResult r;
  r.seed = seed;
  TimeSeries& ts = r.series;
  if (fs.record_timeseries) {
    for (auto* v : {&ts.t_s, &ts.bias_error_m, &ts.drift_error_mps, &ts.bias_3sigma_m, &ts.drift_3sigma_mps, &ts.nees})
      v->reserve(n + 1);
    ts.satellites_used.reserve(n + 1);
  }
  const Duration dt = Duration::seconds(plan.step_s);
  const auto m = static_cast<std::size_t>(fs.m);
  ClockState s{plan.start, Eigen::Vector2d::Zero(), P0};
  double sum_b2 = 0.0, sum_d2 = 0.0, sum_nees = 0.0;
  for (std::size_t k = 0; k <= n; ++k) {
    if (k > 0) {
      s = predict(s, clock, dt);
      checkCovariance(s.P, "the time update");
    }
    int used = 0;
    if (k % m == 0 && plan.visibleAt(k) > 0) {
      const std::span<const double> cn0(plan.cn0_dbhz.data() + plan.offsets[k], plan.visibleAt(k));
      const ClockMeasurement z = sim.simulateEpoch(cn0, truth.bias_m[k], truth.drift_mps[k]);
      s = update(s, std::span<const ClockMeasurement>(&z, 1));
      checkCovariance(s.P, "a measurement update");
      used = static_cast<int>(cn0.size());
      ++r.updates;
      r.measurements += cn0.size();
    }
    const Eigen::Vector2d e(s.x(kBias) - truth.bias_m[k], s.x(kDrift) - truth.drift_mps[k]);
    // e^T P^-1 e for a 2x2 P, in closed form.
    const double det = s.P(0, 0) * s.P(1, 1) - s.P(0, 1) * s.P(1, 0);
    const double nees = (s.P(1, 1) * e(0) * e(0) - 2.0 * s.P(0, 1) * e(0) * e(1) + s.P(0, 0) * e(1) * e(1)) / det;
    if (k > 0) {
      sum_b2 += e(0) * e(0);
      sum_d2 += e(1) * e(1);
      sum_nees += nees;
      r.max_abs_bias_m = std::max(r.max_abs_bias_m, std::abs(e(0)));
    }
    if (nees_sum) (*nees_sum)[k] += nees;
    if (fs.record_timeseries) {
      ts.t_s.push_back(plan.step_s * static_cast<double>(k));
      ts.bias_error_m.push_back(e(0));
      ts.drift_error_mps.push_back(e(1));
      ts.bias_3sigma_m.push_back(3.0 * std::sqrt(s.P(0, 0)));
      ts.drift_3sigma_mps.push_back(3.0 * std::sqrt(s.P(1, 1)));
      ts.nees.push_back(nees);
      ts.satellites_used.push_back(used);
    }
  }
  const double count = static_cast<double>(std::max<std::size_t>(n, 1));
  r.rms_bias_m = std::sqrt(sum_b2 / count);
  r.rms_drift_mps = std::sqrt(sum_d2 / count);
  r.mean_nees = sum_nees / count;
  r.lunar_uere_m = lunarUere_m(r.rms_bias_m, fs.uere);
  return r;
}

}  // namespace

void FilterSettings::validate() const {
  std::vector<InputError> p;
  const std::string f = "filter settings";
  if (m < 1) p.emplace_back(f, 0, "m", "an integer m >= 1 (T_meas = m T_pred)", "got " + std::to_string(m));
  if (!std::isfinite(initial_bias_sigma_m) || initial_bias_sigma_m <= 0.0)
    p.emplace_back(f, 0, "initial_bias_sigma_m", "a finite number > 0", "got " + std::to_string(initial_bias_sigma_m));
  if (!std::isfinite(initial_drift_sigma_mps) || initial_drift_sigma_mps <= 0.0)
    p.emplace_back(f, 0, "initial_drift_sigma_mps", "a finite number > 0", "got " + std::to_string(initial_drift_sigma_mps));
  for (auto [name, v] : {std::pair{"uere.group_delay_sigma_m", uere.group_delay_sigma_m},
                         std::pair{"uere.ephemeris_sigma_m", uere.ephemeris_sigma_m},
                         std::pair{"uere.receiver_sigma_m", uere.receiver_sigma_m}})
    if (!std::isfinite(v) || v < 0.0) p.emplace_back(f, 0, name, "a finite number >= 0", "got " + std::to_string(v));
  if (!p.empty()) throw InputError::combine(p);
}

Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  double sum = 0.0;
  s.min = s.max = v[0];
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

RunResult runFilter(const TrackingPlan& plan, const ClockModel& clock, const MeasurementSettings& ms,
                    const FilterSettings& fs, std::uint64_t seed) {
  return runImpl(plan, clock, ms, fs, seed, nullptr);
}

MonteCarloResult monteCarlo(const TrackingPlan& plan, const ClockModel& clock, const MeasurementSettings& ms,
                            const FilterSettings& fs, std::uint64_t seed, std::size_t runs) {
  MonteCarloResult mc;
  mc.nees_mean.assign(plan.n_steps + 1, 0.0);
  std::vector<double> b, d, u;
  for (std::size_t i = 0; i < runs; ++i) {
    FilterSettings fi = fs;
    fi.record_timeseries = fs.record_timeseries && i == 0;
    mc.runs.push_back(runImpl(plan, clock, ms, fi, seed + i, &mc.nees_mean));
    b.push_back(mc.runs.back().rms_bias_m);
    d.push_back(mc.runs.back().rms_drift_mps);
    u.push_back(mc.runs.back().lunar_uere_m);
  }
  for (double& x : mc.nees_mean) x /= static_cast<double>(std::max<std::size_t>(runs, 1));
  mc.rms_bias_m = spread(b);
  mc.rms_drift_mps = spread(d);
  mc.lunar_uere_m = spread(u);
  return mc;
}

}  // namespace lnss::timing
