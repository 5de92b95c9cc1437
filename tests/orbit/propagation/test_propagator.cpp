// The RKF7(8) propagator (Integrator::Rkf78 forced; the ABM is tested in test_multistep.cpp). Oracle: the closed-form two-body motion (kepler.hpp,
// propagateTwoBody, Kepler's equation to 1e-15 rad) and the two-body energy integral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/orbit/propagator.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {
const Epoch kT0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
constexpr double kDeg = units::kDegree;

PropagatorSettings rkf78() {
  PropagatorSettings s;
  s.integrator = Integrator::Rkf78;
  return s;
}

double energy(const PosVel& x) {
  return x.velocity_mps.squaredNorm() / 2 - constants::kMoonGm_m3ps2 / x.position_m.norm();
}

struct TwoBodyRun {
  double max_pos_err_m = 0, max_energy_drift = 0;
  PropagationStatistics stats;
};

TwoBodyRun runTwoBody(const KeplerElements& k, double days, double out_step_s) {
  const TwoBodyForceModel f(constants::kMoonGm_m3ps2, kT0);
  const NumericalPropagator prop(f, rkf78());
  const PosVel x0 = keplerToCartesian(k, constants::kMoonGm_m3ps2);
  const PropagationResult res = prop.propagate(x0, Duration::days(days), Duration::seconds(out_step_s));
  TwoBodyRun out;
  out.stats = res.stats;
  const double e0 = energy(x0);
  for (const StateVector& s : res.samples) {
    const double dt = (s.epoch - kT0).toSeconds();
    const PosVel truth = propagateTwoBody(x0, constants::kMoonGm_m3ps2, dt);
    out.max_pos_err_m = std::max(out.max_pos_err_m, (s.pv.position_m - truth.position_m).norm());
    out.max_energy_drift = std::max(out.max_energy_drift, std::abs(energy(s.pv) / e0 - 1.0));
  }
  return out;
}
}  // namespace

TEST(NumericalPropagator, TwoBodyElfo61DaysAgainstClosedForm) {
  // Default RKF7(8) settings (abs 1e-5 m on [r, T v], rel 1e-12). ELFO: 61 revolutions of
  // 24 h, perilune 2925 km. The global error is mostly along track: each step's energy error
  // shifts the period, so the drift grows ~linearly to quadratically in time. Measured
  // (GCC 12, -O2): 5.1 m and |dE/E| 7.8e-10 after 61 days with ~1e4 steps. Bounds 20 m and
  // 5e-9 (4x and 6x, for compiler/FMA differences in the rounding of 1e4 steps); either is
  // far below what visibility needs (the gravity-model truncation moves a lunar orbit by km).
  const TwoBodyRun r = runTwoBody({9750.5e3, 0.7, 63.5 * kDeg, 0.0, 90 * kDeg, 0.0}, 61, 600);
  std::printf("ELFO two-body 61 d: max |dr| %.3e m, max |dE/E| %.2e, %lld steps (%lld rejected), %lld f-evals, step %.1f..%.1f s\n",
              r.max_pos_err_m, r.max_energy_drift, static_cast<long long>(r.stats.accepted_steps),
              static_cast<long long>(r.stats.rejected_steps), static_cast<long long>(r.stats.function_evaluations),
              r.stats.min_step_s, r.stats.max_step_s);
  EXPECT_LT(r.max_pos_err_m, 20.0);
  EXPECT_LT(r.max_energy_drift, 5e-9);
}

TEST(NumericalPropagator, TwoBodyLlo61DaysAgainstClosedForm) {
  // LLO: a = 1837.4 km, 1.97 h period, 743 revolutions, ~3.5e4 steps of ~150 s. Same argument
  // as the ELFO: measured 12.6 m and 1.9e-9; bounds 50 m and 1e-8.
  const TwoBodyRun r = runTwoBody({1837.4e3, 0.0, 28.5 * kDeg, 0.0, 0.0, 0.0}, 61, 600);
  std::printf("LLO  two-body 61 d: max |dr| %.3e m, max |dE/E| %.2e, %lld steps (%lld rejected), %lld f-evals, step %.1f..%.1f s\n",
              r.max_pos_err_m, r.max_energy_drift, static_cast<long long>(r.stats.accepted_steps),
              static_cast<long long>(r.stats.rejected_steps), static_cast<long long>(r.stats.function_evaluations),
              r.stats.min_step_s, r.stats.max_step_s);
  EXPECT_LT(r.max_pos_err_m, 50.0);
  EXPECT_LT(r.max_energy_drift, 1e-8);
}

