// lnss/orbit/state_provider.hpp — the seam through which the rest of lnss asks "where is it?".
//
// Concept (Orekit's PVCoordinatesProvider, STYLE.md convention 5): anything that can answer a
// position and velocity at an epoch — a sampled Trajectory (OEM table), a Kepler or numerical
// propagator, an ephemeris — implements this one small interface. Visibility, link and render
// code see only StateProvider.
//
// Conventions: the state is expressed in the provider's fixed frame(), whose origin and axes are
// those of lnss::FrameId (frames.hpp); metres and metres per second. A provider answers inside
// the span it covers and throws lnss::CoverageError outside it (no silent extrapolation).
//
//   const lnss::orbit::StateProvider& p = trajectory;        // any implementation
//   lnss::StateVector s{t, p.frame(), p.state(t)};
//   lnss::StateVector m = frames.convert(s, lnss::FrameId::MoonPA);
#pragma once

#include "lnss/core/state.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss::orbit {

class StateProvider {
 public:
  virtual ~StateProvider() = default;
  //! Position [m] and velocity [m/s] at `t` in frame(); throws CoverageError outside the span.
  virtual PosVel state(const Epoch& t) const = 0;
  //! The frame (origin and axes) of every state this provider returns.
  virtual FrameId frame() const = 0;
};

}  // namespace lnss::orbit
