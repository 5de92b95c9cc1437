#include "lnss/orbit/cr3bp.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/orbit/kepler.hpp"

namespace lnss::orbit {

namespace odeint = boost::numeric::odeint;

namespace {

using State6 = std::array<double, 6>;
using State42 = std::array<double, 42>;  // x (6) then Phi column-major (36)

Cr3bpState toEigen(const double* a) {
  Cr3bpState x;
  for (int i = 0; i < 6; ++i) x[i] = a[i];
  return x;
}

// Second derivatives of the pseudo-potential (the lower-left block of the Jacobian).
Eigen::Matrix3d omegaHessian(double mu, const Cr3bpState& s) {
  const double x = s[0], y = s[1], z = s[2];
  const Eigen::Vector3d d1(x + mu, y, z), d2(x - 1.0 + mu, y, z);
  const double r1 = d1.norm(), r2 = d2.norm();
  const double a1 = (1.0 - mu) / (r1 * r1 * r1), a2 = mu / (r2 * r2 * r2);
  const double b1 = 3.0 * (1.0 - mu) / std::pow(r1, 5), b2 = 3.0 * mu / std::pow(r2, 5);
  Eigen::Matrix3d H = -(a1 + a2) * Eigen::Matrix3d::Identity() + b1 * d1 * d1.transpose() +
                      b2 * d2 * d2.transpose();
  H(0, 0) += 1.0;
  H(1, 1) += 1.0;
  return H;
}

struct Cr3bpOde {
  double mu;
  void operator()(const State6& s, State6& ds, double /*t*/) const {
    const Cr3bpState d = cr3bpDerivative(mu, toEigen(s.data()));
    for (int i = 0; i < 6; ++i) ds[i] = d[i];
  }
};

struct Cr3bpStmOde {
  double mu;
  void operator()(const State42& s, State42& ds, double /*t*/) const {
    const Cr3bpState x = toEigen(s.data());
    const Cr3bpState d = cr3bpDerivative(mu, x);
    for (int i = 0; i < 6; ++i) ds[i] = d[i];
    const Cr3bpMatrix A = cr3bpJacobian(mu, x);
    Eigen::Map<const Cr3bpMatrix> Phi(s.data() + 6);
    Eigen::Map<Cr3bpMatrix> dPhi(ds.data() + 6);
    dPhi.noalias() = A * Phi;
  }
};

template <class S, class Ode>
void integrateTo(const Ode& ode, S& s, double t0, double t1, const Cr3bpTolerances& tol) {
  if (t1 == t0) return;
  auto stepper = odeint::make_controlled<odeint::runge_kutta_fehlberg78<S>>(tol.absolute,
                                                                           tol.relative);
  const double dt0 = (t1 > t0 ? 1.0 : -1.0) * std::min(1e-3, std::abs(t1 - t0));
  odeint::integrate_adaptive(stepper, ode, s, t0, t1, dt0);
}

State42 packWithIdentity(const Cr3bpState& x0) {
  State42 s{};
  for (int i = 0; i < 6; ++i) s[i] = x0[i];
  for (int i = 0; i < 6; ++i) s[6 + i * 6 + i] = 1.0;
  return s;
}

Cr3bpStmState unpack(const State42& s, double t) {
  Cr3bpStmState r;
  r.state = toEigen(s.data());
  r.stm = Eigen::Map<const Cr3bpMatrix>(s.data() + 6);
  r.time_nd = t;
  return r;
}

double moonDistance_nd(double mu, const Cr3bpState& x) {
  return Eigen::Vector3d(x[0] - 1.0 + mu, x[1], x[2]).norm();
}

HaloOrbit finishHalo(const Cr3bpSystem& sys, const Cr3bpState& start, const Cr3bpStmState& half,
                     int iterations) {
  HaloOrbit h;
  const double r_start = moonDistance_nd(sys.mu, start);
  const double r_half = moonDistance_nd(sys.mu, half.state);
  h.apolune_nd = r_start >= r_half ? start : half.state;
  h.perilune_nd = r_start >= r_half ? half.state : start;
  h.apolune_nd[1] = h.apolune_nd[3] = h.apolune_nd[5] = 0.0;
  h.perilune_nd[1] = h.perilune_nd[3] = h.perilune_nd[5] = 0.0;
  h.period_nd = 2.0 * half.time_nd;
  h.perilune_radius_m = std::min(r_start, r_half) * sys.length_m;
  h.apolune_radius_m = std::max(r_start, r_half) * sys.length_m;
  h.jacobi_nd = jacobiConstant(sys.mu, start);
  h.iterations = iterations;
  return h;
}

// The half-period crossing from an x-z crossing state; tau_min skips the start itself.
Cr3bpStmState halfPeriod(double mu, const Cr3bpState& x0) {
  return propagateCr3bpToXzCrossing(mu, x0, 0.2, 10.0);
}

}  // namespace

Cr3bpSystem Cr3bpSystem::fromGm(double gm1, double gm2, double length_m) {
  if (!(gm1 > 0.0) || !(gm2 > 0.0) || !(gm2 <= gm1) || !(length_m > 0.0)) {
    throw InputError("", 0, "cr3bp", "0 < GM_secondary <= GM_primary and a positive distance",
                     "got GM " + std::to_string(gm1) + ", " + std::to_string(gm2) +
                         ", distance " + std::to_string(length_m));
  }
  const double gm = gm1 + gm2;
  return {gm2 / gm, length_m, std::sqrt(length_m * length_m * length_m / gm)};
}

Cr3bpSystem Cr3bpSystem::earthMoon() {
  return fromGm(constants::kEarthGm_m3ps2, constants::kMoonGm_m3ps2, 384400.0e3);
}

Cr3bpState cr3bpDerivative(double mu, const Cr3bpState& s) {
  const double x = s[0], y = s[1], z = s[2];
  const double r1 = std::sqrt((x + mu) * (x + mu) + y * y + z * z);
  const double r2 = std::sqrt((x - 1.0 + mu) * (x - 1.0 + mu) + y * y + z * z);
  const double c1 = (1.0 - mu) / (r1 * r1 * r1), c2 = mu / (r2 * r2 * r2);
  Cr3bpState d;
  d[0] = s[3];
  d[1] = s[4];
  d[2] = s[5];
  d[3] = 2.0 * s[4] + x - c1 * (x + mu) - c2 * (x - 1.0 + mu);
  d[4] = -2.0 * s[3] + y - c1 * y - c2 * y;
  d[5] = -c1 * z - c2 * z;
  return d;
}

Cr3bpMatrix cr3bpJacobian(double mu, const Cr3bpState& x) {
  Cr3bpMatrix A = Cr3bpMatrix::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(3, 0) = omegaHessian(mu, x);
  A(3, 4) = 2.0;
  A(4, 3) = -2.0;
  return A;
}

double jacobiConstant(double mu, const Cr3bpState& s) {
  const double x = s[0], y = s[1], z = s[2];
  const double r1 = std::sqrt((x + mu) * (x + mu) + y * y + z * z);
  const double r2 = std::sqrt((x - 1.0 + mu) * (x - 1.0 + mu) + y * y + z * z);
  const double omega = 0.5 * (x * x + y * y) + (1.0 - mu) / r1 + mu / r2;
  return 2.0 * omega - s.tail<3>().squaredNorm();
}

double l2X_nd(double mu) {
  // f(x) = dOmega/dx on the axis beyond the Moon: x - (1-mu)/(x+mu)^2 - mu/(x-1+mu)^2.
  double x = 1.0 - mu + std::cbrt(mu / 3.0);  // Hill-sphere start
  for (int it = 0; it < 100; ++it) {
    const double a = x + mu, b = x - 1.0 + mu;
    const double f = x - (1.0 - mu) / (a * a) - mu / (b * b);
    const double df = 1.0 + 2.0 * (1.0 - mu) / (a * a * a) + 2.0 * mu / (b * b * b);
    const double dx = f / df;
    x -= dx;
    if (std::abs(dx) < 1e-15) return x;
  }
  throw NumericalError("l2X_nd: Newton iteration did not converge for mu = " +
                       std::to_string(mu));
}

Cr3bpState propagateCr3bp(double mu, const Cr3bpState& x0, double tau_nd,
                          const Cr3bpTolerances& tol) {
  State6 s;
  for (int i = 0; i < 6; ++i) s[i] = x0[i];
  integrateTo(Cr3bpOde{mu}, s, 0.0, tau_nd, tol);
  return toEigen(s.data());
}

Cr3bpStmState propagateCr3bpWithStm(double mu, const Cr3bpState& x0, double tau_nd,
                                    const Cr3bpTolerances& tol) {
  State42 s = packWithIdentity(x0);
  integrateTo(Cr3bpStmOde{mu}, s, 0.0, tau_nd, tol);
  return unpack(s, tau_nd);
}

Cr3bpStmState propagateCr3bpToXzCrossing(double mu, const Cr3bpState& x0, double tau_min_nd,
                                         double tau_max_nd, const Cr3bpTolerances& tol) {
  const Cr3bpStmOde ode{mu};
  State42 s = packWithIdentity(x0);
  integrateTo(ode, s, 0.0, tau_min_nd, tol);
  double t = tau_min_nd, dt = 1e-3;
  auto stepper = odeint::make_controlled<odeint::runge_kutta_fehlberg78<State42>>(tol.absolute,
                                                                                 tol.relative);
  while (t < tau_max_nd) {
    const State42 before = s;
    const double t_before = t;
    if (stepper.try_step(ode, s, t, dt) == odeint::fail) continue;  // dt was shrunk
    if ((before[1] < 0.0) == (s[1] < 0.0) && s[1] != 0.0) continue;
    // Sign change in (t_before, t]: Newton on y(t) from the step start, y' = ydot.
    double h = t - t_before;
    State42 c = before;
    for (int it = 0; it < 20; ++it) {
      c = before;
      integrateTo(ode, c, t_before, t_before + h, tol);
      const double dh = c[1] / c[4];
      h -= dh;
      if (std::abs(dh) < 1e-14) {
        c = before;
        integrateTo(ode, c, t_before, t_before + h, tol);
        return unpack(c, t_before + h);
      }
    }
    throw NumericalError("propagateCr3bpToXzCrossing: the crossing refinement did not converge");
  }
  throw NumericalError("propagateCr3bpToXzCrossing: no x-z plane crossing before tau = " +
                       std::to_string(tau_max_nd));
}

std::vector<Cr3bpState> sampleCr3bp(double mu, const Cr3bpState& x0,
                                    const std::vector<double>& times_nd,
                                    const Cr3bpTolerances& tol) {
  std::vector<Cr3bpState> out;
  out.reserve(times_nd.size());
  State6 s;
  for (int i = 0; i < 6; ++i) s[i] = x0[i];
  double t = 0.0;
  for (double ti : times_nd) {
    integrateTo(Cr3bpOde{mu}, s, t, ti, tol);
    t = ti;
    out.push_back(toEigen(s.data()));
  }
  return out;
}

HaloOrbit correctHaloFixedZ(const Cr3bpSystem& sys, const Cr3bpState& guess) {
  Cr3bpState x0 = Cr3bpState::Zero();
  x0[0] = guess[0];
  x0[2] = guess[2];
  x0[4] = guess[4];
  for (int it = 1; it <= 50; ++it) {
    const Cr3bpStmState half = halfPeriod(sys.mu, x0);
    const Cr3bpState& xf = half.state;
    const Cr3bpState df = cr3bpDerivative(sys.mu, xf);
    if (std::abs(xf[3]) < 1e-12 && std::abs(xf[5]) < 1e-12) return finishHalo(sys, x0, half, it);
    // Howell (1984): [dxdot; dzdot] = (Phi_{(3,5),(0,4)} - f_{(3,5)} Phi_{1,(0,4)} / ydot) [dx0; dydot0]
    Eigen::Matrix2d J;
    const int rows[2] = {3, 5}, cols[2] = {0, 4};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        J(i, j) = half.stm(rows[i], cols[j]) - df[rows[i]] * half.stm(1, cols[j]) / xf[4];
      }
    }
    const Eigen::Vector2d delta = J.partialPivLu().solve(-Eigen::Vector2d(xf[3], xf[5]));
    x0[0] += delta[0];
    x0[4] += delta[1];
    if (!x0.allFinite()) break;
  }
  throw NumericalError("correctHaloFixedZ: no convergence in 50 iterations");
}

