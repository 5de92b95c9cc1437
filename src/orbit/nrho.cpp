#include "lnss/orbit/nrho.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <functional>
#include <string>

#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/central_bodies.hpp"

namespace lnss::orbit {

namespace odeint = boost::numeric::odeint;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

namespace {

//! Absolute tolerance of the SI integrations [m] and [m/s] (positions are 1e6..1e8 m).
constexpr double kAbsoluteTolerance = 1e-6;

using State6 = std::array<double, 6>;
using State42 = std::array<double, 42>;  // r, v, then Phi column-major

struct PointMassOde {
  const EphemerisPointMassModel* model;
  void operator()(const State6& s, State6& ds, double t) const {
    const Vector3d r(s[0], s[1], s[2]), v(s[3], s[4], s[5]);
    const Vector3d a = model->acceleration(t, r, v);
    for (int i = 0; i < 3; ++i) {
      ds[i] = s[3 + i];
      ds[3 + i] = a[i];
    }
  }
};

struct PointMassStmOde {
  const EphemerisPointMassModel* model;
  void operator()(const State42& s, State42& ds, double t) const {
    const Vector3d r(s[0], s[1], s[2]), v(s[3], s[4], s[5]);
    const Vector3d a = model->acceleration(t, r, v);
    for (int i = 0; i < 3; ++i) {
      ds[i] = s[3 + i];
      ds[3 + i] = a[i];
    }
    const Matrix3d G = model->accelerationGradient(t, r);
    Eigen::Map<const Matrix6d> Phi(s.data() + 6);
    Eigen::Map<Matrix6d> dPhi(ds.data() + 6);
    // A = [0 I; G 0]: dPhi = [Phi_v; G Phi_r] (rows 0-2 and 3-5 of Phi).
    dPhi.topRows<3>() = Phi.bottomRows<3>();
    dPhi.bottomRows<3>().noalias() = G * Phi.topRows<3>();
  }
};

template <class S, class Ode>
void integrateSi(const Ode& ode, S& s, double t0_s, double t1_s, double rel_tol) {
  if (t1_s == t0_s) return;
  auto stepper =
      odeint::make_controlled<odeint::runge_kutta_fehlberg78<S>>(kAbsoluteTolerance, rel_tol);
  const double dt0 = (t1_s > t0_s ? 1.0 : -1.0) * std::min(60.0, std::abs(t1_s - t0_s));
  odeint::integrate_adaptive(stepper, ode, s, t0_s, t1_s, dt0);
}

State6 pack6(const Vector6d& x) {
  State6 s;
  for (int i = 0; i < 6; ++i) s[i] = x[i];
  return s;
}
Vector6d unpack6(const double* s) {
  Vector6d x;
  for (int i = 0; i < 6; ++i) x[i] = s[i];
  return x;
}
Vector6d toVec(const PosVel& pv) {
  Vector6d x;
  x << pv.position_m, pv.velocity_mps;
  return x;
}
PosVel toPv(const Vector6d& x) { return {x.head<3>(), x.tail<3>()}; }

Vector6d propagate6(const EphemerisPointMassModel& m, const Vector6d& x0, double t0_s,
                    double t1_s, double rel) {
  State6 s = pack6(x0);
  integrateSi(PointMassOde{&m}, s, t0_s, t1_s, rel);
  return unpack6(s.data());
}

void propagate42(const EphemerisPointMassModel& m, const Vector6d& x0, double t0_s, double t1_s,
                 double rel, Vector6d& xf, Matrix6d& Phi) {
  State42 s{};
  for (int i = 0; i < 6; ++i) s[i] = x0[i];
  for (int i = 0; i < 6; ++i) s[6 + 7 * i] = 1.0;
  integrateSi(PointMassStmOde{&m}, s, t0_s, t1_s, rel);
  xf = unpack6(s.data());
  Phi = Eigen::Map<const Matrix6d>(s.data() + 6);
}

Vector6d derivative(const EphemerisPointMassModel& m, const Vector6d& x, double t_s) {
  Vector6d d;
  d << x.tail<3>(), m.acceleration(t_s, x.head<3>(), x.tail<3>());
  return d;
}

// Patch points as doubles relative to the model's reference epoch (inside the solver only).
struct Patch {
  double t_s;
  Vector6d x;
};

struct Gaps {
  double position_m = 0.0;
  double velocity_mps = 0.0;
};

using SparseMatrix = Eigen::SparseMatrix<double>;

// Continuity residuals F_k = phi(X_k, t_k -> t_k+1) - X_k+1 and, if wanted, their Jacobian in
// scaled variables. Unknown order: [X_0 .. X_N-1 | t_0 .. t_N-1] (epochs only if free). The
// Jacobian is block-banded (row block k touches patches k, k+1 and their epochs): it is built
// sparse, 48 or 60 entries per row block, so its size and the solves stay linear in the span.
Eigen::VectorXd residuals(const EphemerisPointMassModel& m, const std::vector<Patch>& p,
                          double rel, const Vector6d& D, double T_s, bool free_epochs,
                          SparseMatrix* J, Gaps* gaps) {
  const int N = static_cast<int>(p.size());
  Eigen::VectorXd F(6 * (N - 1));
  std::vector<Eigen::Triplet<double>> entries;
  if (J) entries.reserve(static_cast<std::size_t>(N) * (free_epochs ? 54 : 42));
  if (gaps) *gaps = {};
  const Eigen::DiagonalMatrix<double, 6> Dm(D), Dinv(D.cwiseInverse());
  // The segments are independent: propagated in parallel (TBB), assembled in order (the result
  // does not depend on the threads).
  std::vector<Vector6d> ends(static_cast<std::size_t>(std::max(N - 1, 0)));
  std::vector<Matrix6d> stms(J ? ends.size() : 0);
  tbb::parallel_for(0, N - 1, [&](int k) {
    if (J) {
      propagate42(m, p[k].x, p[k].t_s, p[k + 1].t_s, rel, ends[k], stms[k]);
    } else {
      ends[k] = propagate6(m, p[k].x, p[k].t_s, p[k + 1].t_s, rel);
    }
  });
  for (int k = 0; k + 1 < N; ++k) {
    const Vector6d& xf = ends[k];
    const Matrix6d Phi = J ? stms[k] : Matrix6d::Zero();
    const Vector6d Fk = xf - p[k + 1].x;
    F.segment<6>(6 * k) = Dinv * Fk;
    if (gaps) {
      gaps->position_m = std::max(gaps->position_m, Fk.head<3>().norm());
      gaps->velocity_mps = std::max(gaps->velocity_mps, Fk.tail<3>().norm());
    }
    if (!J) continue;
    const Matrix6d B = Dinv * Phi * Dm;
    for (int i = 0; i < 6; ++i) {
      for (int j = 0; j < 6; ++j) entries.emplace_back(6 * k + i, 6 * k + j, B(i, j));
      entries.emplace_back(6 * k + i, 6 * (k + 1) + i, -1.0);
    }
    if (free_epochs) {
      // d phi / d t_end = f(x_f, t_end); d phi / d t_start = -Phi f(x_0, t_start).
      const Vector6d end = Dinv * derivative(m, xf, p[k + 1].t_s) * T_s;
      const Vector6d start = -(Dinv * Phi * derivative(m, p[k].x, p[k].t_s)) * T_s;
      for (int i = 0; i < 6; ++i) {
        entries.emplace_back(6 * k + i, 6 * N + k + 1, end[i]);
        entries.emplace_back(6 * k + i, 6 * N + k, start[i]);
      }
    }
  }
  if (J) {
    J->resize(6 * (N - 1), free_epochs ? 7 * N : 6 * N);
    J->setFromTriplets(entries.begin(), entries.end());
  }
  return F;
}

// The minimum-norm solution y of A y = b for a wide A of full row rank: y = A^T (A A^T)^-1 b,
// with A A^T (block-banded here) factorised by a sparse LDL^T (Eigen SimplicialLDLT, AMD
// ordering): linear in the number of patches where a dense QR or complete orthogonal
// decomposition is cubic. Falls back to the dense complete orthogonal decomposition when the
// factorisation fails (rank-deficient constraints).
Eigen::VectorXd minimumNormSolve(const SparseMatrix& A, const Eigen::VectorXd& b) {
  const SparseMatrix AAt = A * A.transpose();
  const Eigen::SimplicialLDLT<SparseMatrix> ldlt(AAt);
  if (ldlt.info() == Eigen::Success) {
    const Eigen::VectorXd w = ldlt.solve(b);
    if (ldlt.info() == Eigen::Success && w.allFinite()) return A.transpose() * w;
  }
  return Eigen::MatrixXd(A).completeOrthogonalDecomposition().solve(b);
}

std::vector<Patch> applyStep(const std::vector<Patch>& p, const Eigen::VectorXd& dz,
                             double lambda, const Vector6d& D, double T_s, bool free_epochs) {
  std::vector<Patch> q = p;
  const int N = static_cast<int>(p.size());
  for (int k = 0; k < N; ++k) {
    q[k].x += lambda * D.cwiseProduct(dz.segment<6>(6 * k));
    if (free_epochs) q[k].t_s += lambda * dz[6 * N + k] * T_s;
  }
  return q;
}

// Propagates from one patch to increasing times (all on one side of it, any direction).
void sampleFrom(const EphemerisPointMassModel& m, const Patch& p, const std::vector<double>& t_s,
                double rel, std::vector<Vector6d>& out) {
  State6 s = pack6(p.x);
  double t = p.t_s;
  for (double ti : t_s) {
    integrateSi(PointMassOde{&m}, s, t, ti, rel);
    t = ti;
    out.push_back(unpack6(s.data()));
  }
}

// Dense states over the design arc, each from the latest patch at or before it.
std::vector<Vector6d> sampleArc(const EphemerisPointMassModel& m, const std::vector<Patch>& p,
                                const std::vector<double>& t_s, double rel) {
  std::vector<Vector6d> out;
  out.reserve(t_s.size());
  std::size_t i = 0;
  // Times before the first patch: backwards from it (nearest first).
  std::vector<double> before;
  while (i < t_s.size() && t_s[i] < p.front().t_s) before.push_back(t_s[i++]);
  if (!before.empty()) {
    std::vector<double> rev(before.rbegin(), before.rend());
    std::vector<Vector6d> tmp;
    sampleFrom(m, p.front(), rev, rel, tmp);
    out.insert(out.end(), tmp.rbegin(), tmp.rend());
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double t_end = k + 1 < p.size() ? p[k + 1].t_s : INFINITY;
    std::vector<double> seg;
    while (i < t_s.size() && t_s[i] < t_end) seg.push_back(t_s[i++]);
    sampleFrom(m, p[k], seg, rel, out);
  }
  return out;
}

double apsisFunction(const Vector6d& x) { return x.head<3>().dot(x.tail<3>()); }

// Newton on g = r.v from a sample (t_s, x): returns the apsis time and state.
Patch refineApsis(const EphemerisPointMassModel& m, double t_s, const Vector6d& x, double rel) {
  double h = 0.0;
  Vector6d y = x;
  for (int it = 0; it < 30; ++it) {
    const Vector6d d = derivative(m, y, t_s + h);
    const double g = apsisFunction(y);
    const double dg = y.tail<3>().squaredNorm() + y.head<3>().dot(d.tail<3>());
    const double dh = g / dg;
    h -= dh;
    y = propagate6(m, x, t_s, t_s + h, rel);
    if (std::abs(dh) < 1e-4) break;
  }
  return {t_s + h, y};
}

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  Gaps gaps;
  double extra_residual = 0.0;  //!< max |G| of the extra constraints (scaled)
};

// Extra equality constraints G(p) = 0 beside continuity (scaled, one row each) and their rows
// of the Jacobian in the scaled unknowns; an empty function means none.
using ExtraConstraints =
    std::function<void(const std::vector<Patch>&, Eigen::VectorXd& G, Eigen::MatrixXd& C)>;

// [J; C]: the sparse continuity Jacobian with the (few, dense-stored) extra constraint rows.
SparseMatrix stackRows(const SparseMatrix& J, const Eigen::MatrixXd& C) {
  std::vector<Eigen::Triplet<double>> e;
  e.reserve(static_cast<std::size_t>(J.nonZeros()) + 8 * static_cast<std::size_t>(C.rows()));
  for (int k = 0; k < J.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(J, k); it; ++it) e.emplace_back(it.row(), it.col(), it.value());
  for (Eigen::Index i = 0; i < C.rows(); ++i)
    for (Eigen::Index j = 0; j < C.cols(); ++j)
      if (C(i, j) != 0.0) e.emplace_back(J.rows() + i, j, C(i, j));
  SparseMatrix out(J.rows() + C.rows(), J.cols());
  out.setFromTriplets(e.begin(), e.end());
  return out;
}

// Weighted minimum-norm Newton on the continuity of `p` (and `extra`, if given), with
// backtracking (the best of up to 8 halvings is taken).
NewtonResult solveMultipleShooting(const EphemerisPointMassModel& m, std::vector<Patch>& p,
                                   const Eigen::VectorXd& weight, const Vector6d& D, double T_s,
                                   const NrhoSettings& settings, const ExtraConstraints& extra = {},
                                   double extra_tolerance = 0.0) {
  const double rel = settings.integration_relative_tolerance;
  const bool free = settings.free_epochs;
  NewtonResult r;
  auto evaluate = [&](const std::vector<Patch>& q, SparseMatrix& J, Gaps& g) {
    Eigen::VectorXd F = residuals(m, q, rel, D, T_s, free, &J, &g);
    if (!extra) return F;
    Eigen::VectorXd G;
    Eigen::MatrixXd C;
    extra(q, G, C);
    Eigen::VectorXd FG(F.size() + G.size());
    FG << F, G;
    J = stackRows(J, C);
    return FG;
  };
  const auto extraMax = [&](const Eigen::VectorXd& FG) {
    const Eigen::Index n_extra = FG.size() - 6 * (static_cast<Eigen::Index>(p.size()) - 1);
    return n_extra > 0 ? FG.tail(n_extra).cwiseAbs().maxCoeff() : 0.0;
  };
  SparseMatrix J;
  Eigen::VectorXd F = evaluate(p, J, r.gaps);
  for (int it = 0;; ++it) {
    r.iterations = it;
    r.extra_residual = extraMax(F);
    if (r.gaps.position_m <= settings.position_tolerance_m &&
        r.gaps.velocity_mps <= settings.velocity_tolerance_mps &&
        r.extra_residual <= extra_tolerance) {
      r.converged = true;
      return r;
    }
    if (it == settings.max_iterations) return r;
    // dz = W^-1 y with y the minimum-norm solution of (J W^-1) y = -F.
    const SparseMatrix Jw = J * weight.cwiseInverse().asDiagonal();
    const Eigen::VectorXd dz = weight.cwiseInverse().cwiseProduct(minimumNormSolve(Jw, -F));
    double lambda = 1.0, best_norm = INFINITY;
    std::vector<Patch> best;
    SparseMatrix best_J;
    Eigen::VectorXd best_F;
    Gaps best_gaps;
    for (int ls = 0; ls < 8; ++ls, lambda *= 0.5) {
      std::vector<Patch> trial = applyStep(p, dz, lambda, D, T_s, free);
      SparseMatrix J_trial;
      Gaps g;
      Eigen::VectorXd F_trial = evaluate(trial, J_trial, g);
      if (!F_trial.allFinite()) continue;
      if (F_trial.norm() < best_norm) {
        best_norm = F_trial.norm();
        best = std::move(trial);
        best_J = std::move(J_trial);
        best_F = std::move(F_trial);
        best_gaps = g;
      }
      if (best_norm < F.norm()) break;
    }
    if (best.empty()) return r;
    p = std::move(best);
    J = std::move(best_J);
    F = std::move(best_F);
    r.gaps = best_gaps;
  }
}

// Holds every perilune-to-perilune period in [min_period, max_period] and every perilune radius
// within perilune_radius_band_m of perilune_radius_m, the trajectory staying ballistic and
// continuous. The perilune patches `peri` are held at r.v = 0, so that their epochs and |r|
// are the perilune epochs and radii. Each outer iteration is a Levenberg-Marquardt step on the
// band violations (least squares on the violated rows, Han 1980, "Least-squares solution of
// linear inequalities"; targets band_margin inside) restricted to
// the null space of the continuity and r.v Jacobian, in the metric `weight`, followed by a
// Newton restoration of continuity; it stops when every quantity is band_margin / 2 inside.
// Returns the Newton iterations; throws NumericalError if the violations stop decreasing.
int holdBands(const EphemerisPointMassModel& m, std::vector<Patch>& p, const std::vector<int>& peri,
              const Eigen::VectorXd& weight, const Vector6d& D, double T_s, const NrhoSettings& s,
              Gaps& gaps) {
  const int N = static_cast<int>(p.size());
  const int n_rev = static_cast<int>(peri.size()) - 1, n_q = n_rev + static_cast<int>(peri.size());
  const double L = D[0], V = D[3];
  const ExtraConstraints rv = [&](const std::vector<Patch>& q, Eigen::VectorXd& G,
                                  Eigen::MatrixXd& C) {
    G.setZero(static_cast<Eigen::Index>(peri.size()));
    C.setZero(static_cast<Eigen::Index>(peri.size()), 7 * N);
    for (std::size_t j = 0; j < peri.size(); ++j) {
      const Vector3d r = q[peri[j]].x.head<3>(), v = q[peri[j]].x.tail<3>();
      G[j] = r.dot(v) / (L * V);
      C.block<1, 3>(j, 6 * peri[j]) = v.transpose() / V;
      C.block<1, 3>(j, 6 * peri[j] + 3) = r.transpose() / L;
    }
  };
  // Normalised quantities x = (value - band centre) / band half-width (in the band: |x| <= 1)
  // and their gradients in the scaled unknowns: periods of revolutions peri[k] -> peri[k+1],
  // then the perilune radii.
  const double t_mid = 0.5 * (s.min_period + s.max_period).toSeconds();
  const double t_half = 0.5 * (s.max_period - s.min_period).toSeconds();
  const double r_mid = s.perilune_radius_m, r_half = s.perilune_radius_band_m;
  auto measure = [&](const std::vector<Patch>& q, Eigen::MatrixXd* C) {
    Eigen::VectorXd x(n_q);
    if (C) C->setZero(n_q, 7 * N);
    for (int k = 0; k < n_rev; ++k) {
      x[k] = (q[peri[k + 1]].t_s - q[peri[k]].t_s - t_mid) / t_half;
      if (!C) continue;
      (*C)(k, 6 * N + peri[k + 1]) = T_s / t_half;
      (*C)(k, 6 * N + peri[k]) = -T_s / t_half;
    }
    for (std::size_t j = 0; j < peri.size(); ++j) {
      const Vector3d r = q[peri[j]].x.head<3>();
      x[n_rev + j] = (r.norm() - r_mid) / r_half;
      if (C) C->block<1, 3>(n_rev + j, 6 * peri[j]) = r.transpose() / r.norm() * (L / r_half);
    }
    return x;
  };
  const double edge = 1.0 - s.band_margin;
  auto hinge = [&](const Eigen::VectorXd& x) {  // how far each quantity is outside the target
    Eigen::VectorXd h(x.size());
    for (Eigen::Index k = 0; k < x.size(); ++k) h[k] = std::max(std::abs(x[k]) - edge, 0.0);
    return h;
  };
  NewtonResult nr = solveMultipleShooting(m, p, weight, D, T_s, s, rv, 1e-9);
  int iterations = nr.iterations;
  if (!nr.converged) throw NumericalError("designNrho: r.v = 0 at the perilune patches failed");
  gaps = nr.gaps;
  const Eigen::VectorXd winv = weight.cwiseInverse();
  // A step whose restoration needs more than a few iterations left the linear range: it is
  // rejected (and mu raised) rather than pursued.
  NrhoSettings trial_settings = s;
  trial_settings.max_iterations = 6;
  double mu = 1e-6;
  constexpr double kMaxStep = 10.0;  // [-] |W dz| of one step; larger ones leave the linear range
  for (int outer = 0;; ++outer) {
    Eigen::MatrixXd C;
    const Eigen::VectorXd x0 = measure(p, &C);
    const double worst = hinge(x0).cwiseAbs().maxCoeff(), phi = hinge(x0).squaredNorm();
    if (worst <= 0.5 * s.band_margin) return iterations;
    if (outer == s.max_iterations) {
      throw NumericalError("designNrho: the period and perilune-radius bands were not reached in " +
                           std::to_string(outer) + " steps (worst " + std::to_string(worst) +
                           " half-bands beyond the target)");
    }
    SparseMatrix Js;
    residuals(m, p, s.integration_relative_tolerance, D, T_s, true, &Js, nullptr);
    Eigen::MatrixXd J(Js);
    {
      Eigen::VectorXd G;
      Eigen::MatrixXd R;
      rv(p, G, R);
      Eigen::MatrixXd JR(J.rows() + R.rows(), J.cols());
      JR << J, R;
      J = std::move(JR);
    }
    // Null space of the weighted constraint Jacobian: the last columns of Q in (J W^-1)^T = QR.
    const Eigen::MatrixXd Jw = J * winv.asDiagonal();
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Jw.transpose());
    const Eigen::MatrixXd Q = qr.householderQ();
    const Eigen::MatrixXd Nb = Q.rightCols(Jw.cols() - Jw.rows());
    const Eigen::MatrixXd A = C * winv.asDiagonal() * Nb;
    // min sum hinge(x0 + A u)^2 + mu |u|^2: least squares on the rows outside, re-solved until
    // that set is stable.
    auto subproblem = [&](double mu_) {
      Eigen::VectorXd u = Eigen::VectorXd::Zero(A.cols());
      for (int it = 0; it < 20; ++it) {
        const Eigen::VectorXd x = x0 + A * u;
        Eigen::MatrixXd H = mu_ * Eigen::MatrixXd::Identity(A.cols(), A.cols());
        Eigen::VectorXd g = Eigen::VectorXd::Zero(A.cols());
        for (int k = 0; k < n_q; ++k) {
          if (std::abs(x[k]) <= edge) continue;
          H.noalias() += A.row(k).transpose() * A.row(k);
          g.noalias() += A.row(k).transpose() * (x0[k] - std::copysign(edge, x[k]));
        }
        const Eigen::VectorXd u_new = H.ldlt().solve(-g);
        const bool same = (u_new - u).norm() <= 1e-6 * (1.0 + u.norm());
        u = u_new;
        if (same) break;
      }
      return u;
    };
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      const Eigen::VectorXd u = subproblem(mu);
      std::vector<Patch> trial = applyStep(p, winv.cwiseProduct(Nb * u), 1.0, D, T_s, true);
      bool restored = false;
      if (u.norm() <= kMaxStep) {
        try {
          nr = solveMultipleShooting(m, trial, weight, D, T_s, trial_settings, rv, 1e-9);
          iterations += nr.iterations;
          restored = nr.converged;
        } catch (const CoverageError&) {  // a step past the ephemeris table: too long
        }
      }
      if (restored && hinge(measure(trial, nullptr)).squaredNorm() < phi) {
        p = std::move(trial);
        gaps = nr.gaps;
        mu = std::max(mu / 4.0, 1e-9);
        accepted = true;
      } else {
        mu *= 8.0;
      }
    }
    if (!accepted) {
      throw NumericalError(
          "designNrho: the period and perilune-radius bands cannot be reached "
          "from here (worst " +
          std::to_string(worst) + " half-bands beyond the target)");
    }
  }
}

}  // namespace

