#include "lnss/navigation/nav_run.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <tbb/parallel_for.h>

#include "lnss/core/error.hpp"
#include "lnss/core/statistics.hpp"
#include "lnss/core/random.hpp"
#include "lnss/timing/error_model.hpp"

namespace lnss::navigation {
namespace {

std::mt19937_64 streamRng(std::uint64_t seed, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), stream, 0x6e6176u};
  return std::mt19937_64(seq);
}

// The errors of one run after the settling time, kept for pooling.
struct Pool {
  std::vector<double> pos_norm;
  double s_pos2 = 0, s_vel2 = 0, s_bias2 = 0, s_along2 = 0, s_across2 = 0, s_nees = 0;
  std::size_t n = 0;
};

void finishFigures(const Pool& p, std::vector<double> norms, double& rms_pos, double& rms_vel, double& rms_bias,
                   double& rms_along, double& rms_across, double& p68, double& p95, double& p997, double& nees) {
  const double n = static_cast<double>(std::max<std::size_t>(p.n, 1));
  rms_pos = std::sqrt(p.s_pos2 / n);
  rms_vel = std::sqrt(p.s_vel2 / n);
  rms_bias = std::sqrt(p.s_bias2 / n);
  rms_along = std::sqrt(p.s_along2 / n);
  rms_across = std::sqrt(p.s_across2 / n);
  nees = p.s_nees / n;
  p68 = percentile(norms, 0.6827);
  p95 = percentile(norms, 0.9545);
  p997 = percentile(norms, 0.9973);
}

