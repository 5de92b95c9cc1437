// lnss/ephem/central_bodies.hpp — an Ephemeris seen by the frames module.
//
// FrameService needs the Moon relative to the Earth and the Earth relative to the solar-system
// barycentre (for Moon-centred and barycentric frames); this adapter serves both from any
// Ephemeris backend. It holds a pointer: the Ephemeris must outlive it.
//
//   ErfaEphemeris eph;
//   EphemerisBodyStates bodies(eph);
//   FrameService frames(bodies);
#pragma once

#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"

namespace lnss {

class EphemerisBodyStates final : public CentralBodyStates {
 public:
  explicit EphemerisBodyStates(const Ephemeris& eph) : eph_(&eph) {}
  PosVel moonFromEarth(const Epoch& t) const override {
    return eph_->state(Body::Moon, Body::Earth, t);
  }
  PosVel earthFromSsb(const Epoch& t) const override {
    return eph_->state(Body::Earth, Body::SolarSystemBarycenter, t);
  }

 private:
  const Ephemeris* eph_;
};

}  // namespace lnss