// ---- EphemerisPointMassModel ---------------------------------------------------------------

EphemerisPointMassModel::EphemerisPointMassModel(const Ephemeris& eph, const Epoch& reference,
                                                 const Epoch& first, const Epoch& last,
                                                 const Duration& table_step, const Gm& gm)
    : reference_(reference), gm_(gm) {
  if (!(table_step.toSeconds() > 0.0) || !(last > first)) {
    throw InputError("", 0, "EphemerisPointMassModel", "a positive table step and last > first");
  }
  const double first_s = (first - reference).toSeconds(), last_s = (last - reference).toSeconds();
  earth_ = BodyStateTable(eph, Body::Earth, Body::Moon, reference, first_s, last_s, 0.0, table_step.toSeconds());
  sun_ = BodyStateTable(eph, Body::Sun, Body::Moon, reference, first_s, last_s, 0.0, table_step.toSeconds());
}

Vector3d EphemerisPointMassModel::earthFromMoon_m(double dt_s) const { return earth_.position_m(dt_s); }
Vector3d EphemerisPointMassModel::sunFromMoon_m(double dt_s) const { return sun_.position_m(dt_s); }

Vector3d EphemerisPointMassModel::acceleration(double dt_s, const Vector3d& r_m,
                                               const Vector3d& /*v_mps*/) const {
  const double rn = r_m.norm();
  return -gm_.moon_m3ps2 * r_m / (rn * rn * rn) +
         thirdBodyAcceleration(r_m, earthFromMoon_m(dt_s), gm_.earth_m3ps2) +
         thirdBodyAcceleration(r_m, sunFromMoon_m(dt_s), gm_.sun_m3ps2);
}

