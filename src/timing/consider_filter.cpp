#include "lnss/timing/consider_filter.hpp"
#include <Eigen/Cholesky>

#include <cmath>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/timing/filter.hpp"
#include "lnss/timing/process_noise.hpp"

namespace lnss::timing {

template <int N>
ConsiderState<N> ConsiderState<N>::initial(const Epoch& t0, const Mat& P0, const ConsiderLayout& layout) {
  ConsiderState s;
  s.epoch = t0;
  s.P = P0;
  s.Pxc = Eigen::Matrix<double, N, Eigen::Dynamic>::Zero(N, layout.columns());
  return s;
}

template <int N>
Eigen::Matrix<double, N, N> clockTransition(double dt_s) {
  Eigen::Matrix<double, N, N> F = Eigen::Matrix<double, N, N>::Identity();
  F(0, 1) = dt_s;
  if constexpr (N == 3) {
    F(0, 2) = 0.5 * dt_s * dt_s;
    F(1, 2) = dt_s;
  }
  return F;
}

template <int N>
Eigen::Matrix<double, N, N> clockProcessNoise(const ClockModel& clock, const DriftRateNoise& q, double dt_s) {
  Eigen::Matrix<double, N, N> Q = Eigen::Matrix<double, N, N>::Zero();
  Q.template topLeftCorner<2, 2>() = processNoise(clock, dt_s);
  if constexpr (N == 3) {
    // integral of Phi(s) e2 q e2^T Phi(s)^T ds, Phi(s) e2 = (s^2/2, s, 1).
    const double a = q.q_m2ps5, t = dt_s, t2 = t * t, t3 = t2 * t;
    Q(0, 0) += a * t3 * t2 / 20.0;
    Q(0, 1) += a * t2 * t2 / 8.0;
    Q(0, 2) += a * t3 / 6.0;
    Q(1, 1) += a * t3 / 3.0;
    Q(1, 2) += a * t2 / 2.0;
    Q(2, 2) += a * t;
    Q(1, 0) = Q(0, 1);
    Q(2, 0) = Q(0, 2);
    Q(2, 1) = Q(1, 2);
  }
  return Q;
}

template <int N>
void checkCovariance(const Eigen::Matrix<double, N, N>& P, const char* where) {
  if constexpr (N == 2) {
    checkCovariance(static_cast<const Eigen::Matrix2d&>(P), where);  // filter.hpp's closed form
    return;
  }
  bool ok = P.allFinite();
  for (int i = 0; ok && i < N; ++i)
    for (int j = 0; j < i; ++j)
      if (std::abs(P(i, j) - P(j, i)) > 1e-9 * std::sqrt(std::abs(P(i, i) * P(j, j)))) ok = false;
  if (ok) ok = P.llt().info() == Eigen::Success;
  if (!ok) {
    std::string m;
    for (int i = 0; i < N; ++i) m += (i ? "; " : "") + std::to_string(P(i, i));
    throw NumericalError(std::string("clock covariance not symmetric positive definite after ") + where +
                         " (diagonal " + m + ")");
  }
}

template <int N>
ConsiderState<N> predict(ConsiderState<N> s, const Eigen::Matrix<double, N, N>& F, const Eigen::Matrix<double, N, N>& Q,
                         Duration dt) {
  s.epoch = s.epoch + dt;
  s.x = F * s.x;
  s.P = F * s.P * F.transpose() + Q;
  s.pxc_lag_s += dt.toSeconds();
  return s;
}

template <int N>
ConsiderState<N> predict(ConsiderState<N> s, const ClockModel& clock, const DriftRateNoise& q, Duration dt) {
  const double dt_s = dt.toSeconds();
  return predict<N>(std::move(s), clockTransition<N>(dt_s), clockProcessNoise<N>(clock, q, dt_s), dt);
}

namespace {

// X = L X for a small N x N L, column by column in place (no temporary of X's size).
template <int N>
void leftMultiplyInPlace(const Eigen::Matrix<double, N, N>& L, Eigen::Matrix<double, N, Eigen::Dynamic>& X) {
  for (Eigen::Index j = 0; j < X.cols(); ++j) X.col(j) = (L * X.col(j)).eval();
}

// Pxc brought to the state's epoch: Phi(lag) Pxc M(lag).
template <int N>
void catchUp(ConsiderState<N>& s, const ConsiderLayout& L) {
  if (s.pxc_lag_s == 0.0 || s.Pxc.cols() == 0) {
    s.pxc_lag_s = 0.0;
    return;
  }
  leftMultiplyInPlace<N>(clockTransition<N>(s.pxc_lag_s), s.Pxc);
  L.decay(s.Pxc, s.pxc_lag_s);
  s.pxc_lag_s = 0.0;
}

constexpr int kMaxRanges = 64;

}  // namespace

template <int N>
ConsiderState<N> update(ConsiderState<N> s, const ConsiderLayout& L, std::span<const RangeResidual> ranges,
                        const RateResidual* rate) {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  catchUp(s, L);
  const int k = static_cast<int>(ranges.size());
  if (k > kMaxRanges) throw NumericalError("more than 64 pseudoranges in one clock update");
  const bool pos = L.lnss_position_m.enabled(), ggto = L.ggto_m.enabled();
  const double sg2 = L.gps_range_m.sigma * L.gps_range_m.sigma, se2 = L.galileo_range_m.sigma * L.galileo_range_m.sigma;
  const double sp2 = L.lnss_position_m.sigma * L.lnss_position_m.sigma, st2 = L.ggto_m.sigma * L.ggto_m.sigma;
  const int pc = L.positionColumn(), tc = L.ggtoColumn();
  int col[kMaxRanges];  // each range's own broadcast-error column (-1: none)
  if (k > 0) {
    // Plain arrays of stride k (k is ~5-15): Eigen's dynamic-size kernels cost more than the
    // arithmetic at this size. A = Pxc H_c^T (N x k), C = H_c P_cc H_c^T + R (k x k).
    double A[N][kMaxRanges] = {}, C[kMaxRanges * kMaxRanges], G[kMaxRanges * kMaxRanges], y[kMaxRanges];
    for (int i = 0; i < k; ++i) {
      const RangeResidual& r = ranges[i];
      if (!(r.white_variance_m2 > 0.0)) throw NumericalError("clock measurement with a variance that is not > 0");
      col[i] = L.satelliteColumn(r.prn, r.galileo);
      for (int n = 0; n < N; ++n) {
        double v = 0.0;
        if (col[i] >= 0) v += s.Pxc(n, col[i]);
        if (pos) v += s.Pxc(n, pc) * r.los[0] + s.Pxc(n, pc + 1) * r.los[1] + s.Pxc(n, pc + 2) * r.los[2];
        if (ggto && r.galileo) v += s.Pxc(n, tc);
        A[n][i] = v;
      }
      y[i] = r.residual_m - s.x(0);
      for (int j = 0; j <= i; ++j) {
        const RangeResidual& q = ranges[j];
        double c = 0.0;
        if (col[i] >= 0 && col[i] == col[j]) c += r.galileo ? se2 : sg2;
        if (pos) c += sp2 * (r.los[0] * q.los[0] + r.los[1] * q.los[1] + r.los[2] * q.los[2]);
        if (ggto && r.galileo && q.galileo) c += st2;
        C[i * k + j] = C[j * k + i] = c;
      }
      C[i * k + i] += r.white_variance_m2;
    }
    // S = P00 1 1^T + a 1^T + 1 a^T + C (a = A row 0), factored in place: S = G G^T.
    for (int i = 0; i < k; ++i)
      for (int j = 0; j <= i; ++j) G[i * k + j] = C[i * k + j] + s.P(0, 0) + A[0][i] + A[0][j];
    for (int j = 0; j < k; ++j) {
      double d = G[j * k + j];
      for (int q = 0; q < j; ++q) d -= G[j * k + q] * G[j * k + q];
      if (!(d > 0.0)) throw NumericalError("innovation covariance of a clock update is not positive definite");
      const double g = std::sqrt(d);
      G[j * k + j] = g;
      for (int i = j + 1; i < k; ++i) {
        double v = G[i * k + j];
        for (int q = 0; q < j; ++q) v -= G[i * k + q] * G[j * k + q];
        G[i * k + j] = v / g;
      }
    }
    // K = B S^-1, B = P H_x^T + A: per row of B, G w = b, then G^T K_row = w. The N rows are
    // solved side by side (each row's operations in the same order as alone): their chains of
    // divisions overlap instead of following each other, the update's critical path.
    double K[N][kMaxRanges], w[N][kMaxRanges];
    for (int i = 0; i < k; ++i) {
      double v[N];
      for (int n = 0; n < N; ++n) v[n] = s.P(n, 0) + A[n][i];
      for (int q = 0; q < i; ++q)
        for (int n = 0; n < N; ++n) v[n] -= G[i * k + q] * w[n][q];
      for (int n = 0; n < N; ++n) w[n][i] = v[n] / G[i * k + i];
    }
    for (int i = k - 1; i >= 0; --i) {
      double v[N];
      for (int n = 0; n < N; ++n) v[n] = w[n][i];
      for (int q = i + 1; q < k; ++q)
        for (int n = 0; n < N; ++n) v[n] -= G[q * k + i] * K[n][q];
      for (int n = 0; n < N; ++n) K[n][i] = v[n] / G[i * k + i];
    }
    Vec Ky = Vec::Zero(), K1 = Vec::Zero();
    Mat AK = Mat::Zero(), KCK = Mat::Zero();
    for (int n = 0; n < N; ++n) {
      double kc[kMaxRanges];
      for (int i = 0; i < k; ++i) {
        Ky(n) += K[n][i] * y[i];
        K1(n) += K[n][i];
        double v = 0.0;
        for (int j = 0; j < k; ++j) v += K[n][j] * C[j * k + i];
        kc[i] = v;
      }
      for (int m = 0; m < N; ++m)
        for (int i = 0; i < k; ++i) {
          AK(n, m) += A[n][i] * K[m][i];
          KCK(n, m) += kc[i] * K[m][i];
        }
    }
    s.x += Ky;
    Mat Lm = Mat::Identity();
    Lm.col(0) -= K1;  // I - K H_x, H_x = 1 e0^T
    const Mat LAK = Lm * AK;
    s.P = Lm * s.P * Lm.transpose() - LAK - LAK.transpose() + KCK;
    if (s.Pxc.cols() > 0) {
      leftMultiplyInPlace<N>(Lm, s.Pxc);
      for (int i = 0; i < k; ++i) {
        const RangeResidual& r = ranges[i];
        for (int n = 0; n < N; ++n) {
          if (col[i] >= 0) s.Pxc(n, col[i]) -= (r.galileo ? se2 : sg2) * K[n][i];
          if (pos)
            for (int a = 0; a < 3; ++a) s.Pxc(n, pc + a) -= sp2 * K[n][i] * r.los[a];
          if (ggto && r.galileo) s.Pxc(n, tc) -= st2 * K[n][i];
        }
      }
    }
  }
  if (rate) {
    if (!(rate->variance_m2ps2 > 0.0)) throw NumericalError("clock measurement with a variance that is not > 0");
    const double S = s.P(1, 1) + rate->variance_m2ps2;
    const Vec K = s.P.col(1) / S;
    s.x += K * (rate->residual_mps - s.x(1));
    Mat Lm = Mat::Identity();
    Lm.col(1) -= K;
    s.P = Lm * s.P * Lm.transpose() + (rate->variance_m2ps2 * K) * K.transpose();
    if (s.Pxc.cols() > 0) leftMultiplyInPlace<N>(Lm, s.Pxc);
  }
  return s;
}

template struct ConsiderState<2>;
template struct ConsiderState<3>;
template Eigen::Matrix<double, 2, 2> clockTransition<2>(double);
template Eigen::Matrix<double, 3, 3> clockTransition<3>(double);
template Eigen::Matrix<double, 2, 2> clockProcessNoise<2>(const ClockModel&, const DriftRateNoise&, double);
template Eigen::Matrix<double, 3, 3> clockProcessNoise<3>(const ClockModel&, const DriftRateNoise&, double);
template ConsiderState<2> predict<2>(ConsiderState<2>, const ClockModel&, const DriftRateNoise&, Duration);
template ConsiderState<3> predict<3>(ConsiderState<3>, const ClockModel&, const DriftRateNoise&, Duration);
template ConsiderState<2> predict<2>(ConsiderState<2>, const Eigen::Matrix2d&, const Eigen::Matrix2d&, Duration);
template ConsiderState<3> predict<3>(ConsiderState<3>, const Eigen::Matrix3d&, const Eigen::Matrix3d&, Duration);
template ConsiderState<2> update<2>(ConsiderState<2>, const ConsiderLayout&, std::span<const RangeResidual>, const RateResidual*);
template ConsiderState<3> update<3>(ConsiderState<3>, const ConsiderLayout&, std::span<const RangeResidual>, const RateResidual*);
template void checkCovariance<2>(const Eigen::Matrix<double, 2, 2>&, const char*);
template void checkCovariance<3>(const Eigen::Matrix<double, 3, 3>&, const char*);

}  // namespace lnss::timing
