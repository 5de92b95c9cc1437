#include "lnss/orbit/propagator.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

#include "lnss/core/constants.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/core/error.hpp"

namespace lnss::orbit {

namespace odeint = boost::numeric::odeint;

namespace {

// [x, y, z, T vx, T vy, T vz]: m, MoonInertial; velocities scaled by T = time_scale_s so that
// abs_tol_m means metres for all six components (see propagator.hpp).
using State = std::array<double, 6>;
using BaseStepper = odeint::runge_kutta_fehlberg78<State>;
using ControlledStepper = odeint::result_of::make_controlled<BaseStepper>::type;

struct Monitor {
  PropagationStatistics stats;
  double min_step_s = std::numeric_limits<double>::infinity();
  double max_step_s = 0.0;
  const Epoch* t0 = nullptr;
};

std::string utcAt(const Epoch& t0, double t_s) {
  return (t0 + Duration::seconds(t_s)).toIso8601(TimeScale::UTC, 3) + " UTC";
}

// Every accepted state: finite, and above the impact radius. vsum: any sum of the velocity
// components (non-finite iff one of them is).
void checkState(double x, double y, double z, double vsum, const Epoch& t0, double t_s) {
  const double r2 = x * x + y * y + z * z;
  if (!std::isfinite(r2) || !std::isfinite(vsum)) {
    throw NumericalError("numerical propagation: non-finite state at " + utcAt(t0, t_s));
  }
  if (r2 < kImpactRadius_m * kImpactRadius_m) {
    throw NumericalError("numerical propagation: impact on the Moon (r = " + std::to_string(std::sqrt(r2) / 1e3) +
                         " km < " + std::to_string(kImpactRadius_m / 1e3) + " km) at " + utcAt(t0, t_s));
  }
}

// Wraps odeint's controlled stepper to record accepted/rejected steps and check every accepted
// state (impact, finiteness). The stepping itself is odeint's; integrate_times drives it.
class MonitoredStepper {
 public:
  using stepper_category = odeint::controlled_stepper_tag;
  using state_type = State;
  using deriv_type = State;
  using value_type = double;
  using time_type = double;

  MonitoredStepper(ControlledStepper inner, Monitor* monitor) : inner_(std::move(inner)), m_(monitor) {}

  template <class System>
  odeint::controlled_step_result try_step(System system, State& x, double& t, double& dt) {
    const double t_before = t;
    const odeint::controlled_step_result res = inner_.try_step(system, x, t, dt);
    if (res != odeint::success) {
      ++m_->stats.rejected_steps;
      return res;
    }
    ++m_->stats.accepted_steps;
    const double h = std::abs(t - t_before);
    m_->min_step_s = std::min(m_->min_step_s, h);
    m_->max_step_s = std::max(m_->max_step_s, h);
    checkState(x[0], x[1], x[2], x[3] + x[4] + x[5], *m_->t0, t);
    return res;
  }

 private:
  ControlledStepper inner_;
  Monitor* m_;
};

// Ordinate weights of one Adams step on nodes s_i (in steps from t_n): with L_i the Lagrange
// basis, v(t+h) = v + h Σ beta_i a_i and r(t+h) = r + h v + h² Σ gamma_i a_i, beta_i = ∫₀¹ L_i,
// gamma_i = ∫₀¹ (1-s) L_i (Hairer, Nørsett & Wanner, Solving ODEs I, §III.1 and §III.10). The
// Lagrange products are expanded in long double; the tests check the method's order on a
// two-body orbit (the error falls as h^q).
struct AdamsWeights {
  std::vector<double> beta, gamma;
};

AdamsWeights adamsWeights(const std::vector<long double>& nodes) {
  AdamsWeights w;
  const std::size_t n = nodes.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<long double> poly{1.0L};  // coefficients of s^0, s^1, ...
    long double denom = 1.0L;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      std::vector<long double> next(poly.size() + 1, 0.0L);
      for (std::size_t m = 0; m < poly.size(); ++m) {
        next[m + 1] += poly[m];
        next[m] -= nodes[j] * poly[m];
      }
      poly = std::move(next);
      denom *= nodes[i] - nodes[j];
    }
    long double b = 0, g = 0;
    for (std::size_t m = 0; m < poly.size(); ++m) {
      const long double k = static_cast<long double>(m);
      b += poly[m] / (k + 1);
      g += poly[m] * (1 / (k + 1) - 1 / (k + 2));
    }
    w.beta.push_back(static_cast<double>(b / denom));
    w.gamma.push_back(static_cast<double>(g / denom));
  }
  return w;
}

