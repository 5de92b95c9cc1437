// lnss/orbit/lunar_force_model.hpp — the lunar orbiter's force model: the Moon's
// spherical-harmonic field, Earth and Sun point masses, optional cannonball solar pressure.
//
// Concept: settings -> object. ForceModelSettings is a plain struct (from a scene or a test)
// that validates itself; LunarForceModel is built from it, an Ephemeris and a span [t0, t1]
// and is immutable afterwards. At construction it tabulates, at table_step_s nodes over the
// span (plus one day either side), the Earth-from-Moon and Sun-from-Moon states (BodyStateTable:
// node velocities from differenced positions) and the ICRF -> MoonPA rotation and its rate,
// and acceleration() only evaluates
// cubic Hermite interpolants: no ephemeris call, no Epoch or time-scale conversion per call.
//
// Conventions: as ForceModel — MoonInertial (Moon-centred, ICRF axes), SI, dt_s seconds since
// referenceEpoch() == t0 (either sign: t1 may precede t0). The gravity field is evaluated in
// MoonPA (R_PA_I from the frames module: icrfToMoonMe then moonMeToPa). GM values: the Moon's
// comes with the field (GL0660B: 4902.80031 km^3/s^2), Earth and Sun are DE430/DE431
// (Folkner et al. 2014, Table 8): 398600.435436 and 132712440041.939400 km^3/s^2.
// Outside the tabulated span (the span plus one day either side) every table throws
// CoverageError, as BodyStateTable does.
//
//   ForceModelSettings fs;                       // built-in GL0660B 50x50, Earth, Sun
//   fs.validate();
//   LunarForceModel f(fs, ephemeris, t0, t0 + Duration::days(61));
//   Eigen::Vector3d a_mps2 = f.acceleration(3600.0, r_m, v_mps);
#pragma once

#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "lnss/core/interpolation.hpp"
#include "lnss/ephem/body_state_table.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/orbit/force_model.hpp"
#include "lnss/orbit/gravity_field.hpp"

namespace lnss::orbit {

struct ForceModelSettings {
  std::filesystem::path gravity_file;   //!< .cof / .gfc / .grv; empty = the built-in GL0660B
  double grv_gm_m3ps2 = 0.0;            //!< [m^3/s^2] GM for a headerless .grv file
  double grv_radius_m = 0.0;            //!< [m] reference radius for a .grv file
  int degree = kDefaultGravityDegree;   //!< spherical-harmonic degree used (<= the field's)
  int order = kDefaultGravityDegree;    //!< order used (<= degree)
  bool earth = true;                    //!< Earth point mass (third body)
  bool sun = true;                      //!< Sun point mass (third body)
  bool srp = false;                     //!< cannonball solar radiation pressure, conical shadow
  double srp_area_m2 = 0.0;             //!< [m^2] cross-section (srp only)
  double mass_kg = 0.0;                 //!< [kg] spacecraft mass (srp only)
  double cr = 1.0;                      //!< [-] reflectivity coefficient in [1, 2] (srp only)
  double table_step_s = 3600.0;         //!< [s] node spacing of the interpolation tables

  //! Collects every problem and throws one InputError (file "force model settings").
  void validate() const;
};

class LunarForceModel final : public ForceModel {
 public:
  //! Reads the field named by the settings (or the built-in one) and truncates it.
  LunarForceModel(const ForceModelSettings& settings, const Ephemeris& ephemeris, const Epoch& t0,
                  const Epoch& t1);
  //! With a field already in memory (the settings' gravity_file is ignored).
  LunarForceModel(const ForceModelSettings& settings, GravityField field, const Ephemeris& ephemeris,
                  const Epoch& t0, const Epoch& t1);

  /*! Given:    dt_s   seconds since referenceEpoch()
   *            r_m    spacecraft position [m], v_mps velocity [m/s] (unused), MoonInertial
   *  Returned: total acceleration [m/s^2], MoonInertial:
   *            R_IP a_SH(R_PI r) + Σ thirdBodyAcceleration(r, r_body(dt), GM_body) + a_SRP.
   *  Notes:    SRP (M&G eq 3.75): a = ν P (1 au/|d|)^2 Cr A/m d/|d|, d = r - r_sun,
   *            P = 1361 W/m^2 / c, ν from the conical (umbra + penumbra) shadow of the Moon
   *            and of the Earth (M&G §3.4.2, eqs 3.80-3.87), ν = ν_Moon ν_Earth.
   *  Reference: Montenbruck & Gill, Satellite Orbits (2000), §3.2-3.4. */
  Eigen::Vector3d acceleration(double dt_s, const Eigen::Vector3d& r_m,
                               const Eigen::Vector3d& v_mps) const override;
  const Epoch& referenceEpoch() const override { return t0_; }

  //! The interpolated tables (for tests and diagnostics): positions [m], MoonInertial.
  Eigen::Vector3d earthFromMoon_m(double dt_s) const;
  Eigen::Vector3d sunFromMoon_m(double dt_s) const;
  //! R_PI: maps MoonInertial (ICRF axes) components to MoonPA components.
  Eigen::Matrix3d rotationPaFromInertial(double dt_s) const;
  //! Shadow factor ν in [0, 1] (1 = full Sun) at r_m, MoonInertial.
  double shadowFactor(double dt_s, const Eigen::Vector3d& r_m) const;

  const SphericalHarmonics& gravity() const { return gravity_; }
  const ForceModelSettings& settings() const { return settings_; }

 private:
  //! R_PI and its analytic rate on the grid of the body tables, 9 values per node.
  struct RotationTable {
    Epoch t0;
    interp::UniformGrid grid;
    std::vector<double> y, ydot;
    void eval(double t_s, double* out) const;  //!< CoverageError outside the grid
  };
  ForceModelSettings settings_;
  Epoch t0_;
  SphericalHarmonics gravity_;
  BodyStateTable earth_, sun_;  //!< Earth and Sun relative to the Moon
  RotationTable rotation_;
  double srp_k_ = 0;  // P(1 au) * au^2 * Cr * A / m  [m^3/s^2]
};

//! The Moon as a point mass (tests, the two-body oracle).
class TwoBodyForceModel final : public ForceModel {
 public:
  TwoBodyForceModel(double gm_m3ps2, const Epoch& reference) : gm_m3ps2_(gm_m3ps2), t0_(reference) {}
  Eigen::Vector3d acceleration(double, const Eigen::Vector3d& r_m, const Eigen::Vector3d&) const override {
    const double r = r_m.norm();
    return -gm_m3ps2_ / (r * r * r) * r_m;
  }
  const Epoch& referenceEpoch() const override { return t0_; }

 private:
  double gm_m3ps2_;
  Epoch t0_;
};

}  // namespace lnss::orbit
