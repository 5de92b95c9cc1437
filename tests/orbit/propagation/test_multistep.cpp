// The fixed-step Adams-Bashforth-Moulton propagator (Integrator::Abm) and the Auto choice.
// Oracles: the closed-form two-body motion (kepler.hpp, propagateTwoBody, Kepler's equation to
// 1e-15 rad), the method's own order (the error falls as h^q), and, for the full lunar model,
// RKF7(8) at abs 1e-8 m / rel 1e-14 (the accuracy reference of README.md, "Multistep").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/orbit/propagator.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {
const Epoch kT0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
constexpr double kDeg = units::kDegree;
constexpr double kGm = constants::kMoonGm_m3ps2;
const KeplerElements kLlo{1837.4e3, 0.0, 28.5 * kDeg, 0.0, 0.0, 0.0};
const KeplerElements kEccentric{3000e3, 0.3, 60 * kDeg, 20 * kDeg, 45 * kDeg, 0.5};  // perilune 2100 km

PropagatorSettings abm(double step_s = 0.0) {
  PropagatorSettings s;
  s.integrator = Integrator::Abm;
  s.abm_step_s = step_s;
  return s;
}

// Largest |r - r_closed_form| over the samples of a two-body run from x0 at kT0 [m].
double maxClosedFormError(const PropagationResult& res, const PosVel& x0) {
  double err = 0;
  for (const StateVector& sv : res.samples)
    err = std::max(err, (sv.pv.position_m - propagateTwoBody(x0, kGm, (sv.epoch - kT0).toSeconds()).position_m).norm());
  return err;
}

double maxTwoBodyError(const PropagatorSettings& s, const KeplerElements& k, double days, double out_step_s,
                       PropagationStatistics* stats = nullptr) {
  const TwoBodyForceModel f(kGm, kT0);
  const PosVel x0 = keplerToCartesian(k, kGm);
  const PropagationResult res = NumericalPropagator(f, s).propagate(x0, Duration::days(days), Duration::seconds(out_step_s));
  if (stats) *stats = res.stats;
  return maxClosedFormError(res, x0);
}
}  // namespace

TEST(AbmPropagator, TwoBodyLlo61DaysAgainstClosedForm) {
  // Default ABM (order 10, PEC) at its automatic step: tau_p = r/v = 1124.8 s, /56 = 20.09 s,
  // so 20 s on the 600 s grid. Measured (GCC 12, -O2): 1.4 mm after 61 days (743 revolutions),
  // 263 521 steps with one evaluation each (RKF7(8) at its default: 12.6 m, 457 k evaluations).
  // Bound 1 cm (7x, for compiler/FMA differences in the rounding of 2.6e5 steps).
  PropagationStatistics st;
  const double err = maxTwoBodyError(abm(), kLlo, 61, 600, &st);
  std::printf("ABM LLO two-body 61 d: max |dr| %.3e m, %lld steps, %lld f-evals, h %.2f s\n", err,
              static_cast<long long>(st.accepted_steps), static_cast<long long>(st.function_evaluations), st.fixed_step_s);
  EXPECT_LT(err, 1e-2);
  EXPECT_EQ(st.integrator, Integrator::Abm);
  EXPECT_DOUBLE_EQ(st.fixed_step_s, 20.0);
  // One evaluation per step, plus the RKF7(8) start (< 1000 evaluations).
  EXPECT_LT(st.function_evaluations, st.accepted_steps + 1000);
}

TEST(AbmPropagator, TwoBodyEccentricOrbitAgainstClosedForm) {
  // e = 0.3, a = 3000 km (period 4.6 h, perilune 2100 km), 10 days, forced ABM at the automatic
  // step (tau_p = r_p / v_p = 1205 s -> 21.5 s, 600 s / 28 = 21.43 s on the 600 s grid).
  // Measured: 0.033 mm; bound 0.5 mm (15x, rounding of 4e4 steps).
  PropagationStatistics st;
  const double err = maxTwoBodyError(abm(), kEccentric, 10, 600, &st);
  std::printf("ABM e=0.3 two-body 10 d: max |dr| %.3e m, h %.2f s\n", err, st.fixed_step_s);
  EXPECT_LT(err, 5e-4);
  EXPECT_DOUBLE_EQ(st.fixed_step_s, 600.0 / 28);
}

TEST(AbmPropagator, ErrorFallsWithTheOrderOfTheMethod) {
  // The weights' own check: on the e = 0.3 orbit over 2 days the error at h = 100 s and 50 s
  // must fall as h^p with p near the order (predictor 10, corrector 11). Measured p = 11.6
  // (9.4 between 75 and 50 s: both pre-asymptotic, 50 s is already at 1.7e-5 m); accept 8..14.
  // A wrong weight would make the method first order or worse (p <= 1).
  PropagatorSettings s = abm(100.0);
  const double e100 = maxTwoBodyError(s, kEccentric, 2, 600);
  s.abm_step_s = 50.0;
  const double e50 = maxTwoBodyError(s, kEccentric, 2, 600);
  const double p = std::log2(e100 / e50);
  std::printf("ABM order check: |dr| %.3e m at 100 s, %.3e m at 50 s, p = %.2f\n", e100, e50, p);
  EXPECT_GT(p, 8.0);
  EXPECT_LT(p, 14.0);
}