NavRunResult runOne(const NavPlan& plan, const NavDynamics& dyn, const NavSettings& s, std::uint64_t seed, Pool& pool) {
  const timing::ErrorModel& em = s.measurement.errors;
  timing::MeasurementSettings ms = s.measurement;
  ms.eph_sigma_m = 0.0;  // the LNSS position is estimated, not aided
  ms.eph_velocity_sigma_mps = 0.0;
  const bool gps_gm = em.gps_range_m.enabled(), gal_gm = em.galileo_range_m.enabled(), ggto = em.ggto_m.enabled();
  const bool consider = em.handling == timing::CorrelatedHandling::Consider;
  timing::ConsiderLayout layout;
  if (consider) {
    layout.gps_range_m = em.gps_range_m;
    layout.galileo_range_m = em.galileo_range_m;
    layout.ggto_m = em.ggto_m;
  }
  const double sis2 = ms.sis_range_sigma_m * ms.sis_range_sigma_m;
  const std::size_t n = plan.n_steps;

  // The truth: the clock (its own stream), the initial estimate, the broadcast errors.
  std::mt19937_64 init_rng = streamRng(seed, 1), noise_rng = streamRng(seed, 2), error_rng = streamRng(seed, 4);
  std::normal_distribution<double> g01(0.0, 1.0);
  NavMat P0 = NavMat::Zero();
  for (int a = 0; a < 3; ++a) {
    P0(a, a) = s.initial_position_sigma_m * s.initial_position_sigma_m;
    P0(3 + a, 3 + a) = s.initial_velocity_sigma_mps * s.initial_velocity_sigma_mps;
  }
  P0(kBias, kBias) = s.initial_bias_sigma_m * s.initial_bias_sigma_m;
  P0(kDrift, kDrift) = s.initial_drift_sigma_mps * s.initial_drift_sigma_mps;
  const Eigen::Vector2d clock0(s.initial_bias_sigma_m * g01(init_rng), s.initial_drift_sigma_mps * g01(init_rng));
  const timing::ClockTruth clock =
      s.truth == timing::TruthModel::Paper
          ? timing::paperTruth(s.clock, plan.step_s, n, clock0(0))
          : timing::stochasticTruth(s.clock, plan.step_s, n, seed ^ 0x9e3779b97f4a7c15ull, clock0, false);
  NavVec x0;
  x0.head<3>() = plan.truth[0].position_m;
  x0.segment<3>(3) = plan.truth[0].velocity_mps;
  for (int a = 0; a < 3; ++a) {
    x0(a) += s.initial_position_sigma_m * g01(init_rng);
    x0(3 + a) += s.initial_velocity_sigma_mps * g01(init_rng);
  }
  x0(kBias) = 0.0;   // the truth's clock state was drawn from N(0, P0)
  x0(kDrift) = 0.0;
  NavState st = NavState::initial(plan.start, plan.t0_s, x0, P0, layout);

  ZigguratNormal unit;
  std::array<timing::GaussMarkovSampler, timing::kGpsConsiderColumns + 1> gps_err;
  std::array<timing::GaussMarkovSampler, timing::kGalileoConsiderColumns + 1> gal_err;
  for (auto& g : gps_err) g = timing::GaussMarkovSampler(em.gps_range_m);
  for (auto& g : gal_err) g = timing::GaussMarkovSampler(em.galileo_range_m);
  timing::GaussMarkovSampler ggto_err(em.ggto_m);

  NavRunResult r;
  r.seed = seed;
  NavSeries& ts = r.series;
  if (s.record_timeseries) ts.t_s.reserve(n + 1);
  std::vector<NavMeasurement> z;
  double sum_nis = 0.0;
  long long nis_dof = 0;
  int diverging = 0;
  const auto m = static_cast<std::size_t>(s.m);
  for (std::size_t k = 0; k <= n; ++k) {
    if (k > 0) st = predict(std::move(st), dyn, layout, plan.step_s);
    const PosVel& tru = plan.truth[k];
    const double b_true = clock.bias_m[k], d_true = clock.drift_mps[k];
    int used = 0;
    if (k % m == 0 && plan.visibleAt(k) > 0) {
      const double t_s = plan.step_s * static_cast<double>(k);
      const double e_ggto = ggto ? ggto_err.at(t_s, error_rng, unit) : 0.0;
      z.clear();
      for (std::size_t i = plan.offsets[k]; i < plan.offsets[k + 1]; ++i) {
        const NavLine& line = plan.lines[i];
        NavMeasurement q;
        q.transmitter_m = line.transmitter_m;
        q.transmitter_mps = line.transmitter_mps;
        q.prn = line.prn;
        q.galileo = line.system == gnss::GnssSystem::Galileo;
        const timing::ClockMeasurement mc = timing::measurementCovariance(ms, line.cn0_dbhz, line.system);
        const bool gm = q.galileo ? gal_gm : gps_gm;
        const double dll2 = mc.pr_variance_m2 - sis2;
        const double white_truth = dll2 + (gm ? 0.0 : sis2);
        const timing::GaussMarkov& g = q.galileo ? em.galileo_range_m : em.gps_range_m;
        q.pr_variance_m2 = white_truth + (gm && !consider ? g.sigma * g.sigma : 0.0) + (q.galileo && ggto && !consider ? em.ggto_m.sigma * em.ggto_m.sigma : 0.0);
        const Eigen::Vector3d d = line.transmitter_m - tru.position_m;
        const double rho = d.norm();
        const Eigen::Vector3d u = d / rho;
        double pr = rho + b_true + std::sqrt(white_truth) * unit(noise_rng);
        if (gm) pr += (q.galileo ? gal_err[q.prn] : gps_err[q.prn]).at(t_s, error_rng, unit);
        if (q.galileo) pr += e_ggto;
        q.pseudorange_m = pr;
        if (ms.use_range_rate) {
          q.has_rate = true;
          q.rate_variance_m2ps2 = mc.rate_variance_m2ps2;
          q.range_rate_mps = u.dot(line.transmitter_mps - tru.velocity_mps) + d_true +
                             std::sqrt(mc.rate_variance_m2ps2) * unit(noise_rng);
        }
        z.push_back(q);
      }
      NavUpdateStats us;
      st = update(std::move(st), layout, z, &us);
      sum_nis += us.nis;
      nis_dof += us.dof;
      ++r.updates;
      r.measurements += z.size();
      used = static_cast<int>(z.size());
    }
    NavVec e = st.x;
    e.head<3>() -= tru.position_m;
    e.segment<3>(3) -= tru.velocity_mps;
    e(kBias) -= b_true;
    e(kDrift) -= d_true;
    const Eigen::LLT<NavMat> llt(st.P);
    const double nees = e.dot(llt.solve(e));
    diverging = nees > s.nees_limit ? diverging + 1 : 0;
    if (diverging >= s.diverge_steps)
      throw NumericalError("the navigation filter diverged: NEES above " + std::to_string(s.nees_limit) + " for " +
                           std::to_string(s.diverge_steps) + " steps, up to " +
                           (plan.start + Duration::seconds(plan.step_s * static_cast<double>(k))).toIso8601(TimeScale::UTC, 3) +
                           " UTC (seed " + std::to_string(seed) + ")");
    const Eigen::Vector3d dr = e.head<3>();
    const double along = dr.dot(plan.earth_direction[k]);
    const double t = plan.step_s * static_cast<double>(k);
    if (t >= s.settle_s) {
      const double p2 = dr.squaredNorm();
      pool.pos_norm.push_back(std::sqrt(p2));
      pool.s_pos2 += p2;
      pool.s_vel2 += e.segment<3>(3).squaredNorm();
      pool.s_bias2 += e(kBias) * e(kBias);
      pool.s_along2 += along * along;
      pool.s_across2 += std::max(0.0, p2 - along * along);
      pool.s_nees += nees;
      ++pool.n;
    }
    if (s.record_timeseries) {
      ts.t_s.push_back(t);
      ts.position_error_m.push_back({dr(0), dr(1), dr(2)});
      ts.position_3sigma_m.push_back(3.0 * std::sqrt(st.P.topLeftCorner<3, 3>().trace()));
      ts.velocity_error_mps.push_back(e.segment<3>(3).norm());
      ts.velocity_3sigma_mps.push_back(3.0 * std::sqrt(st.P.block<3, 3>(3, 3).trace()));
      ts.bias_error_m.push_back(e(kBias));
      ts.bias_3sigma_m.push_back(3.0 * std::sqrt(st.P(kBias, kBias)));
      ts.along_earth_m.push_back(along);
      ts.nees.push_back(nees);
      ts.measurements.push_back(used);
      ts.estimate_rv.push_back({st.x(0), st.x(1), st.x(2), st.x(3), st.x(4), st.x(5)});
      std::array<double, 21> lower{};
      for (int i = 0, n = 0; i < 6; ++i)
        for (int j = 0; j <= i; ++j) lower[static_cast<std::size_t>(n++)] = st.P(i, j);
      ts.covariance_rv.push_back(lower);
    }
  }
  finishFigures(pool, pool.pos_norm, r.rms_position_m, r.rms_velocity_mps, r.rms_clock_bias_m, r.rms_along_earth_m,
                r.rms_across_earth_m, r.position_p68_m, r.position_p95_m, r.position_p997_m, r.mean_nees);
  r.mean_nis = nis_dof > 0 ? sum_nis / static_cast<double>(nis_dof) : 0.0;
  return r;
}

}  // namespace

