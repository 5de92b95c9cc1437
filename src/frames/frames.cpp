#include "lnss/frames/frames.hpp"

#include <erfa.h>

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"

namespace lnss {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d fromErfa(const double m[3][3]) {
  Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}

// Coordinate-frame rotation about axis k by angle a (ERFA/SPICE convention: R3(a) maps
// components in the old frame to a frame rotated by +a about z).
Matrix3d frameRot(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d r = Matrix3d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r(i, i) = c;
  r(i, j) = s;
  r(j, i) = -s;
  r(j, j) = c;
  return r;
}
// d/da of frameRot(axis, a).
Matrix3d frameRotDerivative(int axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d r = Matrix3d::Zero();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r(i, i) = -s;
  r(i, j) = c;
  r(j, i) = -c;
  r(j, j) = -s;
  return r;
}

// Earth rotation angle rate (IERS Conventions 2010 eq. 5.15: 2π × 1.00273781191135448 / day).
constexpr double kEraRate_radps = units::kTwoPi * 1.00273781191135448 / units::kDay;

Jd2 ut1Jd(const Epoch& t, const EopSettings& eop) {
  const Epoch ut1_as_utc = t + Duration::seconds(eop.ut1_minus_utc_s);
  // UT1 has no leap seconds: take the UTC calendar label of (t + dUT1) as a UT1 JD.
  return ut1_as_utc.toJd2(TimeScale::UTC);
}

}  // namespace

std::string_view toString(FrameId frame) {
  switch (frame) {
    case FrameId::ICRF: return "ICRF";
    case FrameId::GCRF: return "GCRF";
    case FrameId::MoonInertial: return "MoonInertial";
    case FrameId::ITRF: return "ITRF";
    case FrameId::TEME: return "TEME";
    case FrameId::MoonME: return "MoonME";
    case FrameId::MoonPA: return "MoonPA";
    case FrameId::EarthMoonRotating: return "EarthMoonRotating";
  }
  return "?";
}

FrameId frameIdFromString(std::string_view name) {
  for (FrameId f : {FrameId::ICRF, FrameId::GCRF, FrameId::MoonInertial, FrameId::ITRF,
                    FrameId::TEME, FrameId::MoonME, FrameId::MoonPA, FrameId::EarthMoonRotating}) {
    if (name == toString(f)) return f;
  }
  if (name == "MCI") return FrameId::MoonInertial;
  throw InputError("", 0, "frame",
                   "one of ICRF, GCRF, MoonInertial (MCI), ITRF, TEME, MoonME, MoonPA, "
                   "EarthMoonRotating",
                   "got '" + std::string(name) + "'");
}

void EopSettings::validate() const {
  if (!(std::abs(ut1_minus_utc_s) <= 0.9)) {
    throw InputError("", 0, "eop.ut1_minus_utc_s", "|dUT1| <= 0.9 s (IERS keeps it so)",
                     "got " + std::to_string(ut1_minus_utc_s));
  }
  const double max_pm_rad = 1.0 * units::kArcsecond;
  if (!(std::abs(xp_rad) <= max_pm_rad) || !(std::abs(yp_rad) <= max_pm_rad)) {
    throw InputError("", 0, "eop.xp/yp", "polar motion within 1 arcsec", "");
  }
}

// ---- FrameTransform ------------------------------------------------------------------------

PosVel FrameTransform::apply(const PosVel& x) const {
  return {rotation * x.position_m + translation.position_m,
          rotation * x.velocity_mps + rotation_rate * x.position_m + translation.velocity_mps};
}

FrameTransform FrameTransform::inverse() const {
  // x = R^T (y - t);  v = R^T (w - t_dot - Rdot x) = R^T (w - t_dot) - R^T Rdot R^T (y - t).
  // -R^T Rdot R^T equals Rdot^T for an exact rotation rate; this form also inverts a rate
  // obtained by finite differences exactly, so round trips are exact.
  FrameTransform inv;
  inv.rotation = rotation.transpose();
  inv.rotation_rate = -inv.rotation * rotation_rate * inv.rotation;
  inv.translation.position_m = -inv.rotation * translation.position_m;
  inv.translation.velocity_mps =
      -inv.rotation * translation.velocity_mps - inv.rotation_rate * translation.position_m;
  return inv;
}

