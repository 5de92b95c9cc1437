// The lunar force model. Oracles: the ephemeris and the frames module called directly (the
// model only interpolates them), the third-body formula GM (d/|d|^3 - r_E/|r_E|^3) written
// out here, and geometry for the shadow (behind the Moon = umbra, sunward = full Sun).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/lunar_force_model.hpp"

using namespace lnss;
using namespace lnss::orbit;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
const Epoch kT0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
const Epoch kT1 = kT0 + Duration::days(61);
}  // namespace

TEST(LunarForceModel, HermiteTablesMatchDirectEphemerisAndFrames_61Days) {
  // Cubic Hermite on 1 h nodes: error <= h^4/384 max|x''''|. For the Earth seen from the Moon
  // (|r| = 3.84e8 m, ω = 2.66e-6 rad/s) that is (3600 s)^4/384 · ω^4 r ≈ 8 mm; ERFA's Moon98
  // series has no shorter terms that matter. The Sun from the Moon carries the same lunar
  // motion. Bound 0.1 m (a relative 3e-10, 1e-8 m/s^2-class force errors on nothing that
  // matters). The rotation: (h ω_W)^4/384 with ω_W = 2.66e-6 rad/s -> 2e-11; bound 1e-9.
  const ErfaEphemeris eph;
  ForceModelSettings s;
  s.degree = s.order = 2;
  const LunarForceModel f(s, eph, kT0, kT1);
  const Matrix3d P = moonMeToPa();
  double de = 0, ds = 0, dr = 0;
  for (double dt = 0.0; dt < 61 * 86400.0; dt += 450.0) {  // every 1/8 node interval
    const Epoch t = kT0 + Duration::seconds(dt);
    de = std::max(de, (f.earthFromMoon_m(dt) - eph.state(Body::Earth, Body::Moon, t).position_m).norm());
    ds = std::max(ds, (f.sunFromMoon_m(dt) - eph.state(Body::Sun, Body::Moon, t).position_m).norm());
    Matrix3d R, Rdot;
    icrfToMoonMe(t, R, Rdot);
    dr = std::max(dr, (f.rotationPaFromInertial(dt) - P * R).cwiseAbs().maxCoeff());
  }
  std::printf("table vs direct, 61 days every 450 s: Earth %.3e m, Sun %.3e m, R_PI %.2e\n", de, ds, dr);
  EXPECT_LT(de, 0.1);
  EXPECT_LT(ds, 0.1);
  EXPECT_LT(dr, 1e-9);
}

TEST(LunarForceModel, RotationMatchesFrameService) {
  // The model's R_PI against FrameService::rotation(MoonInertial -> MoonPA) at a node (exact
  // same functions; bound = rounding).
  struct Bodies : CentralBodyStates {
    explicit Bodies(const Ephemeris& e) : e_(e) {}
    PosVel earthFromSsb(const Epoch& t) const override { return e_.state(Body::Earth, Body::SolarSystemBarycenter, t); }
    PosVel moonFromEarth(const Epoch& t) const override { return e_.state(Body::Moon, Body::Earth, t); }
    const Ephemeris& e_;
  };
  const ErfaEphemeris eph;
  const Bodies bodies(eph);
  const FrameService frames(bodies);
  ForceModelSettings s;
  s.degree = s.order = 2;
  const LunarForceModel f(s, eph, kT0, kT1);
  const Matrix3d R = frames.rotation(FrameId::MoonInertial, FrameId::MoonPA, kT0 + Duration::days(10));
  EXPECT_LT((f.rotationPaFromInertial(10 * 86400.0) - R).cwiseAbs().maxCoeff(), 1e-12);
}

// Oracle: the coverage rule of BodyStateTable, which every table of the model follows: the
// span plus one day either side is served, past it CoverageError (before: silent extrapolation
// of the end interval). Even with the Earth and Sun off, the attitude table refuses.
TEST(LunarForceModel, ThrowsOutsideTheSpanAndItsOneDayMargin) {
  const ErfaEphemeris eph;
  ForceModelSettings s;
  s.degree = s.order = 2;
  const LunarForceModel f(s, eph, kT0, kT0 + Duration::days(2));
  const Vector3d r(2.0e6, 0.0, 0.0), v = Vector3d::Zero();
  EXPECT_NO_THROW(f.acceleration(-86400.0, r, v));
  EXPECT_NO_THROW(f.acceleration(3 * 86400.0, r, v));
  EXPECT_THROW(f.acceleration(-86400.0 - 1.0, r, v), CoverageError);
  EXPECT_THROW(f.acceleration(3 * 86400.0 + 1.0, r, v), CoverageError);
  s.earth = s.sun = false;
  const LunarForceModel g(s, eph, kT0, kT0 + Duration::days(2));
  EXPECT_THROW(g.acceleration(3 * 86400.0 + 1.0, r, v), CoverageError);
}

