#include "lnss/orbit/propagator.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>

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
    const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    if (!std::isfinite(r2) || !std::isfinite(x[3] + x[4] + x[5])) {
      throw NumericalError("numerical propagation: non-finite state at " + utcAt(*m_->t0, t));
    }
    if (r2 < kImpactRadius_m * kImpactRadius_m) {
      throw NumericalError("numerical propagation: impact on the Moon (r = " +
                           std::to_string(std::sqrt(r2) / 1e3) + " km < " +
                           std::to_string(kImpactRadius_m / 1e3) + " km) at " + utcAt(*m_->t0, t));
    }
    return res;
  }

 private:
  ControlledStepper inner_;
  Monitor* m_;
};

}  // namespace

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
  if (!e.empty()) throw InputError::combine(e);
}

NumericalPropagator::NumericalPropagator(const ForceModel& force_model, PropagatorSettings settings)
    : force_(&force_model), settings_(settings) {
  settings_.validate();
}

PropagationStatistics NumericalPropagator::run(std::vector<double>& times_s, const PosVel& x0,
                                               std::vector<StateVector>* out,
                                               PosVel* final_state) const {
  Monitor monitor;
  monitor.t0 = &force_->referenceEpoch();
  const double T = settings_.time_scale_s;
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
  const double dt0 = dir * std::min(settings_.initial_step_s, std::max(std::abs(span), 1e-9));
  MonitoredStepper stepper(
      // odeint (1.74) resets a too-large step to max_dt itself, sign included: pass it signed.
      odeint::make_controlled(settings_.abs_tol_m, settings_.rel_tol, dir * settings_.max_step_s, BaseStepper()),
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
  res.stats = run(times_s, x0, &res.samples, nullptr);
  return res;
}

PosVel NumericalPropagator::propagateTo(const PosVel& x, double t_start_s, double t_end_s,
                                        PropagationStatistics* stats) const {
  if (t_start_s == t_end_s) return x;
  std::vector<double> times_s{t_start_s, t_end_s};
  PosVel final_state;
  const PropagationStatistics s = run(times_s, x, nullptr, &final_state);
  if (stats) *stats = s;
  return final_state;
}

}  // namespace lnss::orbit