FrameTransform FrameTransform::compose(const FrameTransform& other) const {
  // this(other(x)) = R1 (R2 x + t2) + t1.
  FrameTransform c;
  c.rotation = rotation * other.rotation;
  c.rotation_rate = rotation_rate * other.rotation + rotation * other.rotation_rate;
  c.translation = apply(other.translation);
  return c;
}

// ---- rotation models -------------------------------------------------------------------------

Matrix3d gcrsToEme2000() {
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp06(2451545.0, 0.0, rb, rp, rbp);  // the bias does not depend on the date
  return fromErfa(rb);
}

Matrix3d gcrsToMeanOfDate(const Epoch& t) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp06(tt.jd1, tt.jd2, rb, rp, rbp);
  return fromErfa(rbp);
}

Matrix3d gcrsToTrueOfDate(const Epoch& t) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  double rbpn[3][3];
  eraPnm06a(tt.jd1, tt.jd2, rbpn);
  return fromErfa(rbpn);
}

void gcrsToItrs(const Epoch& t, const EopSettings& eop, Matrix3d& R, Matrix3d& Rdot) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  const Jd2 ut1 = ut1Jd(t, eop);
  double rc2i[3][3], rpom[3][3];
  // IAU 2006/2000A celestial-to-intermediate matrix, Earth rotation angle, polar motion
  // (IERS Conventions 2010 §5.4.1: [ITRS] = W R3(ERA) Q^T [GCRS]).
  eraC2i06a(tt.jd1, tt.jd2, rc2i);
  const double era = eraEra00(ut1.jd1, ut1.jd2);
  eraPom00(eop.xp_rad, eop.yp_rad, eraSp00(tt.jd1, tt.jd2), rpom);
  const Matrix3d C2I = fromErfa(rc2i);
  const Matrix3d W = fromErfa(rpom);
  R = W * frameRot(2, era) * C2I;
  // The precession-nutation and polar-motion rates (< 1e-11 rad/s) are left out.
  Rdot = W * frameRotDerivative(2, era) * C2I * kEraRate_radps;
}

void temeToItrs(const Epoch& t, const EopSettings& eop, Matrix3d& R, Matrix3d& Rdot) {
  const Jd2 tt = t.toJd2(TimeScale::TT);
  const Jd2 ut1 = ut1Jd(t, eop);
  double rpom[3][3];
  eraPom00(eop.xp_rad, eop.yp_rad, eraSp00(tt.jd1, tt.jd2), rpom);
  const Matrix3d W = fromErfa(rpom);
  // GMST (IAU 1982) with UT1, as SGP4's TEME is defined (Vallado et al. 2006, Appendix C).
  const double gmst = eraGmst82(ut1.jd1, ut1.jd2);
  // d(GMST82)/dt: 1.00273790935 rev per UT1 day plus the tiny T-dependent terms.
  constexpr double kGmstRate_radps = units::kTwoPi * 1.00273790935 / units::kDay;
  R = W * frameRot(2, gmst);
  Rdot = W * frameRotDerivative(2, gmst) * kGmstRate_radps;
}