Matrix3d EphemerisPointMassModel::accelerationGradient(double dt_s, const Vector3d& r_m) const {
  // d/dr of -GM d/|d|^3 with d = r - r_body: -GM (I/|d|^3 - 3 d d^T/|d|^5).
  auto grad = [](const Vector3d& d, double gm) -> Matrix3d {
    const double dn = d.norm(), d3 = dn * dn * dn;
    return -gm * (Matrix3d::Identity() / d3 - 3.0 * d * d.transpose() / (d3 * dn * dn));
  };
  return grad(r_m, gm_.moon_m3ps2) + grad(r_m - earthFromMoon_m(dt_s), gm_.earth_m3ps2) +
         grad(r_m - sunFromMoon_m(dt_s), gm_.sun_m3ps2);
}

// ---- settings -------------------------------------------------------------------------------

StateVector paperNrhoState() {
  const double km = units::kKilometre;
  StateVector s;
  s.epoch = Epoch::parse("2025-11-08T23:22:07.10353", TimeScale::TDB);
  s.frame = FrameId::EarthMoonRotating;
  s.pv.position_m = Vector3d(-125.952, 120.961, 4357.681) * km;
  s.pv.velocity_mps = Vector3d(-0.042, 1.468, -0.003) * km;
  return s;
}

