// CR3BP kernels and the L2 southern halo continuation. Oracles: a central-difference
// Jacobian of the flow (STM), the Jacobi integral (conservation), the closed-form quintic of
// Szebehely (1967) for L2, periodicity of the corrected orbit (it must return to itself), and
// the published character of the 4500 km member (DESIGN.md: period ~6.95-7.0 d, apolune
// ~73,000 km; Zimovan-Spreen et al. 2020 Fig. 5 for the family's trend).
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/cr3bp.hpp"

using namespace lnss;
using namespace lnss::orbit;

namespace {
const Cr3bpSystem& sys() {
  static const Cr3bpSystem s = Cr3bpSystem::earthMoon();
  return s;
}
const HaloOrbit& nrho4500() {
  static const HaloOrbit h = continueL2HaloToPerilune(sys(), HaloFamily::L2Southern, 4500e3);
  return h;
}
}  // namespace

TEST(Cr3bp, MassParameterFromDe430Gms) {
  // mu = GM_M / (GM_E + GM_M) with 4902.800066 and 398600.435436 km^3/s^2, computed here.
  EXPECT_NEAR(sys().mu, 4902.800066 / (398600.435436 + 4902.800066), 1e-15);
  EXPECT_NEAR(sys().time_s, std::sqrt(std::pow(384400e3, 3) / (3.98600435436e14 + 4.902800066e12)),
              1e-6);
}

TEST(Cr3bp, StmMatchesCentralDifferenceJacobianOfTheFlow) {
  const Cr3bpState x0 = nrho4500().apolune_nd + Cr3bpState(1e-3, 2e-3, 0, 1e-3, 0, -1e-3);
  const double tau = 1.2;  // most of the way to perilune and past it
  const Cr3bpStmState a = propagateCr3bpWithStm(sys().mu, x0, tau);
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Cr3bpState xp = x0, xm = x0;
    xp[j] += h;
    xm[j] -= h;
    const Cr3bpState col = (propagateCr3bp(sys().mu, xp, tau) - propagateCr3bp(sys().mu, xm, tau)) / (2 * h);
    // Central differences: truncation ~h^2 |d3x/dx0^3| and round-off ~1e-13 / h = 1e-7
    // (integration tolerance 1e-13); 1e-5 relative to the column's size bounds both.
    const double scale = std::max(1.0, a.stm.col(j).cwiseAbs().maxCoeff());
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.stm(i, j), col[i], 1e-5 * scale) << i << "," << j;
  }
}

TEST(Cr3bp, JacobiConstantConservedOverFivePeriods) {
  const HaloOrbit& h = nrho4500();
  const double c0 = jacobiConstant(sys().mu, h.apolune_nd);
  for (int k = 1; k <= 5; ++k) {
    // Position along the orbit departs after a few periods (unstable), C must not: RKF78 with
    // 1e-13 tolerances keeps |dC| ~1e-12 per period (measured 1e-12..1e-11); bound 1e-10.
    const Cr3bpState x = propagateCr3bp(sys().mu, h.apolune_nd, k * h.period_nd);
    EXPECT_NEAR(jacobiConstant(sys().mu, x), c0, 1e-10) << k;
  }
}

TEST(Cr3bp, L2IsTheClosedFormQuinticRoot) {
  // Szebehely (1967) sec. 4.5: gamma = distance L2 - Moon solves
  // g^5 + (3-mu) g^4 + (3-2mu) g^3 - mu g^2 - 2mu g - mu = 0; solved here by bisection.
  const double mu = sys().mu;
  auto q = [mu](double g) {
    return ((((g + (3 - mu)) * g + (3 - 2 * mu)) * g - mu) * g - 2 * mu) * g - mu;
  };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) (q(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
  EXPECT_NEAR(l2X_nd(mu), 1.0 - mu + 0.5 * (lo + hi), 1e-14);  // both at double round-off
  // Published value for the Earth-Moon L2 (mu = 0.01215): x = 1.155682 (rounded to 6 digits).
  EXPECT_NEAR(l2X_nd(mu), 1.155682, 1e-6);
}

TEST(Halo, Nrho4500ReturnsToItsInitialStateAfterOnePeriod) {
  const HaloOrbit& h = nrho4500();
  const Cr3bpStmState end = propagateCr3bpWithStm(sys().mu, h.apolune_nd, h.period_nd);
  // The corrector closes the half period to 1e-12 in xdot, zdot; the monodromy matrix
  // amplifies that by its largest eigenvalue (a few for this NRHO, checked below), so the
  // full-period return is bounded by 1e-9 in every component.
  EXPECT_LT((end.state - h.apolune_nd).cwiseAbs().maxCoeff(), 1e-9);
  const double lmax = end.stm.eigenvalues().cwiseAbs().maxCoeff();
  EXPECT_LT(lmax, 100.0);
  EXPECT_GT(lmax, 1.0);
}

TEST(Halo, Nrho4500IsTheSouthernMemberOfTheL2Family) {
  const HaloOrbit& h = nrho4500();
  const double period_d = h.period_nd * sys().time_s / units::kDay;
  EXPECT_NEAR(h.perilune_radius_m, 4500e3, 1e-3);  // the continuation target, to 1 mm
  EXPECT_GT(period_d, 6.95);  // DESIGN.md: about 6.95-7.0 d (measured 6.993 d)
  EXPECT_LT(period_d, 7.0);
  EXPECT_NEAR(h.apolune_radius_m, 73000e3, 1500e3);  // DESIGN.md: about 73,000 km (73,582)
  EXPECT_LT(h.apolune_nd[2], 0.0);   // southern: apolune below the Moon's orbital plane
  EXPECT_GT(h.perilune_nd[2], 0.0);  // perilune over the north pole
  EXPECT_GT(h.apolune_nd[0], 1.0 - sys().mu);  // on the L2 (far) side of the Moon
  EXPECT_LT(h.apolune_nd[0], l2X_nd(sys().mu));
  const HaloOrbit n = continueL2HaloToPerilune(sys(), HaloFamily::L2Northern, 4500e3);
  EXPECT_NEAR(n.apolune_nd[2], -h.apolune_nd[2], 1e-15);  // z -> -z mirror
}

TEST(Halo, HowellCorrectorRecoversTheOrbitFromAPerturbedGuess) {
  const HaloOrbit& h = nrho4500();
  Cr3bpState guess = h.apolune_nd;
  guess[0] += 2e-4;  // ~77 km
  guess[4] -= 2e-3;  // ~2 m/s
  const HaloOrbit c = correctHaloFixedZ(sys(), guess);
  // Same z0 fixes the same member; x0, ydot0 converge to 1e-12 closure: 1e-9 after the
  // conditioning of the 2x2 update.
  EXPECT_NEAR(c.apolune_nd[0], h.apolune_nd[0], 1e-9);
  EXPECT_NEAR(c.apolune_nd[4], h.apolune_nd[4], 1e-9);
  EXPECT_NEAR(c.period_nd, h.period_nd, 1e-9);
}

TEST(Halo, PeriluneTargetOutsideTheNrhoRangeIsAnInputError) {
  EXPECT_THROW(continueL2HaloToPerilune(sys(), HaloFamily::L2Southern, 1000e3), InputError);
}