namespace {

// The IAU 2009 lunar angles at d days (TDB) since J2000.0; see moonIauAngles.
void moonIauAnglesAtDays(double d, double& ra_rad, double& dec_rad, double& w_rad) {
  const double T = d / 36525.0;
  const double deg = units::kDegree;
  const double E1 = (125.045 - 0.0529921 * d) * deg, E2 = (250.089 - 0.1059842 * d) * deg,
               E3 = (260.008 + 13.0120009 * d) * deg, E4 = (176.625 + 13.3407154 * d) * deg,
               E5 = (357.529 + 0.9856003 * d) * deg, E6 = (311.589 + 26.4057084 * d) * deg,
               E7 = (134.963 + 13.0649930 * d) * deg, E8 = (276.617 + 0.3287146 * d) * deg,
               E9 = (34.226 + 1.7484877 * d) * deg, E10 = (15.134 - 0.1589763 * d) * deg,
               E11 = (119.743 + 0.0036096 * d) * deg, E12 = (239.961 + 0.1643573 * d) * deg,
               E13 = (25.053 + 12.9590088 * d) * deg;
  const double ra = 269.9949 + 0.0031 * T - 3.8787 * std::sin(E1) - 0.1204 * std::sin(E2) +
                    0.0700 * std::sin(E3) - 0.0172 * std::sin(E4) + 0.0072 * std::sin(E6) -
                    0.0052 * std::sin(E10) + 0.0043 * std::sin(E13);
  const double dec = 66.5392 + 0.0130 * T + 1.5419 * std::cos(E1) + 0.0239 * std::cos(E2) -
                     0.0278 * std::cos(E3) + 0.0068 * std::cos(E4) - 0.0029 * std::cos(E6) +
                     0.0009 * std::cos(E7) + 0.0008 * std::cos(E10) - 0.0009 * std::cos(E13);
  const double w = 38.3213 + 13.17635815 * d - 1.4e-12 * d * d + 3.5610 * std::sin(E1) +
                   0.1208 * std::sin(E2) - 0.0642 * std::sin(E3) + 0.0158 * std::sin(E4) +
                   0.0252 * std::sin(E5) - 0.0066 * std::sin(E6) - 0.0047 * std::sin(E7) -
                   0.0046 * std::sin(E8) + 0.0028 * std::sin(E9) + 0.0052 * std::sin(E10) +
                   0.0040 * std::sin(E11) + 0.0019 * std::sin(E12) - 0.0044 * std::sin(E13);
  ra_rad = ra * deg;
  dec_rad = dec * deg;
  w_rad = std::fmod(w, 360.0) * deg;
}

}  // namespace

void moonIauAngles(const Epoch& t, double& ra_rad, double& dec_rad, double& w_rad) {
  // Archinal et al. (2011), Celest. Mech. Dyn. Astr. 109, Table 2 (IAU WGCCRE 2009), Moon.
  // d: days, T: Julian centuries, both TDB since J2000.0.
  const Jd2 tdb = t.toJd2(TimeScale::TDB);
  moonIauAnglesAtDays((tdb.jd1 - 2451545.0) + tdb.jd2, ra_rad, dec_rad, w_rad);
}

void icrfToMoonMe(const Epoch& t, Matrix3d& R, Matrix3d& Rdot) {
  // Body-fixed <- ICRF: R3(W) R1(90 deg - dec0) R3(90 deg + ra0)  (Archinal et al. 2011, eq. 1).
  auto matrix = [](double d) {
    double ra = 0, dec = 0, w = 0;
    moonIauAnglesAtDays(d, ra, dec, w);
    return Matrix3d(frameRot(2, w) * frameRot(0, units::kPi / 2 - dec) *
                    frameRot(2, units::kPi / 2 + ra));
  };
  const Jd2 tdb = t.toJd2(TimeScale::TDB);  // one TDB conversion; the offsets below are in days
  const double d = (tdb.jd1 - 2451545.0) + tdb.jd2;
  R = matrix(d);
  // Central difference over +-60 s: the libration terms vary over days, so the truncation
  // error (h^2/6 |R'''| ~ 1e-14 /s) is far below the W rate itself (2.7e-6 rad/s).
  const double h_s = 60.0, h_d = h_s / units::kDay;
  Rdot = (matrix(d + h_d) - matrix(d - h_d)) / (2.0 * h_s);
}

Matrix3d moonMeToPa() {
  // NAIF moon_de440_200625.tf, TKFRAME_31009: ME relative to PA with ANGLES (67.8526,
  // 78.6944, 0.2785) arcsec about AXES (3, 2, 1). In SPICE's TK convention
  // M = [a1]_ax1 [a2]_ax2 [a3]_ax3 maps TK-frame (ME) components to relative-frame (PA)
  // components; it is the inverse of Park et al. (2021)'s PA -> ME rotation.
  const double as = units::kArcsecond;
  return frameRot(2, 67.8526 * as) * frameRot(1, 78.6944 * as) * frameRot(0, 0.2785 * as);
}

// ---- FrameService --------------------------------------------------------------------------

FrameService::FrameService(const CentralBodyStates& bodies, EopSettings eop)
    : bodies_(&bodies), eop_(eop) {
  eop_.validate();
}