void NrhoSettings::validate() const {
  std::vector<InputError> problems;
  const std::string file = "NrhoSettings";
  if (!(perilune_radius_m > constants::kMoonMeanRadius_m)) {
    problems.emplace_back(file, 0, "perilune_radius_m",
                          "a radius above the Moon's surface (> 1737.4 km)",
                          "got " + std::to_string(perilune_radius_m) + " m");
  } else if (!(perilune_radius_m >= 1800e3 && perilune_radius_m <= 20000e3)) {
    problems.emplace_back(file, 0, "perilune_radius_m",
                          "1800-20000 km (the NRHO part of the L2 halo family)",
                          "got " + std::to_string(perilune_radius_m) + " m");
  }
  if (!(span.toSeconds() > 0.0)) {
    problems.emplace_back(file, 0, "span", "a positive duration",
                          "got " + std::to_string(span.toSeconds()) + " s");
  }
  if (!(margin.toSeconds() >= 0.0)) {
    problems.emplace_back(file, 0, "margin", "a duration >= 0");
  }
  if (patch_points_per_revolution < 2 || patch_points_per_revolution > 64) {
    problems.emplace_back(file, 0, "patch_points_per_revolution", "an integer in 2..64",
                          "got " + std::to_string(patch_points_per_revolution));
  }
  if (phase_reference.frame != FrameId::EarthMoonRotating &&
      phase_reference.frame != FrameId::MoonInertial) {
    problems.emplace_back(file, 0, "phase_reference.frame", "EarthMoonRotating or MoonInertial",
                          "got " + std::string(toString(phase_reference.frame)));
  }
  if (!(moon_gm_m3ps2 > 0.0) || !(earth_gm_m3ps2 > 0.0) || !(sun_gm_m3ps2 >= 0.0)) {
    problems.emplace_back(file, 0, "gm", "positive GMs (Sun >= 0)");
  }
  if (!(position_tolerance_m > 0.0) || !(velocity_tolerance_mps > 0.0) ||
      !(integration_relative_tolerance > 0.0 && integration_relative_tolerance < 1e-6)) {
    problems.emplace_back(file, 0, "tolerances",
                          "positive continuity tolerances and 0 < integration tolerance < 1e-6");
  }
  if (hold_bands) {
    if (!(min_period.toSeconds() > 0.0) || !(max_period > min_period) ||
        !(perilune_radius_band_m > 0.0) || !(band_margin >= 0.0 && band_margin < 1.0)) {
      problems.emplace_back(file, 0, "bands",
                            "0 < min_period < max_period, perilune_radius_band_m > 0 and "
                            "0 <= band_margin < 1");
    }
    if (!free_epochs || patch_points_per_revolution % 2 != 0 || anchor_weight != 0.0) {
      problems.emplace_back(file, 0, "hold_bands",
                            "free epochs, an even patch_points_per_revolution (a patch at each "
                            "perilune) and anchor_weight = 0 (the bands are not reachable at "
                            "the paper's phase)");
    }
  }
  if (max_iterations < 1) {
    problems.emplace_back(file, 0, "max_iterations", ">= 1");
  }
  if (!(table_step.toSeconds() > 0.0 && table_step.toSeconds() <= 6.0 * units::kHour)) {
    problems.emplace_back(file, 0, "table_step", "0 < step <= 6 h");
  }
  if (!problems.empty()) throw InputError::combine(problems);
}