timing::ErrorModel navigationErrorModel(timing::ErrorModel e) {
  e.lnss_position_m = {};
  e.relativity = timing::RelativityHandling::NotSimulated;
  return e;
}

void NavSettings::validate() const {
  std::vector<InputError> p;
  const std::string f = "navigation settings";
  if (m < 1) p.emplace_back(f, 0, "m", "an integer >= 1", "got " + std::to_string(m));
  for (auto [name, v] : {std::pair{"initial_position_sigma_m", initial_position_sigma_m},
                         std::pair{"initial_velocity_sigma_mps", initial_velocity_sigma_mps},
                         std::pair{"initial_bias_sigma_m", initial_bias_sigma_m},
                         std::pair{"initial_drift_sigma_mps", initial_drift_sigma_mps},
                         std::pair{"nees_limit", nees_limit}})
    if (!(v > 0.0) || !std::isfinite(v)) p.emplace_back(f, 0, name, "a finite number > 0", "got " + std::to_string(v));
  if (!(settle_s >= 0.0) || !std::isfinite(settle_s)) p.emplace_back(f, 0, "settle_s", "a finite time >= 0 s");
  if (diverge_steps < 1) p.emplace_back(f, 0, "diverge_steps", "an integer >= 1");
  if (measurement.errors.lnss_position_m.enabled())
    p.emplace_back(f, 0, "error_model.lnss_position", "no LNSS ephemeris error: the navigation filter estimates the position",
                   "it is enabled");
  try {
    measurement.validate();
  } catch (const InputError& e) {
    p.push_back(e);
  }
  if (!p.empty()) throw InputError::combine(p);
}

NavRunResult runNavigation(const NavPlan& plan, const NavDynamics& dyn, const NavSettings& s, std::uint64_t seed) {
  s.validate();
  if (plan.truth.size() != plan.n_steps + 1 || plan.offsets.size() != plan.n_steps + 2 ||
      plan.earth_direction.size() != plan.n_steps + 1)
    throw InputError("navigation plan", 0, "truth", "one true state and Earth direction per epoch");
  const double span_s = plan.step_s * static_cast<double>(plan.n_steps);
  if (!(s.settle_s < span_s))
    throw InputError("navigation settings", 0, "settle_s",
                     "a settling time shorter than the span (" + std::to_string(span_s) + " s): the figures are after it",
                     "got " + std::to_string(s.settle_s) + " s");
  Pool pool;
  return runOne(plan, dyn, s, seed, pool);
}