FrameTransform FrameService::toGcrf(FrameId frame, const Epoch& t, bool rotation_only) const {
  FrameTransform x;  // identity
  switch (frame) {
    case FrameId::GCRF:
      return x;
    case FrameId::ICRF:
      if (!rotation_only) x.translation = -bodies_->earthFromSsb(t);
      return x;
    case FrameId::MoonInertial:
      if (!rotation_only) x.translation = bodies_->moonFromEarth(t);
      return x;
    case FrameId::ITRF:
    case FrameId::TEME: {
      Matrix3d R, Rdot;  // GCRS -> ITRS
      gcrsToItrs(t, eop_, R, Rdot);
      if (frame == FrameId::ITRF) {
        x.rotation = R.transpose();
        x.rotation_rate = Rdot.transpose();
      } else {
        Matrix3d Rt, Rtdot;  // TEME -> ITRS
        temeToItrs(t, eop_, Rt, Rtdot);
        // GCRS <- TEME = (GCRS <- ITRS)(ITRS <- TEME)
        x.rotation = R.transpose() * Rt;
        x.rotation_rate = Rdot.transpose() * Rt + R.transpose() * Rtdot;
      }
      return x;
    }
    case FrameId::MoonME:
    case FrameId::MoonPA: {
      Matrix3d R, Rdot;  // ICRF -> ME
      icrfToMoonMe(t, R, Rdot);
      if (frame == FrameId::MoonPA) {
        const Matrix3d P = moonMeToPa();
        R = P * R;
        Rdot = P * Rdot;
      }
      x.rotation = R.transpose();
      x.rotation_rate = Rdot.transpose();
      if (!rotation_only) x.translation = bodies_->moonFromEarth(t);
      return x;
    }
    case FrameId::EarthMoonRotating: {
      // x along r = Moon - Earth, z along h = r × v, y = z × x; columns map to GCRF axes.
      const PosVel m = bodies_->moonFromEarth(t);
      const Vector3d& r = m.position_m;
      const Vector3d& v = m.velocity_mps;
      // The Moon's acceleration (for dh/dt = r × a) from a central difference of the
      // ephemeris velocity; h = 600 s resolves the ~27-day motion to ~1e-9 relative.
      const double h_s = 600.0;
      const Vector3d a = (bodies_->moonFromEarth(t + Duration::seconds(h_s)).velocity_mps -
                          bodies_->moonFromEarth(t - Duration::seconds(h_s)).velocity_mps) /
                         (2.0 * h_s);
      const Vector3d hvec = r.cross(v);
      const Vector3d hdot = r.cross(a);
      const Vector3d xh = r.normalized();
      const Vector3d zh = hvec.normalized();
      const Vector3d yh = zh.cross(xh);
      const Vector3d xdot = (v - xh * xh.dot(v)) / r.norm();
      const Vector3d zdot = (hdot - zh * zh.dot(hdot)) / hvec.norm();
      const Vector3d ydot = zdot.cross(xh) + zh.cross(xdot);
      x.rotation.col(0) = xh;
      x.rotation.col(1) = yh;
      x.rotation.col(2) = zh;
      x.rotation_rate.col(0) = xdot;
      x.rotation_rate.col(1) = ydot;
      x.rotation_rate.col(2) = zdot;
      if (!rotation_only) x.translation = m;
      return x;
    }
  }
  return x;
}

FrameTransform FrameService::transform(FrameId from, FrameId to, const Epoch& t) const {
  if (from == to) return {};
  const FrameTransform from_to_g = toGcrf(from, t, false);
  if (to == FrameId::GCRF) return from_to_g;
  return toGcrf(to, t, false).inverse().compose(from_to_g);
}

Matrix3d FrameService::rotation(FrameId from, FrameId to, const Epoch& t) const {
  if (from == to) return Matrix3d::Identity();
  return toGcrf(to, t, true).rotation.transpose() * toGcrf(from, t, true).rotation;
}

StateVector FrameService::convert(const StateVector& s, FrameId to) const {
  return {s.epoch, to, transform(s.frame, to, s.epoch).apply(s.pv)};
}

PosVel FrameService::convert(const PosVel& pv, FrameId from, FrameId to, const Epoch& t) const {
  return transform(from, to, t).apply(pv);
}

}  // namespace lnss