// The starting values and the partial last step of the ABM: RKF7(8) at abs 1e-8 m on [r, T v],
// rel 1e-14 (propagator.hpp; over the few steps it flies, far below the ABM's own error).
PropagatorSettings tightRkf78(const PropagatorSettings& s) {
  PropagatorSettings t = s;
  t.abs_tol_m = 1e-8;
  t.rel_tol = 1e-14;
  return t;
}

// ABM steps per output step: the fewest that make the step <= max_step_s.
std::int64_t abmSubsteps(double output_step_s, double max_step_s) {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(output_step_s / max_step_s * (1 - 1e-12))));
}

void accumulate(PropagationStatistics& into, const PropagationStatistics& s) {
  into.accepted_steps += s.accepted_steps;
  into.rejected_steps += s.rejected_steps;
  into.function_evaluations += s.function_evaluations;
  into.min_step_s = std::min(into.min_step_s, s.min_step_s);
  into.max_step_s = std::max(into.max_step_s, s.max_step_s);
}

}  // namespace

const char* integratorName(Integrator i) {
  switch (i) {
    case Integrator::Rkf78: return "rkf78";
    case Integrator::Abm: return "abm";
    case Integrator::Auto: return "auto";
  }
  return "?";
}

void PropagatorSettings::validate() const {
  const char* f = "propagator settings";
  std::vector<InputError> e;
  if (!(abs_tol_m > 0 && abs_tol_m < 1e6)) e.emplace_back(f, 0, "abs_tol_m", "0 < abs_tol_m < 1e6", "got " + std::to_string(abs_tol_m));
  if (!(rel_tol >= 0 && rel_tol < 1e-2)) e.emplace_back(f, 0, "rel_tol", "0 <= rel_tol < 1e-2", "got " + std::to_string(rel_tol));
  if (!(rel_tol > 0 || abs_tol_m > 0)) e.emplace_back(f, 0, "rel_tol", "a positive tolerance");
  if (!(max_step_s > 0 && std::isfinite(max_step_s))) e.emplace_back(f, 0, "max_step_s", "> 0 s", "got " + std::to_string(max_step_s));
  if (!(time_scale_s > 0 && std::isfinite(time_scale_s)))
    e.emplace_back(f, 0, "time_scale_s", "> 0 s", "got " + std::to_string(time_scale_s));
  if (!(initial_step_s > 0 && initial_step_s <= max_step_s))
    e.emplace_back(f, 0, "initial_step_s", "0 < initial_step_s <= max_step_s", "got " + std::to_string(initial_step_s));
  if (integrator != Integrator::Rkf78 && integrator != Integrator::Abm && integrator != Integrator::Auto)
    e.emplace_back(f, 0, "integrator", "rkf78, abm or auto", "got " + std::to_string(static_cast<int>(integrator)));
  if (!(abm_step_s >= 0 && abm_step_s <= 86400.0))
    e.emplace_back(f, 0, "abm_step_s", "0 (automatic) or a step <= 86400 s", "got " + std::to_string(abm_step_s));
  if (!(abm_steps_per_radian >= 1 && abm_steps_per_radian <= 1e4))
    e.emplace_back(f, 0, "abm_steps_per_radian", "1..1e4", "got " + std::to_string(abm_steps_per_radian));
  if (!(abm_order >= 4 && abm_order <= 16))
    e.emplace_back(f, 0, "abm_order", "an order 4..16", "got " + std::to_string(abm_order));
  if (!(auto_max_eccentricity >= 0 && auto_max_eccentricity < 1))
    e.emplace_back(f, 0, "auto_max_eccentricity", "0 <= auto_max_eccentricity < 1", "got " + std::to_string(auto_max_eccentricity));
  if (!e.empty()) throw InputError::combine(e);
}

