// Frames. Oracles: astropy 5.2 GCRS -> ITRS (tests/data/frames/gcrs_itrs.csv, made by
// scripts/fixtures/make_frames_fixtures.py); NAIF moon_de440_200625.tf for the PA/ME offset;
// closed-form invariants (round trips, orthonormality, finite-difference velocities).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/ephem/central_bodies.hpp"
#include "lnss/ephem/ephemeris.hpp"
#include "lnss/frames/frames.hpp"

using namespace lnss;

namespace {

// The frames module's view of the default ephemeris (the adapter every caller uses).
struct ErfaBodies {
  ErfaEphemeris eph;
  EphemerisBodyStates states{eph};
  PosVel moonFromEarth(const Epoch& t) const { return states.moonFromEarth(t); }
};

// A kinematically exact stand-in for the ephemeris (circular, inclined lunar orbit; Earth on a
// circle about the SSB), so that velocity checks test the frame algebra alone: ERFA's Moon98
// velocity differs from the derivative of its own position by ~3 mm/s.
class CircularBodies final : public CentralBodyStates {
 public:
  PosVel moonFromEarth(const Epoch& t) const override { return circle(3.844e8, 2.6617e-6, 0.09, t); }
  PosVel earthFromSsb(const Epoch& t) const override { return circle(1.496e11, 1.991e-7, 0.41, t); }

 private:
  static PosVel circle(double r, double w, double incl, const Epoch& t) {
    const double a = w * t.secondsSinceJ2000(TimeScale::TT);
    const Eigen::Matrix3d R(Eigen::AngleAxisd(incl, Eigen::Vector3d::UnitX()));
    return {R * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0),
            R * Eigen::Vector3d(-r * w * std::sin(a), r * w * std::cos(a), 0.0)};
  }
};

const Epoch kT = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);

constexpr FrameId kAll[] = {FrameId::ICRF,  FrameId::GCRF,   FrameId::MoonInertial,
                            FrameId::ITRF,  FrameId::TEME,   FrameId::MoonME,
                            FrameId::MoonPA, FrameId::EarthMoonRotating};

}  // namespace

TEST(FrameService, RoundTripsEveryPairToMicrometres) {
  ErfaBodies bodies;
  FrameService frames(bodies.states);
  const PosVel x{{1.2e7, -3.4e7, 2.1e7}, {1500.0, -2200.0, 800.0}};
  for (FrameId a : kAll) {
    for (FrameId b : kAll) {
      SCOPED_TRACE(std::string(toString(a)) + " -> " + std::string(toString(b)));
      const PosVel y = frames.convert(frames.convert(x, a, b, kT), b, a, kT);
      // Double rounding over translations up to 1.5e11 m (ICRF) bounds the error at ~1e-4 m.
      EXPECT_LT((y.position_m - x.position_m).norm(), 1e-4);
      // Velocity: ITRF <-> ICRF passes through Rdot * t ~ 7.3e-5 /s x 1.5e11 m = 1.1e7 m/s
      // intermediate terms, so double rounding leaves ~1e-9 m/s; 1e-8 m/s bounds it.
      EXPECT_LT((y.velocity_mps - x.velocity_mps).norm(), 1e-8);
      const Eigen::Matrix3d R = frames.rotation(a, b, kT);
      EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    }
  }
}

TEST(FrameService, VelocityTransportMatchesFiniteDifferenceOfPositions) {
  // For a point fixed in frame A, its velocity in frame B must equal d/dt of its B position.
  CircularBodies bodies;
  FrameService frames(bodies);
  const PosVel fixed{{3.0e6, -1.0e6, 2.0e6}, {0.0, 0.0, 0.0}};
  for (FrameId a : {FrameId::ITRF, FrameId::TEME, FrameId::MoonME, FrameId::MoonPA, FrameId::EarthMoonRotating}) {
    for (FrameId b : {FrameId::GCRF, FrameId::MoonInertial}) {
      SCOPED_TRACE(std::string(toString(a)) + " -> " + std::string(toString(b)));
      const double h = 1.0;  // [s]; truncation h^2/6 |x'''| < 1e-6 m/s for these rotations
      const PosVel p = frames.convert(fixed, a, b, kT);
      const Eigen::Vector3d fd = (frames.convert(fixed, a, b, kT + Duration::seconds(h)).position_m -
                                  frames.convert(fixed, a, b, kT - Duration::seconds(h)).position_m) /
                                 (2 * h);
      // The Earth rotation-rate models leave out the precession-nutation rate (50.3"/yr =
      // 2.4e-12 rad/s... 1e-11 rad/s with nutation): 2e-11 rad/s x |r| (3.7e6 m) = 7.5e-5 m/s.
      // The difference quotient of ~4e8 m positions adds ~1e-7 m/s of rounding.
      EXPECT_LT((p.velocity_mps - fd).norm(), 7.5e-5 + 1e-7);
    }
  }
}

