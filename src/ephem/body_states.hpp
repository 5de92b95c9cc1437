// Private helper of the ephem backends: every body's state relative to the Earth's centre.
//
// Each backend fills the geocentric states of the bodies it was asked about; a state of T
// relative to C is then G(T) - G(C). G(Earth) = 0 exactly, so Moon-Earth is the backend's own
// geocentric Moon bit for bit, and state(T, C) = -state(C, T) exactly.
#pragma once

#include <array>

#include "lnss/core/state.hpp"
#include "lnss/ephem/ephemeris.hpp"

namespace lnss::ephem_detail {

constexpr std::size_t index(Body b) { return static_cast<std::size_t>(b); }

//! Which geocentric inputs a (target, center) pair needs.
struct Needs {
  bool moon = false;  //!< Moon or EMB
  bool sun = false;
  bool ssb = false;
};

inline Needs needsFor(Body target, Body center) {
  Needs n;
  for (Body b : {target, center}) {
    n.moon |= (b == Body::Moon || b == Body::EarthMoonBarycenter);
    n.sun |= (b == Body::Sun);
    n.ssb |= (b == Body::SolarSystemBarycenter);
  }
  return n;
}

//! Geocentric states indexed by Body; fill moon/sun/ssb, then call finish().
struct GeocentricStates {
  std::array<PosVel, 5> g;

  void setMoon(const PosVel& moon_E) {
    g[index(Body::Moon)] = moon_E;
    const double f = 1.0 / (1.0 + kEarthMoonMassRatioDe431);
    g[index(Body::EarthMoonBarycenter)] = {f * moon_E.position_m, f * moon_E.velocity_mps};
  }
  PosVel relative(Body target, Body center) const {
    return g[index(target)] - g[index(center)];
  }
};

}  // namespace lnss::ephem_detail