NumericalPropagator::NumericalPropagator(const ForceModel& force_model, PropagatorSettings settings)
    : force_(&force_model), settings_(settings) {
  settings_.validate();
}

Integrator integratorFor(const PropagatorSettings& s, const PosVel& x0) {
  if (s.integrator != Integrator::Auto) return s.integrator;
  return eccentricityVector(x0, constants::kMoonGm_m3ps2).norm() <= s.auto_max_eccentricity ? Integrator::Abm
                                                                                          : Integrator::Rkf78;
}

std::string integratorDescription(const PropagatorSettings& s, const PosVel& x0) {
  if (integratorFor(s, x0) == Integrator::Rkf78) return "RKF7(8) (Boost.Odeint)";
  char b[96];
  std::snprintf(b, sizeof b, "Adams-Bashforth-Moulton %d %s, h <= %.1f s, RKF7(8) start", s.abm_order,
                s.abm_pece ? "PECE" : "PEC", abmStepFor(s, x0));
  return b;
}

double abmStepFor(const PropagatorSettings& s, const PosVel& x0) {
  if (s.abm_step_s > 0) return s.abm_step_s;
  const double gm = constants::kMoonGm_m3ps2;
  const double e = eccentricityVector(x0, gm).norm();
  const double r = x0.position_m.norm(), v2 = x0.velocity_mps.squaredNorm();
  const double a = 1.0 / (2.0 / r - v2 / gm);  // vis-viva; a <= 0 for an unbound state
  // Perilune radius and speed: r_p = a (1 - e), v_p = sqrt(gm (1 + e) / r_p) (bound), else the
  // current radius and speed (no perilune ahead is guaranteed).
  double r_p = r, v_p = std::sqrt(v2);
  if (a > 0 && e < 1) {
    r_p = a * (1 - e);
    v_p = std::sqrt(gm * (1 + e) / r_p);
  }
  return r_p / v_p / s.abm_steps_per_radian;
}

PropagationStatistics NumericalPropagator::runRkf78(const PropagatorSettings& settings, std::vector<double>& times_s,
                                                    const PosVel& x0, std::vector<StateVector>* out,
                                                    PosVel* final_state) const {
  Monitor monitor;
  monitor.t0 = &force_->referenceEpoch();
  const double T = settings.time_scale_s;
  State x{x0.position_m.x(), x0.position_m.y(), x0.position_m.z(),
          T * x0.velocity_mps.x(), T * x0.velocity_mps.y(), T * x0.velocity_mps.z()};
  if (!std::isfinite(x[0] + x[1] + x[2] + x[3] + x[4] + x[5]))
    throw NumericalError("numerical propagation: non-finite initial state");
  const ForceModel& f = *force_;
  std::int64_t evaluations = 0;
  const double inv_T = 1.0 / T;
  auto system = [&f, &evaluations, T, inv_T](const State& s, State& dsdt, double t) {
    ++evaluations;
    const Eigen::Vector3d r(s[0], s[1], s[2]), v(s[3] * inv_T, s[4] * inv_T, s[5] * inv_T);
    const Eigen::Vector3d a = f.acceleration(t, r, v);
    dsdt = {v.x(), v.y(), v.z(), T * a.x(), T * a.y(), T * a.z()};
  };
  const Epoch& t0 = force_->referenceEpoch();
  auto observer = [out, &t0, inv_T](const State& s, double t) {
    if (out) {
      out->push_back(StateVector{t0 + Duration::seconds(t), FrameId::MoonInertial,
                                 PosVel{{s[0], s[1], s[2]}, {s[3] * inv_T, s[4] * inv_T, s[5] * inv_T}}});
    }
  };
  const double span = times_s.back() - times_s.front();
  const double dir = span < 0 ? -1.0 : 1.0;
  const double dt0 = dir * std::min(settings.initial_step_s, std::max(std::abs(span), 1e-9));
  MonitoredStepper stepper(
      // odeint (1.74) resets a too-large step to max_dt itself, sign included: pass it signed.
      odeint::make_controlled(settings.abs_tol_m, settings.rel_tol, dir * settings.max_step_s, BaseStepper()),
      &monitor);
  try {
    odeint::integrate_times(std::ref(stepper), system, x, times_s.begin(), times_s.end(), dt0, observer);
  } catch (const odeint::step_adjustment_error& e) {
    throw NumericalError(std::string("numerical propagation: step-size control failed (") + e.what() + ")");
  }
  PropagationStatistics s = monitor.stats;
  s.function_evaluations = evaluations;
  s.min_step_s = s.accepted_steps > 0 ? monitor.min_step_s : 0.0;
  s.max_step_s = monitor.max_step_s;
  s.mean_step_s = s.accepted_steps > 0 ? std::abs(span) / static_cast<double>(s.accepted_steps) : 0.0;
  if (final_state) *final_state = PosVel{{x[0], x[1], x[2]}, {x[3] * inv_T, x[4] * inv_T, x[5] * inv_T}};
  return s;
}