NavMonteCarlo navigationMonteCarlo(const NavPlan& plan, const NavDynamics& dyn, const NavSettings& s, std::uint64_t seed,
                                   int runs) {
  s.validate();
  if (runs < 1) throw InputError("navigation settings", 0, "runs", "at least one run");
  NavMonteCarlo mc;
  mc.runs.resize(static_cast<std::size_t>(runs));
  tbb::parallel_for(0, runs, [&](int i) {
    NavSettings si = s;
    si.record_timeseries = s.record_timeseries && i == 0;
    mc.runs[static_cast<std::size_t>(i)] = runNavigation(plan, dyn, si, seed + static_cast<std::uint64_t>(i));
  });
  // Pooled RMS: the mean of the runs' mean squares (equal weights: every run has the same steps).
  double s_pos = 0, s_vel = 0, s_bias = 0, s_along = 0, s_across = 0, s_nees = 0, s_nis = 0;
  std::vector<double> p68, p95, p997;
  for (const NavRunResult& r : mc.runs) {
    s_pos += r.rms_position_m * r.rms_position_m;
    s_vel += r.rms_velocity_mps * r.rms_velocity_mps;
    s_bias += r.rms_clock_bias_m * r.rms_clock_bias_m;
    s_along += r.rms_along_earth_m * r.rms_along_earth_m;
    s_across += r.rms_across_earth_m * r.rms_across_earth_m;
    s_nees += r.mean_nees;
    s_nis += r.mean_nis;
    p68.push_back(r.position_p68_m);
    p95.push_back(r.position_p95_m);
    p997.push_back(r.position_p997_m);
  }
  const double nr = static_cast<double>(runs);
  mc.rms_position_m = std::sqrt(s_pos / nr);
  mc.rms_velocity_mps = std::sqrt(s_vel / nr);
  mc.rms_clock_bias_m = std::sqrt(s_bias / nr);
  mc.rms_along_earth_m = std::sqrt(s_along / nr);
  mc.rms_across_earth_m = std::sqrt(s_across / nr);
  mc.mean_nees = s_nees / nr;
  mc.mean_nis = s_nis / nr;
  // Percentiles: the median over runs of each run's percentile.
  mc.position_p68_m = percentile(p68, 0.5);
  mc.position_p95_m = percentile(p95, 0.5);
  mc.position_p997_m = percentile(p997, 0.5);
  return mc;
}

ModelMismatch modelMismatch(const NavPlan& plan, const orbit::ForceModel& filter_model) {
  ModelMismatch out;
  const std::size_t n = plan.truth.size();
  if (n < 9) return out;
  const double h = plan.step_s;
  std::vector<Eigen::Vector3d> d(n - 4);
  double s2 = 0.0;
  for (std::size_t k = 2; k + 2 < n; ++k) {
    const auto r = [&](std::size_t i) -> const Eigen::Vector3d& { return plan.truth[i].position_m; };
    const Eigen::Vector3d a_true = (-r(k - 2) + 16.0 * r(k - 1) - 30.0 * r(k) + 16.0 * r(k + 1) - r(k + 2)) / (12.0 * h * h);
    const Eigen::Vector3d a_model =
        filter_model.acceleration(plan.t0_s + h * static_cast<double>(k), plan.truth[k].position_m, plan.truth[k].velocity_mps);
    d[k - 2] = a_true - a_model;
    s2 += d[k - 2].squaredNorm();
  }
  const double N = static_cast<double>(d.size());
  out.sigma_mps2 = std::sqrt(s2 / (3.0 * N));
  // 1/e correlation time of the axis-pooled autocorrelation (lags up to a quarter of the span).
  double lag_tau = 0.0;
  for (std::size_t lag = 1; lag < d.size() / 4; ++lag) {
    double c = 0.0;
    for (std::size_t k = 0; k + lag < d.size(); ++k) c += d[k].dot(d[k + lag]);
    c /= static_cast<double>(d.size() - lag) * 3.0 * out.sigma_mps2 * out.sigma_mps2;
    if (c < std::exp(-1.0)) {
      lag_tau = static_cast<double>(lag) * h;
      break;
    }
  }
  out.tau_s = lag_tau > 0.0 ? lag_tau : static_cast<double>(d.size() / 4) * h;
  out.q_m2ps3 = 2.0 * out.sigma_mps2 * out.sigma_mps2 * out.tau_s;
  return out;
}

}  // namespace lnss::navigation