HaloOrbit continueL2HaloToPerilune(const Cr3bpSystem& sys, HaloFamily family,
                                   double perilune_radius_m) {
  if (!(perilune_radius_m >= 1800e3 && perilune_radius_m <= 20000e3)) {
    throw InputError("", 0, "perilune_radius_m",
                     "1800 km to 20000 km (the NRHO part of the L2 halo family)",
                     "got " + std::to_string(perilune_radius_m) + " m");
  }
  Cr3bpState seed = Cr3bpState::Zero();
  seed[0] = 1.0221;
  seed[2] = -0.1821;
  seed[4] = -0.1033;
  HaloOrbit h = correctHaloFixedZ(sys, seed);
  const double max_step_m = 100e3;
  while (std::abs(h.perilune_radius_m - perilune_radius_m) > 1e-3) {
    const double diff = perilune_radius_m - h.perilune_radius_m;
    const double target_m =
        std::abs(diff) > max_step_m ? h.perilune_radius_m + std::copysign(max_step_m, diff)
                                    : perilune_radius_m;
    const double target_nd = target_m / sys.length_m;
    Cr3bpState x0 = h.apolune_nd;
    bool converged = false;
    for (int it = 1; it <= 30 && !converged; ++it) {
      const Cr3bpStmState half = halfPeriod(sys.mu, x0);
      const Cr3bpState& xf = half.state;
      const Cr3bpState df = cr3bpDerivative(sys.mu, xf);
      const Eigen::Vector3d rho(xf[0] - 1.0 + sys.mu, xf[1], xf[2]);
      const Eigen::Vector3d F(xf[3], xf[5], rho.norm() - target_nd);
      if (std::abs(F[0]) < 1e-12 && std::abs(F[1]) < 1e-12 &&
          std::abs(F[2]) * sys.length_m < 1e-3) {
        h = finishHalo(sys, x0, half, it);
        converged = true;
        break;
      }
      // Variations w.r.t. (x0, z0, ydot0), with the crossing time eliminated through y = 0.
      Eigen::Matrix3d J;
      const int cols[3] = {0, 2, 4};
      for (int j = 0; j < 3; ++j) {
        Cr3bpState dxf;
        for (int i = 0; i < 6; ++i) {
          dxf[i] = half.stm(i, cols[j]) - df[i] * half.stm(1, cols[j]) / xf[4];
        }
        J(0, j) = dxf[3];
        J(1, j) = dxf[5];
        J(2, j) = rho.normalized().dot(dxf.head<3>());
      }
      const Eigen::Vector3d delta = J.partialPivLu().solve(-F);
      x0[0] += delta[0];
      x0[2] += delta[1];
      x0[4] += delta[2];
      if (!x0.allFinite()) break;
    }
    if (!converged) {
      throw NumericalError("continueL2HaloToPerilune: no convergence at perilune radius " +
                           std::to_string(target_m) + " m");
    }
  }
  if (family == HaloFamily::L2Northern) {
    h.apolune_nd[2] = -h.apolune_nd[2];
    h.perilune_nd[2] = -h.perilune_nd[2];
  }
  return h;
}

}  // namespace lnss::orbit