// times_s: the output grid dir * k * step_s, k < grid_points, then possibly an end off the grid.
PropagationStatistics NumericalPropagator::runAbm(const std::vector<double>& times_s, std::size_t grid_points,
                                                  double step_s, const PosVel& x0,
                                                  std::vector<StateVector>& out) const {
  const int q = settings_.abm_order;
  const bool pece = settings_.abm_pece;
  const double dir = times_s.back() < 0 ? -1.0 : 1.0;
  const std::int64_t m = abmSubsteps(step_s, abmStepFor(settings_, x0));
  const double h_abs = step_s / static_cast<double>(m), h = dir * h_abs;
  const std::int64_t n_steps = static_cast<std::int64_t>(grid_points - 1) * m;
  auto node_time = [&](std::int64_t n) {
    return n % m == 0 ? times_s[static_cast<std::size_t>(n / m)]
                      : dir * (static_cast<double>(n / m) * step_s + static_cast<double>(n % m) * h_abs);
  };
  const Epoch& t0 = force_->referenceEpoch();
  const ForceModel& f = *force_;

  // Starting values: nodes 0 .. q-1 from the tight RKF7(8).
  std::vector<double> start_times;
  for (std::int64_t n = 0; n < q; ++n) start_times.push_back(node_time(n));
  std::vector<StateVector> start;
  PropagationStatistics stats = runRkf78(tightRkf78(settings_), start_times, x0, &start, nullptr);
  std::vector<Eigen::Vector3d> hist(static_cast<std::size_t>(q));  // a_n at hist[n % q]
  for (std::int64_t n = 0; n < q; ++n) {
    const PosVel& pv = start[static_cast<std::size_t>(n)].pv;
    hist[static_cast<std::size_t>(n % q)] = f.acceleration(start_times[static_cast<std::size_t>(n)], pv.position_m, pv.velocity_mps);
    if (n % m == 0) out.push_back(start[static_cast<std::size_t>(n)]);
  }
  stats.function_evaluations += q;

  // Predictor on s = 0, -1, ..., -(q-1); corrector on s = 1, 0, ..., -(q-1).
  std::vector<long double> pn, cn{1.0L};
  for (int i = 0; i < q; ++i) {
    pn.push_back(-static_cast<long double>(i));
    cn.push_back(-static_cast<long double>(i));
  }
  const AdamsWeights P = adamsWeights(pn), C = adamsWeights(cn);
  Eigen::Vector3d r = start.back().pv.position_m, v = start.back().pv.velocity_mps;
  for (std::int64_t n = q - 1; n < n_steps; ++n) {
    Eigen::Vector3d pv_sum = Eigen::Vector3d::Zero(), pr_sum = pv_sum, cv_sum = pv_sum, cr_sum = pv_sum;
    for (int i = 0; i < q; ++i) {
      const Eigen::Vector3d& a = hist[static_cast<std::size_t>((n - i) % q)];
      pv_sum += P.beta[i] * a;
      pr_sum += P.gamma[i] * a;
      cv_sum += C.beta[i + 1] * a;
      cr_sum += C.gamma[i + 1] * a;
    }
    const double t1 = node_time(n + 1);
    const Eigen::Vector3d r_base = r + h * v;
    const Eigen::Vector3d r_p = r_base + (h * h) * pr_sum, v_p = v + h * pv_sum;
    const Eigen::Vector3d a_p = f.acceleration(t1, r_p, v_p);
    r = r_base + (h * h) * (cr_sum + C.gamma[0] * a_p);
    v = v + h * (cv_sum + C.beta[0] * a_p);
    checkState(r.x(), r.y(), r.z(), v.x() + v.y() + v.z(), t0, t1);
    hist[static_cast<std::size_t>((n + 1) % q)] = pece ? f.acceleration(t1, r, v) : a_p;
    if ((n + 1) % m == 0) out.push_back(StateVector{t0 + Duration::seconds(t1), FrameId::MoonInertial, PosVel{r, v}});
  }
  const std::int64_t abm_steps = n_steps - (q - 1);
  stats.accepted_steps += abm_steps;
  stats.function_evaluations += (pece ? 2 : 1) * abm_steps;
  stats.min_step_s = std::min(stats.min_step_s, h_abs);
  stats.max_step_s = std::max(stats.max_step_s, h_abs);

  if (times_s.size() > grid_points) {  // the end off the grid, from the last node
    std::vector<double> tail{times_s[grid_points - 1], times_s.back()};
    PropagationStatistics ts = runRkf78(tightRkf78(settings_), tail, out.back().pv, &out, nullptr);
    out.erase(out.end() - 2);  // runRkf78 observed the last node again
    accumulate(stats, ts);
  }
  stats.integrator = Integrator::Abm;
  stats.fixed_step_s = h_abs;
  stats.mean_step_s = std::abs(times_s.back()) / static_cast<double>(stats.accepted_steps);
  return stats;
}