TEST(ItrfFrame, MatchesAstropyGcrsToItrsWithItsEop) {
  std::ifstream in(std::string(LNSS_TEST_DATA_DIR) + "/frames/gcrs_itrs.csv");
  ASSERT_TRUE(in) << "missing fixture";
  std::string line;
  std::getline(in, line);
  int n = 0;
  ErfaBodies bodies;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string utc, cell;
    std::getline(ss, utc, ',');
    double v[15];
    for (double& x : v) {
      std::getline(ss, cell, ',');
      x = std::stod(cell);
    }
    EopSettings eop{v[0], v[1] * units::kArcsecond, v[2] * units::kArcsecond};
    FrameService frames(bodies.states, eop);
    const Epoch t = Epoch::parse(utc, TimeScale::UTC);
    const PosVel g{{v[3], v[4], v[5]}, {v[6], v[7], v[8]}};
    const PosVel i = frames.convert(g, FrameId::GCRF, FrameId::ITRF, t);
    const Eigen::Vector3d ref_r(v[9], v[10], v[11]), ref_v(v[12], v[13], v[14]);
    SCOPED_TRACE(utc);
    // Angle agreement 2e-10 rad (40 uas): both use IAU 2006/2000A with the same EOP; astropy
    // applies no celestial-pole offsets either. At 4e8 m that is 8 cm.
    EXPECT_LT((i.position_m - ref_r).norm() / ref_r.norm(), 2e-10);
    // Velocity: astropy differentiates the transform numerically; 1e-6 relative.
    EXPECT_LT((i.velocity_mps - ref_v).norm() / ref_v.norm(), 1e-6);
    ++n;
  }
  EXPECT_EQ(n, 12);
}

TEST(MoonFrames, PrincipalAxesOffsetIsTheDe440Rotation) {
  // NAIF moon_de440_200625.tf / Park et al. (2021): one fixed rotation of ~103.9 arcsec.
  const Eigen::AngleAxisd aa(moonMeToPa());
  EXPECT_NEAR(aa.angle() / units::kArcsecond, 103.9, 0.1);
  // ~875 m on the lunar surface (1737.4 km radius).
  EXPECT_NEAR(aa.angle() * 1737.4e3, 875.0, 2.0);
}

TEST(MoonFrames, EarthStaysNearTheMeanSubEarthPointWithinOpticalLibration) {
  // The mean-Earth frame points its +x axis at the mean direction of Earth: the sub-Earth
  // point wanders only by the optical librations (|lon| < 8.2 deg, |lat| < 6.9 deg).
  ErfaBodies bodies;
  FrameService frames(bodies.states);
  for (int day = 0; day < 61; ++day) {
    const Epoch t = kT + Duration::days(day);
    const Eigen::Vector3d earth_me =
        frames.convert(PosVel{}, FrameId::GCRF, FrameId::MoonME, t).position_m;
    const double lon = std::atan2(earth_me.y(), earth_me.x()) / units::kDegree;
    const double lat = std::asin(earth_me.z() / earth_me.norm()) / units::kDegree;
    EXPECT_LT(std::abs(lon), 8.2) << day;
    EXPECT_LT(std::abs(lat), 6.9) << day;
  }
}

TEST(EarthMoonRotating, EarthOnMinusXAndMoonMotionInThePlane) {
  ErfaBodies bodies;
  FrameService frames(bodies.states);
  const PosVel earth = frames.convert(PosVel{}, FrameId::GCRF, FrameId::EarthMoonRotating, kT);
  const double d = bodies.moonFromEarth(kT).position_m.norm();
  EXPECT_NEAR(earth.position_m.x(), -d, 1e-6);
  EXPECT_NEAR(earth.position_m.y(), 0.0, 1e-6);
  EXPECT_NEAR(earth.position_m.z(), 0.0, 1e-6);
  // In its own rotating frame the Earth moves only radially (x); y, z velocity vanish.
  EXPECT_NEAR(earth.velocity_mps.y(), 0.0, 1e-6);
  EXPECT_NEAR(earth.velocity_mps.z(), 0.0, 1e-6);
}

TEST(TemeFrame, DiffersFromGcrfByPrecessionNutationOfDate) {
  // TEME (of date, 2025) vs GCRF (J2000): precession over 25.8 years ~ 0.36 deg.
  ErfaBodies bodies;
  FrameService frames(bodies.states);
  const Eigen::AngleAxisd aa(frames.rotation(FrameId::TEME, FrameId::GCRF, kT));
  EXPECT_NEAR(aa.angle() / units::kDegree, 50.29 * 25.85 / 3600.0, 0.02);
}

TEST(FrameNames, ParseAndPrintTheClosedSet) {
  for (FrameId f : kAll) EXPECT_EQ(frameIdFromString(toString(f)), f);
  EXPECT_EQ(frameIdFromString("MCI"), FrameId::MoonInertial);
  EXPECT_THROW(frameIdFromString("J2000"), InputError);
}