TEST(AbmPropagator, PeceIsAsAccurateAsPec) {
  // PECE re-evaluates the corrected state: two evaluations per step, error of the same order
  // (two-body LLO at 20 s for 10 days, both well below 1 mm).
  PropagatorSettings s = abm(20.0);
  PropagationStatistics pec, pece;
  const double e_pec = maxTwoBodyError(s, kLlo, 10, 600, &pec);
  s.abm_pece = true;
  const double e_pece = maxTwoBodyError(s, kLlo, 10, 600, &pece);
  EXPECT_LT(e_pec, 1e-3);
  EXPECT_LT(e_pece, 1e-3);
  EXPECT_NEAR(static_cast<double>(pece.function_evaluations - pec.function_evaluations),
              static_cast<double>(pec.accepted_steps), 100.0);
}

TEST(AbmPropagator, FullModelLlo2DaysAgainstTightRkf78) {
  // GL0660B 50x50 + Earth + Sun (ERFA), the LLO, 2 days on the product's 300 s nodes.
  // Oracle: RKF7(8) at abs 1e-8 m, rel 1e-14 (it agrees with 1e-10 / 1e-15 to 1 mm here).
  // Measured: ABM default (20 s) 0.108 m, growing linearly (2 mm after 1 h; at 10 s it is
  // 1 mm, the reference's level), RKF7(8) default 2.37 m with 3x the evaluations. Bounds:
  // 0.3 m, and 10x closer than the old default (measured 22x); 61-day figures in README.md.
  const ErfaEphemeris eph;
  ForceModelSettings fs;
  const LunarForceModel f(fs, eph, kT0, kT0 + Duration::days(2));
  const PosVel x0 = keplerToCartesian(kLlo, kGm);
  PropagatorSettings tight;
  tight.integrator = Integrator::Rkf78;
  tight.abs_tol_m = 1e-8;
  tight.rel_tol = 1e-14;
  PropagatorSettings old_default;
  old_default.integrator = Integrator::Rkf78;
  const Duration span = Duration::days(2), step = Duration::seconds(300);
  const PropagationResult ref = NumericalPropagator(f, tight).propagate(x0, span, step);
  const PropagationResult a = NumericalPropagator(f, PropagatorSettings{}).propagate(x0, span, step);
  const PropagationResult o = NumericalPropagator(f, old_default).propagate(x0, span, step);
  ASSERT_EQ(a.samples.size(), ref.samples.size());
  ASSERT_EQ(o.samples.size(), ref.samples.size());
  double da = 0, dold = 0;
  for (std::size_t k = 0; k < ref.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].epoch, ref.samples[k].epoch);
    da = std::max(da, (a.samples[k].pv.position_m - ref.samples[k].pv.position_m).norm());
    dold = std::max(dold, (o.samples[k].pv.position_m - ref.samples[k].pv.position_m).norm());
  }
  std::printf("LLO full model 2 d vs RKF7(8) 1e-8/1e-14: ABM %.3e m (%lld evals), RKF7(8) default %.3e m (%lld evals)\n",
              da, static_cast<long long>(a.stats.function_evaluations), dold,
              static_cast<long long>(o.stats.function_evaluations));
  EXPECT_EQ(a.stats.integrator, Integrator::Abm);
  EXPECT_LT(da, 0.3);
  EXPECT_LT(10 * da, dold);
  EXPECT_LT(a.stats.function_evaluations, o.stats.function_evaluations / 2);
}

TEST(AbmPropagator, OutputsOnTheGridAndAnEndOffIt) {
  // 3630 s with 60 s outputs: h = 20 s divides 60 s; the last 30 s are flown by RKF7(8).
  // Oracle: closed form (two-body), 1 mm.
  const TwoBodyForceModel f(kGm, kT0);
  const PosVel x0 = keplerToCartesian(kLlo, kGm);
  const PropagationResult res = NumericalPropagator(f, abm()).propagate(x0, Duration::seconds(3630), Duration::seconds(60));
  ASSERT_EQ(res.samples.size(), 62u);
  for (std::size_t k = 0; k + 1 < res.samples.size(); ++k)
    EXPECT_EQ((res.samples[k].epoch - kT0).toSeconds(), 60.0 * static_cast<double>(k));
  EXPECT_EQ((res.samples.back().epoch - kT0).toSeconds(), 3630.0);
  EXPECT_EQ(res.samples.front().pv.position_m, x0.position_m);
  EXPECT_LT(maxClosedFormError(res, x0), 1e-3);
  EXPECT_EQ(res.stats.integrator, Integrator::Abm);
}