TEST(NumericalPropagator, OutputsLandExactlyOnTheGrid) {
  const TwoBodyForceModel f(constants::kMoonGm_m3ps2, kT0);
  const NumericalPropagator prop(f, rkf78());
  const PosVel x0 = keplerToCartesian({4737.4e3, 0.0, 75 * kDeg, 90 * kDeg, 0.0, 0.0}, constants::kMoonGm_m3ps2);
  const PropagationResult res = prop.propagate(x0, Duration::seconds(3630), Duration::seconds(60));
  ASSERT_EQ(res.samples.size(), 62u);  // 0, 60, ..., 3600 and the end at 3630
  for (std::size_t k = 0; k + 1 < res.samples.size(); ++k)
    EXPECT_EQ((res.samples[k].epoch - kT0).toSeconds(), 60.0 * static_cast<double>(k));
  EXPECT_EQ((res.samples.back().epoch - kT0).toSeconds(), 3630.0);
  EXPECT_EQ(res.samples.front().pv.position_m, x0.position_m);
  EXPECT_EQ(res.samples.back().frame, FrameId::MoonInertial);
}

TEST(NumericalPropagator, BackwardsMatchesClosedFormAndRoundTrips) {
  // One day backwards against the closed form (the forward runs scaled to one revolution:
  // ~0.1 m; bound 0.5 m), and forward-then-back to the start (twice that).
  const TwoBodyForceModel f(constants::kMoonGm_m3ps2, kT0);
  const NumericalPropagator prop(f, rkf78());
  const PosVel x0 = keplerToCartesian({9750.5e3, 0.7, 63.5 * kDeg, 0.0, 90 * kDeg, 1.0}, constants::kMoonGm_m3ps2);
  const PropagationResult back = prop.propagate(x0, Duration::days(-1), Duration::seconds(3600));
  ASSERT_EQ(back.samples.size(), 25u);
  EXPECT_EQ((back.samples.back().epoch - kT0).toSeconds(), -86400.0);
  const PosVel truth = propagateTwoBody(x0, constants::kMoonGm_m3ps2, -86400.0);
  EXPECT_LT((back.samples.back().pv.position_m - truth.position_m).norm(), 0.5);
  const PosVel x1 = prop.propagateTo(x0, 0.0, 86400.0);
  PropagationStatistics st;
  const PosVel again = prop.propagateTo(x1, 86400.0, 0.0, &st);
  EXPECT_LT((again.position_m - x0.position_m).norm(), 1.0);
  EXPECT_GT(st.accepted_steps, 10);
  EXPECT_GT(st.function_evaluations, 13 * st.accepted_steps - 1);
}

TEST(NumericalPropagator, ImpactThrowsNumericalErrorNamingTheEpoch) {
  // Perilune 1692 km < 1728 km: starting at apolune (M = 180 deg), impact within half an orbit.
  const TwoBodyForceModel f(constants::kMoonGm_m3ps2, kT0);
  const NumericalPropagator prop(f, rkf78());
  const PosVel x0 = keplerToCartesian({1800e3, 0.06, 28.5 * kDeg, 0.0, 0.0, 180 * kDeg}, constants::kMoonGm_m3ps2);
  try {
    prop.propagate(x0, Duration::days(1), Duration::seconds(60));
    FAIL() << "no impact detected";
  } catch (const NumericalError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("impact"), std::string::npos) << w;
    EXPECT_NE(w.find("2025-11-09T0"), std::string::npos) << w;
  }
}

TEST(PropagatorSettings, ValidateRejectsNonsense) {
  PropagatorSettings s;
  s.abs_tol_m = -1;
  s.max_step_s = 0;
  EXPECT_THROW(s.validate(), InputError);
  const TwoBodyForceModel f(constants::kMoonGm_m3ps2, kT0);
  EXPECT_THROW(NumericalPropagator(f, s), InputError);
}