std::unique_ptr<EphemerisPointMassModel> makeNrhoForceModel(const NrhoSettings& s,
                                                            const Ephemeris& eph) {
  const Duration spare = Duration::days(7.0) + Duration::days(7.0 / s.patch_points_per_revolution);
  return std::make_unique<EphemerisPointMassModel>(
      eph, s.start, s.start - s.margin - spare, s.start + s.span + s.margin + spare, s.table_step,
      EphemerisPointMassModel::Gm{s.moon_gm_m3ps2, s.earth_gm_m3ps2, s.sun_gm_m3ps2});
}

std::vector<StateVector> propagatePointMass(const EphemerisPointMassModel& model,
                                            const StateVector& s0,
                                            const std::vector<Epoch>& epochs,
                                            double relative_tolerance) {
  if (s0.frame != FrameId::MoonInertial) {
    throw InputError("", 0, "state frame", "MoonInertial",
                     "got " + std::string(toString(s0.frame)));
  }
  std::vector<StateVector> out;
  State6 s = pack6(toVec(s0.pv));
  double t = (s0.epoch - model.referenceEpoch()).toSeconds();
  for (const Epoch& e : epochs) {
    const double ti = (e - model.referenceEpoch()).toSeconds();
    integrateSi(PointMassOde{&model}, s, t, ti, relative_tolerance);
    t = ti;
    out.push_back({e, FrameId::MoonInertial, toPv(unpack6(s.data()))});
  }
  return out;
}