PropagationResult NumericalPropagator::propagate(const PosVel& x0, const Duration& span,
                                                 const Duration& step) const {
  const double span_s = span.toSeconds(), step_s = std::abs(step.toSeconds());
  if (!(step_s > 0)) throw InputError("propagation request", 0, "step", "an output step > 0 s");
  const double n = std::floor(std::abs(span_s) / step_s * (1.0 + 1e-15));
  const double dir = span_s < 0 ? -1.0 : 1.0;
  std::vector<double> times_s;
  times_s.reserve(static_cast<std::size_t>(n) + 2);
  for (double k = 0; k <= n; k += 1.0) times_s.push_back(dir * k * step_s);
  if (std::abs(times_s.back() - span_s) > 1e-9) times_s.push_back(span_s);
  PropagationResult res;
  res.samples.reserve(times_s.size());
  if (times_s.size() == 1) {  // zero span
    res.samples.push_back(StateVector{force_->referenceEpoch(), FrameId::MoonInertial, x0});
    return res;
  }
  if (integratorFor(settings_, x0) == Integrator::Abm) {
    const std::size_t grid_points = static_cast<std::size_t>(n) + 1;
    const std::int64_t m = abmSubsteps(step_s, abmStepFor(settings_, x0));
    if (static_cast<std::int64_t>(grid_points - 1) * m >= 2 * static_cast<std::int64_t>(settings_.abm_order)) {
      res.stats = runAbm(times_s, grid_points, step_s, x0, res.samples);
      return res;
    }
  }
  res.stats = runRkf78(settings_, times_s, x0, &res.samples, nullptr);
  return res;
}

PosVel NumericalPropagator::propagateTo(const PosVel& x, double t_start_s, double t_end_s,
                                        PropagationStatistics* stats) const {
  if (t_start_s == t_end_s) return x;
  std::vector<double> times_s{t_start_s, t_end_s};
  PosVel final_state;
  const PropagationStatistics s = runRkf78(settings_, times_s, x, nullptr, &final_state);
  if (stats) *stats = s;
  return final_state;
}

}  // namespace lnss::orbit
