// ErfaEphemeris: eraEpv00 (Earth) and eraMoon98 (Moon).
#include <erfa.h>
#include <erfam.h>

#include <cmath>

#include "body_states.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/ephemeris.hpp"

namespace lnss {
namespace {

constexpr double kAu_m = units::kAstronomicalUnit;
constexpr double kAuPerDay_mps = units::kAstronomicalUnit / units::kDay;

PosVel fromErfa(const double pv[2][3]) {
  PosVel s;
  for (int i = 0; i < 3; ++i) {
    s.position_m[i] = pv[0][i] * kAu_m;
    s.velocity_mps[i] = pv[1][i] * kAuPerDay_mps;
  }
  return s;
}

}  // namespace

PosVel ErfaEphemeris::state(Body target, Body center, const Epoch& t) const {
  if (target == center) return {};
  const Jd2 tdb = t.toJd2(TimeScale::TDB);
  // eraEpv00 was fitted over 1900-2100 (it warns beyond 100 Julian years from J2000); apply
  // the same span to every pair, Moon included, so coverage does not depend on the bodies.
  if (std::fabs((tdb.jd1 - ERFA_DJ00) + tdb.jd2) > ERFA_DJC) {
    throw CoverageError("ERFA eraEpv00/eraMoon98", t.toIso8601(TimeScale::TDB) + " TDB",
                        "J2000 +/- 100 Julian years (1900-2100), the span eraEpv00 was fitted to");
  }
  const auto needs = ephem_detail::needsFor(target, center);
  ephem_detail::GeocentricStates s;
  if (needs.sun || needs.ssb) {
    double pvh[2][3];
    double pvb[2][3];
    eraEpv00(tdb.jd1, tdb.jd2, pvh, pvb);  // status checked above (span)
    s.g[ephem_detail::index(Body::Sun)] = -fromErfa(pvh);
    s.g[ephem_detail::index(Body::SolarSystemBarycenter)] = -fromErfa(pvb);
  }
  if (needs.moon) {
    double pv[2][3];
    eraMoon98(tdb.jd1, tdb.jd2, pv);
    s.setMoon(fromErfa(pv));
  }
  return s.relative(target, center);
}

}  // namespace lnss