std::vector<StateVector> sampleNrho(const NrhoSolution& solution,
                                    const EphemerisPointMassModel& model,
                                    const std::vector<Epoch>& epochs, double relative_tolerance) {
  if (solution.patch_points.empty()) {
    throw InputError("", 0, "solution", "a designed NRHO with patch points");
  }
  const Epoch& ref = model.referenceEpoch();
  std::vector<Patch> p;
  for (const StateVector& s : solution.patch_points) {
    p.push_back({(s.epoch - ref).toSeconds(), toVec(s.pv)});
  }
  std::vector<double> t;
  for (const Epoch& e : epochs) t.push_back((e - ref).toSeconds());
  if (!std::is_sorted(t.begin(), t.end())) {
    throw InputError("", 0, "epochs", "increasing epochs");
  }
  const std::vector<Vector6d> x = sampleArc(model, p, t, relative_tolerance);
  std::vector<StateVector> out;
  for (std::size_t i = 0; i < x.size(); ++i) {
    out.push_back({epochs[i], FrameId::MoonInertial, toPv(x[i])});
  }
  return out;
}

// ---- the design -------------------------------------------------------------------------------

NrhoSolution designNrho(const NrhoSettings& settings, const Ephemeris& eph) {
  settings.validate();
  NrhoSolution sol;
  const Cr3bpSystem sys = Cr3bpSystem::earthMoon();
  sol.cr3bp_system = sys;
  sol.cr3bp_orbit = continueL2HaloToPerilune(sys, settings.family, settings.perilune_radius_m);
  const HaloOrbit& halo = sol.cr3bp_orbit;
  const double T_nd = halo.period_nd;
  sol.cr3bp_period_s = T_nd * sys.time_s;

  const EphemerisBodyStates bodies(eph);
  const FrameService frames(bodies);
  // Holding the bands shifts the phase (by up to half a revolution): the arc gets that much
  // more margin, so that every revolution of the study is held.
  const Duration margin = settings.hold_bands
                              ? settings.margin + Duration::seconds(0.5 * sol.cr3bp_period_s)
                              : settings.margin;
  NrhoSettings arc_settings = settings;
  arc_settings.margin = margin;
  const auto model = makeNrhoForceModel(arc_settings, eph);
  const Epoch& ref = model->referenceEpoch();
  const double rel = settings.integration_relative_tolerance;

  // Phase: the CR3BP time whose (instantaneously dimensionalised) Moon-centred position is
  // nearest to the reference state's.
  const StateVector phase = settings.phase_reference.frame == FrameId::EarthMoonRotating
                                ? settings.phase_reference
                                : frames.convert(settings.phase_reference,
                                                 FrameId::EarthMoonRotating);
  const double l_phase_m = eph.state(Body::Moon, Body::Earth, phase.epoch).position_m.norm();
  auto phaseDistance = [&](double tau) {
    const Cr3bpState x = propagateCr3bp(sys.mu, halo.apolune_nd, tau);
    const Vector3d r_m = Vector3d(x[0] - 1.0 + sys.mu, x[1], x[2]) * l_phase_m;
    return (r_m - phase.pv.position_m).norm();
  };
  {
    const int n = 2000;
    std::vector<double> taus;
    for (int i = 0; i < n; ++i) taus.push_back(T_nd * i / n);
    const std::vector<Cr3bpState> xs = sampleCr3bp(sys.mu, halo.apolune_nd, taus);
    int best = 0;
    double best_d = INFINITY;
    for (int i = 0; i < n; ++i) {
      const Vector3d r_m = Vector3d(xs[i][0] - 1.0 + sys.mu, xs[i][1], xs[i][2]) * l_phase_m;
      const double d = (r_m - phase.pv.position_m).norm();
      if (d < best_d) {
        best_d = d;
        best = i;
      }
    }
    // Golden-section search on the bracketing interval.
    double a = T_nd * (best - 1) / n, b = T_nd * (best + 1) / n;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int it = 0; it < 60 && b - a > 1e-12; ++it) {
      const double c = b - g * (b - a), d = a + g * (b - a);
      if (phaseDistance(c) < phaseDistance(d)) {
        b = d;
      } else {
        a = c;
      }
    }
    sol.phase_tau_nd = 0.5 * (a + b);
  }

  // Patch points every T/n of CR3BP time, covering [start - margin, end + margin].
  const int n = settings.patch_points_per_revolution;
  const double dtau = T_nd / n;
  auto tauOf = [&](const Epoch& e) {
    return sol.phase_tau_nd + (e - phase.epoch).toSeconds() / sys.time_s;
  };
  const auto k_first = static_cast<long>(std::floor(tauOf(settings.start - margin) / dtau));
  const auto k_last =
      static_cast<long>(std::ceil(tauOf(settings.start + settings.span + margin) / dtau));
  std::vector<Cr3bpState> per_phase;  // CR3BP states at j * dtau, j = 0..n-1
  {
    std::vector<double> taus;
    for (int j = 0; j < n; ++j) taus.push_back(dtau * j);
    per_phase = sampleCr3bp(sys.mu, halo.apolune_nd, taus);
  }
  std::vector<Patch> p;
  for (long k = k_first; k <= k_last; ++k) {
    const double tau = dtau * static_cast<double>(k);
    const Epoch e = phase.epoch + Duration::seconds((tau - sol.phase_tau_nd) * sys.time_s);
    const Cr3bpState& x = per_phase[static_cast<std::size_t>(((k % n) + n) % n)];
    const PosVel em = eph.state(Body::Moon, Body::Earth, e);
    // Length unit: the instantaneous Earth-Moon distance l(t) (with its rate), or l*; time
    // unit sqrt(l^3 / GM), which keeps the Moon-centred two-body energy of the guess
    // consistent at every l (the angular rate |r x v| / l^2 would not, by +-e).
    const bool inst = settings.guess_scaling == NrhoSettings::GuessScaling::Instantaneous;
    const double l_m = inst ? em.position_m.norm() : sys.length_m;
    const double ldot_mps = inst ? em.position_m.dot(em.velocity_mps) / l_m : 0.0;
    const double w_radps =
        std::sqrt((settings.earth_gm_m3ps2 + settings.moon_gm_m3ps2) / (l_m * l_m * l_m));
    const Vector3d rho(x[0] - 1.0 + sys.mu, x[1], x[2]), rho_dot(x[3], x[4], x[5]);
    const PosVel rot{l_m * rho, ldot_mps * rho + l_m * w_radps * rho_dot};
    const PosVel mci = frames.convert(rot, FrameId::EarthMoonRotating, FrameId::MoonInertial, e);
    p.push_back({(e - ref).toSeconds(), toVec(mci)});
  }
  if (p.size() < 3) throw NumericalError("designNrho: fewer than 3 patch points");
  // Anchor: the patch nearest the phase epoch becomes the phase reference itself, and the
  // minimum-norm updates weight its variables by anchor_weight (so it moves little).
  const StateVector phase_mci = frames.convert(phase, FrameId::MoonInertial);
  const double t_phase_s = (phase.epoch - ref).toSeconds();
  std::size_t anchor = 0;
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (std::abs(p[k].t_s - t_phase_s) < std::abs(p[anchor].t_s - t_phase_s)) anchor = k;
  }
  const int N = static_cast<int>(p.size());
  Eigen::VectorXd column_weight = Eigen::VectorXd::Ones(settings.free_epochs ? 7 * N : 6 * N);
  if (settings.anchor_weight > 0.0) {
    p[anchor] = {t_phase_s, toVec(phase_mci.pv)};
    column_weight.segment<6>(6 * static_cast<int>(anchor)).setConstant(settings.anchor_weight);
    if (settings.free_epochs) column_weight[6 * N + static_cast<int>(anchor)] = settings.anchor_weight;
  }

  // Multiple shooting over a window that grows by one revolution on each side per stage,
  // starting around the anchor; each stage is a weighted minimum-norm Newton iteration.
  Vector6d D;
  const double L = sys.length_m, V = sys.velocity_mps(), T_s = sys.time_s;
  D << L, L, L, V, V, V;
  Gaps gaps;
  residuals(*model, p, rel, D, T_s, settings.free_epochs, nullptr, &gaps);
  sol.initial_max_position_gap_m = gaps.position_m;
  sol.initial_max_velocity_gap_mps = gaps.velocity_mps;
  const std::vector<Patch> guess = p;
  int lo = std::max(0, static_cast<int>(anchor) - n), hi = std::min(N - 1, static_cast<int>(anchor) + n);
  while (true) {
    std::vector<Patch> w(p.begin() + lo, p.begin() + hi + 1);
    const int M = hi - lo + 1;
    Eigen::VectorXd weight(settings.free_epochs ? 7 * M : 6 * M);
    weight.head(6 * M) = column_weight.segment(6 * lo, 6 * M);
    if (settings.free_epochs) weight.tail(M) = column_weight.segment(6 * N + lo, M);
    const NewtonResult r = solveMultipleShooting(*model, w, weight, D, T_s, settings);
    sol.iterations += r.iterations;
    gaps = r.gaps;
    if (!r.converged) {
      throw NumericalError("designNrho: multiple shooting did not converge in " +
                           std::to_string(settings.max_iterations) + " iterations on patches " +
                           std::to_string(lo) + ".." + std::to_string(hi) + " of " +
                           std::to_string(N) + " (max gaps " + std::to_string(gaps.position_m) +
                           " m, " + std::to_string(gaps.velocity_mps) + " m/s)");
    }
    std::copy(w.begin(), w.end(), p.begin() + lo);
    if (lo == 0 && hi == N - 1) break;
    // Next stage: one more revolution each side, its guess epochs shifted like the boundary.
    const int new_lo = std::max(0, lo - n), new_hi = std::min(N - 1, hi + n);
    for (int k = new_lo; k < lo; ++k) p[k].t_s += p[lo].t_s - guess[lo].t_s;
    for (int k = hi + 1; k <= new_hi; ++k) p[k].t_s += p[hi].t_s - guess[hi].t_s;
    lo = new_lo;
    hi = new_hi;
  }
  if (settings.hold_bands) {
    std::vector<int> peri;  // patches at the CR3BP perilune (phase n/2 of n)
    for (int i = 0; i < N; ++i) {
      if ((((k_first + i) % n) + n) % n == n / 2) peri.push_back(i);
    }
    // Local metric: each patch's position and velocity changes relative to its own |r|, |v|
    // (an l*-scaled step would move the perilune patches by thousands of km).
    Eigen::VectorXd weight = column_weight;
    for (int i = 0; i < N; ++i) {
      weight.segment<3>(6 * i) *= L / p[i].x.head<3>().norm();
      weight.segment<3>(6 * i + 3) *= V / p[i].x.tail<3>().norm();
    }
    const double t_first = (settings.start - settings.margin - ref).toSeconds();
    const double t_last = (settings.start + settings.span + settings.margin - ref).toSeconds();
    sol.iterations += holdBands(*model, p, peri, weight, D, T_s, settings, gaps);
    // The epochs slide with the phase: extend the arc (by propagation, so continuously) to
    // cover the design span again, at the guess's patch spacing.
    const double step_s = dtau * sys.time_s;
    while (p.front().t_s > t_first) {
      const double t = p.front().t_s - step_s;
      p.insert(p.begin(), {t, propagate6(*model, p.front().x, p.front().t_s, t, rel)});
    }
    while (p.back().t_s < t_last) {
      const double t = p.back().t_s + step_s;
      p.push_back({t, propagate6(*model, p.back().x, p.back().t_s, t, rel)});
    }
  }
  sol.max_position_gap_m = gaps.position_m;
  sol.max_velocity_gap_mps = gaps.velocity_mps;
  for (const Patch& q : p) {
    sol.patch_points.push_back(
        {ref + Duration::seconds(q.t_s), FrameId::MoonInertial, toPv(q.x)});
  }

  // Diagnostics: apses from a 10-minute scan of r.v over the design arc, refined by Newton.
  const double scan_step_s = 600.0;
  std::vector<double> t_scan;
  for (double t = p.front().t_s; t <= p.back().t_s; t += scan_step_s) t_scan.push_back(t);
  const std::vector<Vector6d> xs = sampleArc(*model, p, t_scan, rel);
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double g0 = apsisFunction(xs[i - 1]), g1 = apsisFunction(xs[i]);
    if ((g0 < 0.0) == (g1 < 0.0)) continue;
    const Patch a = refineApsis(*model, t_scan[i - 1], xs[i - 1], rel);
    sol.apses.push_back({ref + Duration::seconds(a.t_s), a.x.head<3>().norm(), g0 < 0.0});
  }
  const NrhoApsis* last_peri = nullptr;
  double max_apo = 0.0;
  for (const NrhoApsis& a : sol.apses) {
    if (!a.perilune) {
      max_apo = std::max(max_apo, a.radius_m);
      continue;
    }
    if (last_peri && max_apo > 0.0) {
      sol.revolutions.push_back({last_peri->epoch, last_peri->radius_m, max_apo,
                                 (a.epoch - last_peri->epoch).toSeconds()});
    }
    last_peri = &a;
    max_apo = 0.0;
  }
  sol.initial = sampleNrho(sol, *model, {settings.start}, rel).front();
  return sol;
}

}  // namespace lnss::orbit
