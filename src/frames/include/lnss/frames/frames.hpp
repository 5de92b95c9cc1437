// lnss/frames/frames.hpp — the closed set of reference frames and the one service that
// converts states between them.
//
// Rule (Orekit): "the transform from A to B maps A-coordinates to B-coordinates". Every frame
// has an origin and axes:
//
//   frame              origin  axes
//   ICRF               SSB     ICRS (BCRS coordinates)
//   GCRF               Earth   ICRS (GCRS; at our accuracy the same axes as ICRF)
//   MoonInertial       Moon    ICRS ("Moon-centred inertial", MCI)
//   ITRF               Earth   ITRS: IAU 2006/2000A, CIO based (eraC2t06a), EOP optional
//   TEME               Earth   true equator, mean equinox of date (SGP4 output; Vallado 2006)
//   MoonME             Moon    lunar mean-Earth/polar axis, IAU WGCCRE 2009 rotation model
//   MoonPA             Moon    lunar principal axes: MoonME rotated by the DE440 PA->ME angles
//   EarthMoonRotating  Moon    x along the Earth->Moon vector, z along the Moon's orbital
//                              angular momentum about Earth, y = z x x (the paper's frame)
//
// Positions [m], velocities [m/s]. Velocities include the frame rotation (transport term)
// and the origin's motion. Ephemeris data (where the Moon and SSB are) come from a
// CentralBodyStates provider, so this module never loads files.
//
//   FrameService frames(ephemeris_adapter);               // + EopSettings if wanted
//   StateVector s{t, FrameId::GCRF, {r_m, v_mps}};
//   StateVector m = frames.convert(s, FrameId::MoonInertial);
//   Eigen::Matrix3d R_ME_G = frames.rotation(FrameId::GCRF, FrameId::MoonME, t);
#pragma once

#include <Eigen/Core>
#include <string_view>

#include "lnss/core/state.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss {

enum class FrameId { ICRF, GCRF, MoonInertial, ITRF, TEME, MoonME, MoonPA, EarthMoonRotating };

std::string_view toString(FrameId frame);
//! Parses "ICRF", "GCRF", "MoonInertial" (or "MCI"), "ITRF", "TEME", "MoonME", "MoonPA",
//! "EarthMoonRotating"; throws InputError otherwise.
FrameId frameIdFromString(std::string_view name);

//! A state that carries its frame and epoch; mixing frames or epochs is an error.
struct StateVector {
  Epoch epoch;
  FrameId frame = FrameId::GCRF;
  PosVel pv;
};

//! What the frame service needs from an ephemeris (implemented in lnss::ephem).
class CentralBodyStates {
 public:
  virtual ~CentralBodyStates() = default;
  //! Moon relative to Earth, ICRF axes.
  virtual PosVel moonFromEarth(const Epoch& t) const = 0;
  //! Earth relative to the solar-system barycentre, ICRF axes.
  virtual PosVel earthFromSsb(const Epoch& t) const = 0;
};

//! Earth orientation parameters, constant over a run (zero by default: UT1 = UTC, no polar
//! motion). Enough for visibility at the metre level; a table can replace it later.
struct EopSettings {
  double ut1_minus_utc_s = 0.0;  //!< dUT1 [s]
  double xp_rad = 0.0;           //!< polar motion x [rad]
  double yp_rad = 0.0;           //!< polar motion y [rad]
  void validate() const;
};

//! A rigid transform: x_to = R x_from + t, v_to = R v_from + Rdot x_from + t_dot.
struct FrameTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();       //!< R
  Eigen::Matrix3d rotation_rate = Eigen::Matrix3d::Zero();      //!< dR/dt [1/s]
  PosVel translation;                                           //!< t [m], t_dot [m/s]

  PosVel apply(const PosVel& x) const;
  FrameTransform inverse() const;
  //! (this * other)(x) = this(other(x)).
  FrameTransform compose(const FrameTransform& other) const;
};

class FrameService {
 public:
  explicit FrameService(const CentralBodyStates& bodies, EopSettings eop = {});

  //! The transform mapping `from`-coordinates to `to`-coordinates at `t`.
  FrameTransform transform(FrameId from, FrameId to, const Epoch& t) const;
  //! Only the rotation part (cheaper: no ephemeris lookup unless EarthMoonRotating is involved).
  Eigen::Matrix3d rotation(FrameId from, FrameId to, const Epoch& t) const;
  StateVector convert(const StateVector& s, FrameId to) const;
  PosVel convert(const PosVel& pv, FrameId from, FrameId to, const Epoch& t) const;

  const EopSettings& eop() const { return eop_; }

 private:
  //! The transform from `frame` to GCRF (the hub).
  FrameTransform toGcrf(FrameId frame, const Epoch& t, bool rotation_only) const;
  const CentralBodyStates* bodies_;
  EopSettings eop_;
};

// ---- pure rotation models, usable on their own -------------------------------------------

//! GCRS -> ITRS matrix (IAU 2006/2000A, CIO based, eraC2t06a) and its time derivative
//! from the Earth rotation angle rate. UT1 = UTC + eop.ut1_minus_utc_s.
void gcrsToItrs(const Epoch& t, const EopSettings& eop, Eigen::Matrix3d& R, Eigen::Matrix3d& Rdot);
//! TEME -> ITRS (Vallado et al. 2006, AIAA 2006-6753 §"TEME"): W * R3(GMST82(UT1)).
void temeToItrs(const Epoch& t, const EopSettings& eop, Eigen::Matrix3d& R, Eigen::Matrix3d& Rdot);
//! ICRF -> Moon mean-Earth axes from the IAU WGCCRE 2009 model (Archinal et al. 2011,
//! Table 2), and its derivative.
void icrfToMoonMe(const Epoch& t, Eigen::Matrix3d& R, Eigen::Matrix3d& Rdot);
//! The celestial axes of the classical equator and equinox, for files that use them (CCSDS OEM
//! REF_FRAME EME2000, MOD, TOD), as GCRS -> that frame matrices, IAU 2006/2000A (ERFA; IERS
//! Conventions 2010 §5.5): the constant frame bias B to the mean equator and equinox of J2000
//! (EME2000: eraBp06's rb, 23 mas), the bias-precession P B to the mean of date t (MOD: rbp),
//! and bias-precession-nutation N P B to the true equator and equinox of date (TOD: eraPnm06a),
//! t in TT.
Eigen::Matrix3d gcrsToEme2000();
Eigen::Matrix3d gcrsToMeanOfDate(const Epoch& t);
Eigen::Matrix3d gcrsToTrueOfDate(const Epoch& t);
//! Constant MoonME -> MoonPA rotation (DE440, Park et al. 2021; NAIF moon_de440_200625.tf).
Eigen::Matrix3d moonMeToPa();
//! The IAU lunar pole and prime meridian [rad]: right ascension, declination, W.
void moonIauAngles(const Epoch& t, double& ra_rad, double& dec_rad, double& w_rad);

}  // namespace lnss
