// lnss/pipeline/lnss_orbit.hpp — an LNSS satellite's orbit, from its typed settings.
//
// Settings -> factory -> object (Tudat): a scene's [[lnss]] table is a scene::OrbitSettings
// variant; makeLnssOrbit turns it into an LnssOrbit, and it is the only place in lnss that
// switches on the orbit kind. Every kind answers the same questions: how it is modelled, its
// trajectory over a span, one state at an epoch, and a nominal period (for pictures).
//
//   const LnssOrbit& elfo = env.lnss("ELFO");
//   orbit::Trajectory t = elfo.propagate(start, stop, Duration::seconds(60));  // seconds of work
//   std::string m = elfo.model();                                             // cheap
#pragma once

#include <memory>
#include <string>

#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/orbit/gravity_field.hpp"
#include "lnss/orbit/lunar_force_model.hpp"
#include "lnss/orbit/propagator.hpp"
#include "lnss/orbit/trajectory.hpp"
#include "lnss/scene/scene.hpp"

namespace lnss::pipeline {

//! What every LNSS orbit is flown with: the scene's ephemeris, frames and [propagation].
//! References: the Environment that owns these outlives the orbits it builds.
struct OrbitDynamics {
  const Ephemeris& ephemeris;
  const FrameService& frames;
  const orbit::GravityField& gravity;  //!< already truncated to the scene's degree and order
  orbit::ForceModelSettings force;
  orbit::PropagatorSettings propagator;
  bool two_body = false;               //!< [propagation] model = "two-body"
  std::string scene_file;              //!< for messages
};

//! [propagation] -> the propagator settings (integrator, RKF7(8) tolerances, ABM step bound);
//! the rest keeps PropagatorSettings' defaults.
orbit::PropagatorSettings propagatorSettings(const scene::PropagationChoice& p);

//! One LNSS satellite's orbit. Immutable; every method is const and thread-safe.
class LnssOrbit {
 public:
  virtual ~LnssOrbit() = default;
  const std::string& name() const { return name_; }
  //! One line saying how the orbit is modelled, for provenance (cheap).
  virtual std::string model() const = 0;
  /*! The trajectory (MoonInertial) sampled every `step` over [start, stop] (stop included):
   *  numerical propagation, the two-body closed form, the NRHO design flown in the model it was
   *  corrected in, or an OEM file's own interpolation. Seconds of work for 61 days: build it once
   *  and keep it (nothing is cached). CoverageError where an OEM does not cover the span. */
  virtual orbit::Trajectory propagate(const Epoch& start, const Epoch& stop, const Duration& step) const = 0;
  //! One MoonInertial state at t: integrates from the orbit's epoch (an NRHO is designed over a
  //! two-week arc around t). Seconds of work: for a few epochs, not for a time series.
  virtual PosVel propagateTo(const Epoch& t) const = 0;
  //! A period to draw one revolution by [s]: the two-body period of the initial state (a day if
  //! it is unbound), the CR3BP halo's period for an NRHO (cheap: computed at construction).
  virtual Duration nominalPeriod() const = 0;

 protected:
  explicit LnssOrbit(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

/*! The orbit of one [[lnss]] satellite. Reads (and so checks) an OEM file here, so a bad file
 *  fails at scene load with its file and line (InputError, exit 2); every other kind costs
 *  microseconds until propagated (an NRHO: the CR3BP continuation for its period, ~ms). */
std::unique_ptr<const LnssOrbit> makeLnssOrbit(const scene::LnssSatellite& satellite, const OrbitDynamics& dynamics);

//! The MoonInertial state of Keplerian elements at their epoch (the elements refer to their
//! frame's axes frozen at that epoch).
PosVel keplerianToMoonInertial(const scene::KeplerianOrbit& elements, const FrameService& frames);

}  // namespace lnss::pipeline