TEST(AbmPropagator, BackwardsMatchesClosedForm) {
  // One day backwards (h = -20 s): the formulas hold for a negative step. Closed form, 1 mm
  // (one day forwards measured 0.02 mm).
  const TwoBodyForceModel f(kGm, kT0);
  const PosVel x0 = keplerToCartesian(kLlo, kGm);
  const PropagationResult back = NumericalPropagator(f, abm()).propagate(x0, Duration::days(-1), Duration::seconds(300));
  ASSERT_EQ(back.samples.size(), 289u);
  EXPECT_EQ((back.samples.back().epoch - kT0).toSeconds(), -86400.0);
  EXPECT_LT(maxClosedFormError(back, x0), 1e-3);
  EXPECT_EQ(back.stats.integrator, Integrator::Abm);
}

TEST(AbmPropagator, ShortSpansAndPropagateToUseRkf78) {
  // Fewer than 2 q = 20 steps: RKF7(8) flies the span; propagateTo always uses RKF7(8).
  const TwoBodyForceModel f(kGm, kT0);
  const PosVel x0 = keplerToCartesian(kLlo, kGm);
  const NumericalPropagator prop(f, abm());
  EXPECT_EQ(prop.propagate(x0, Duration::seconds(300), Duration::seconds(60)).stats.integrator, Integrator::Rkf78);
  PropagationStatistics st;
  prop.propagateTo(x0, 0.0, 86400.0, &st);
  EXPECT_EQ(st.integrator, Integrator::Rkf78);
}

TEST(AbmPropagator, ImpactThrowsNumericalErrorNamingTheEpoch) {
  // The RKF7(8) test's orbit (perilune 1692 km < 1728 km), flown by the ABM.
  const TwoBodyForceModel f(kGm, kT0);
  const PosVel x0 = keplerToCartesian({1800e3, 0.06, 28.5 * kDeg, 0.0, 0.0, 180 * kDeg}, kGm);
  try {
    NumericalPropagator(f, abm(20.0)).propagate(x0, Duration::days(1), Duration::seconds(60));
    FAIL() << "no impact detected";
  } catch (const NumericalError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("impact on the Moon"), std::string::npos) << w;
    EXPECT_NE(w.find("2025-11-09T0"), std::string::npos) << w;
  }
}

TEST(AbmPropagator, AutoPicksAbmUpToEccentricityOneHalf) {
  PropagatorSettings s;  // Auto
  EXPECT_EQ(integratorFor(s, keplerToCartesian(kLlo, kGm)), Integrator::Abm);
  EXPECT_EQ(integratorFor(s, keplerToCartesian({4737.4e3, 0.0, 75 * kDeg, 90 * kDeg, 0.0, 0.0}, kGm)), Integrator::Abm);
  EXPECT_EQ(integratorFor(s, keplerToCartesian({3000e3, 0.49, 63.5 * kDeg, 0.0, 90 * kDeg, 0.0}, kGm)), Integrator::Abm);
  EXPECT_EQ(integratorFor(s, keplerToCartesian({9750.5e3, 0.7, 63.5 * kDeg, 0.0, 90 * kDeg, 0.0}, kGm)), Integrator::Rkf78);
  EXPECT_EQ(integratorFor(s, PosVel{{2000e3, 0.0, 0.0}, {0.0, 3000.0, 0.0}}), Integrator::Rkf78);  // unbound
  // tau_p / 56: the LLO 1124.8 s / 56, the PCO (4737.4 km) 4656.9 s / 56.
  EXPECT_NEAR(abmStepFor(s, keplerToCartesian(kLlo, kGm)), 1837.4e3 / std::sqrt(kGm / 1837.4e3) / 56, 1e-9);
  EXPECT_NEAR(abmStepFor(s, keplerToCartesian({4737.4e3, 0.0, 75 * kDeg, 90 * kDeg, 0.0, 0.0}, kGm)), 83.16, 0.01);
  s.abm_step_s = 30.0;
  EXPECT_EQ(abmStepFor(s, keplerToCartesian(kLlo, kGm)), 30.0);
  s.integrator = Integrator::Rkf78;
  EXPECT_EQ(integratorFor(s, keplerToCartesian(kLlo, kGm)), Integrator::Rkf78);
  EXPECT_EQ(integratorDescription(s, keplerToCartesian(kLlo, kGm)), "RKF7(8) (Boost.Odeint)");
  EXPECT_EQ(integratorDescription(PropagatorSettings{}, keplerToCartesian(kLlo, kGm)),
            "Adams-Bashforth-Moulton 10 PEC, h <= 20.1 s, RKF7(8) start");
}

TEST(AbmPropagator, ValidateRejectsNonsense) {
  for (auto bad : {+[](PropagatorSettings& s) { s.abm_order = 3; }, +[](PropagatorSettings& s) { s.abm_order = 17; },
                   +[](PropagatorSettings& s) { s.abm_step_s = -1; }, +[](PropagatorSettings& s) { s.abm_steps_per_radian = 0; },
                   +[](PropagatorSettings& s) { s.auto_max_eccentricity = 1.0; },
                   +[](PropagatorSettings& s) { s.integrator = static_cast<Integrator>(7); }}) {
    PropagatorSettings s;
    bad(s);
    EXPECT_THROW(s.validate(), InputError);
  }
  PropagatorSettings s;
  s.abm_order = 2;
  try {
    s.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("abm_order"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(PropagatorSettings{}.validate());
}