TEST(LunarForceModel, EarthThirdBodyAtNrhoApoluneMatchesDirectDifference) {
  // An NRHO-like apolune: 70,000 km over the lunar south pole. The Earth term is the model
  // with Earth minus the model without; the oracle is GM_E (d/|d|^3 - r_E/|r_E|^3) with r_E
  // from the ephemeris at the epoch. The table error (< 0.1 m of 3.8e8 m) changes the ~1e-3
  // m/s^2 term by < 1e-12 relative; bound 1e-9 relative.
  const ErfaEphemeris eph;
  ForceModelSettings with, without;
  with.degree = with.order = without.degree = without.order = 2;
  with.sun = without.sun = false;
  without.earth = false;
  const LunarForceModel fw(with, eph, kT0, kT1), fo(without, eph, kT0, kT1);
  for (double dt : {0.0, 12345.0, 20 * 86400.0 + 1800.0, 60 * 86400.0}) {
    const Vector3d r(1.0e6, -2.0e6, -70000e3);
    const Vector3d got = fw.acceleration(dt, r, Vector3d::Zero()) - fo.acceleration(dt, r, Vector3d::Zero());
    const Vector3d rE = eph.state(Body::Earth, Body::Moon, kT0 + Duration::seconds(dt)).position_m;
    const Vector3d d = rE - r;
    const Vector3d expect = constants::kEarthGm_m3ps2 * (d / std::pow(d.norm(), 3) - rE / std::pow(rE.norm(), 3));
    EXPECT_LT((got - expect).norm(), 1e-9 * expect.norm()) << "dt " << dt;
    EXPECT_GT(expect.norm(), 1e-5);  // the term is real at apolune (~ 1e-4 .. 1e-3 m/s^2)
  }
}

TEST(LunarForceModel, GravityOnlyMatchesRotatedFieldAcceleration) {
  // Gravity part = R_IP a_B(R_PI r): the model against the field evaluated by hand.
  const ErfaEphemeris eph;
  ForceModelSettings s;
  s.earth = s.sun = false;
  s.degree = s.order = 20;
  const LunarForceModel f(s, eph, kT0, kT1);
  const SphericalHarmonics sh(defaultLunarGravity().truncated(20, 20));
  const Vector3d r(1.2e6, 0.9e6, -1.1e6);
  const Matrix3d R = f.rotationPaFromInertial(3600.0);
  const Vector3d expect = R.transpose() * sh.acceleration(R * r);
  EXPECT_LT((f.acceleration(3600.0, r, Vector3d::Zero()) - expect).norm(), 1e-14 * expect.norm());
}

TEST(LunarForceModel, ConicalShadowUmbraAndSunlight) {
  const ErfaEphemeris eph;
  ForceModelSettings s;
  s.degree = s.order = 2;
  s.srp = true;
  s.srp_area_m2 = 10.0;
  s.mass_kg = 1000.0;
  s.cr = 1.3;
  const LunarForceModel f(s, eph, kT0, kT1);
  const Vector3d u = f.sunFromMoon_m(0.0).normalized();
  EXPECT_EQ(f.shadowFactor(0.0, -2000e3 * u), 0.0);  // behind the Moon, inside the umbra
  EXPECT_EQ(f.shadowFactor(0.0, 2000e3 * u), 1.0);   // sunward side
  // SRP magnitude in sunlight: P Cr A/m (1 au/|d|)^2, P = 1361/c = 4.54e-6 N/m^2 -> ~5.9e-8 m/s^2.
  ForceModelSettings n = s;
  n.srp = false;
  const LunarForceModel fn(n, eph, kT0, kT1);
  const Vector3d r = 2000e3 * u;
  const double a_srp = (f.acceleration(0, r, {}) - fn.acceleration(0, r, {})).norm();
  const double au_over_d = units::kAstronomicalUnit / (f.sunFromMoon_m(0) - r).norm();
  EXPECT_NEAR(a_srp, 1361.0 / units::kSpeedOfLight_mps * 1.3 * 10.0 / 1000.0 * au_over_d * au_over_d, 1e-15);
  // Penumbra: a point on the shadow boundary sees part of the Sun.
  const Vector3d side = u.unitOrthogonal();
  double nu_min = 1, nu_max = 0;
  for (double k = 1700e3; k < 1800e3; k += 1e3) {
    const double nu = f.shadowFactor(0.0, -5000e3 * u + k * side);
    if (nu > 0 && nu < 1) { nu_min = std::min(nu_min, nu); nu_max = std::max(nu_max, nu); }
  }
  EXPECT_LT(nu_min, 0.5);
  EXPECT_GT(nu_max, 0.5);
}

TEST(ForceModelSettings, ValidateCollectsEveryProblem) {
  ForceModelSettings s;
  s.degree = -1;
  s.order = 3;
  s.srp = true;
  s.gravity_file = "/nonexistent/field.gfc";
  try {
    s.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("degree"), std::string::npos);
    EXPECT_NE(w.find("gravity_file"), std::string::npos);
    EXPECT_NE(w.find("srp_area_m2"), std::string::npos);
    EXPECT_NE(w.find("mass_kg"), std::string::npos);
  }
  ForceModelSettings too_high;
  too_high.degree = too_high.order = kDefaultGravityDegree + 1;  // beyond the built-in field
  const ErfaEphemeris eph;
  EXPECT_THROW(LunarForceModel(too_high, eph, kT0, kT1), InputError);
}
