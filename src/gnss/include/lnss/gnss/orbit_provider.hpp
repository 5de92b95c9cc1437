// lnss/gnss/orbit_provider.hpp — the one interface every GPS orbit source implements.
//
// Concept (Orekit's PVCoordinatesProvider, narrowed to GPS): given a PRN and an instant, return
// the satellite's position and velocity. Implemented by AlmanacConstellation (YUMA/SEM almanacs,
// almanac.hpp), BroadcastConstellation (RINEX navigation, rinex_nav.hpp) and Sp3Table (precise
// orbits, sp3.hpp). Code that only needs "where is GPS PRN n" sees this interface, nothing else.
//
// Conventions: ECEF = ITRF axes (WGS84 for almanac and broadcast orbits, the SP3 header's IGS
// realisation for precise ones), Earth-centred. Position in metres, velocity in m/s *relative to
// the rotating Earth frame* (the time derivative of the ECEF position). The Epoch is any instant;
// implementations read it in GPST.
//
//   AlmanacConstellation gps(readYuma(path, {.week_reference = t0}));
//   const GpsOrbitProvider& orbits = gps;
//   for (int prn : orbits.prns()) {
//     PosVel s = orbits.stateEcef(prn, t0);    // s.position_m in ITRF, metres
//   }
#pragma once

#include <vector>

#include "lnss/core/state.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss::gnss {

class GpsOrbitProvider {
 public:
  virtual ~GpsOrbitProvider() = default;

  /*! ECEF (ITRF) position [m] and velocity [m/s] of GPS PRN `prn` at `t`.
   *  Throws CoverageError if the provider has no data for that PRN at that instant (an unknown
   *  PRN included). */
  virtual PosVel stateEcef(int prn, const Epoch& t) const = 0;

  //! The PRNs this provider can answer for, ascending.
  virtual std::vector<int> prns() const = 0;
};

}  // namespace lnss::gnss
