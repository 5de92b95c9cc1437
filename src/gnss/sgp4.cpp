// SGP4/SDP4, written from the equations of Spacetrack Report #3 (Hoots & Roehrich 1980) with
// the corrections of Vallado, Crawford, Hujsak & Kelso, "Revisiting Spacetrack Report #3",
// AIAA 2006-6753 (the "sgp4fix" items: Lyddane choice at i < 0.2 rad, 180-degree inclination
// guards, perigee < 98 km, decay test on the radius, resonance integrator restart, ...).
// Constants: WGS-72. Operation mode: 'i' (improved), i.e. GMST at epoch from the IAU-82 formula.
//
// Internal units: earth radii (er), minutes (min), radians; converted to m and m/s at the end.
#include "lnss/gnss/sgp4.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"

namespace lnss::gnss {
namespace {

constexpr double kPi = units::kPi;
constexpr double kTwoPi = units::kTwoPi;
constexpr double kTwoThirds = 2.0 / 3.0;

// WGS-72 (the constants NORAD fits TLEs with; python-sgp4's default `WGS72`).
constexpr double kMu_km3ps2 = 398600.8;        //!< [km^3/s^2]
constexpr double kEarthRadius_km = 6378.135;   //!< [km]
constexpr double kJ2 = 0.001082616;
constexpr double kJ3 = -0.00000253881;
constexpr double kJ4 = -0.00000165597;
constexpr double kJ3overJ2 = kJ3 / kJ2;
//! [er^1.5/min] sqrt(mu) in earth radii and minutes: 60 / sqrt(Re^3 / mu).
const double kXke = 60.0 / std::sqrt(kEarthRadius_km * kEarthRadius_km * kEarthRadius_km / kMu_km3ps2);
//! [km/s per er/min]
const double kVelocityUnit_kmps = kEarthRadius_km * kXke / 60.0;

constexpr double kMinutesPerDay = units::kDay / units::kMinute;
//! [rad/min] Earth rotation rate used by the resonance terms.
constexpr double kEarthRotation_rad_per_min = 4.37526908801129966e-3;

// Lunar-solar constants of DSCOM/DPPER.
constexpr double kZes = 0.01675;       //!< solar eccentricity
constexpr double kZel = 0.05490;       //!< lunar eccentricity
constexpr double kZns = 1.19459e-5;    //!< [rad/min] solar mean motion
constexpr double kZnl = 1.5835218e-4;  //!< [rad/min] lunar mean motion
constexpr double kC1ss = 2.9864797e-6; //!< solar perturbation constant
constexpr double kC1l = 4.7968065e-7;  //!< lunar perturbation constant
constexpr double kZsinis = 0.39785416; //!< sin / cos of the obliquity
constexpr double kZcosis = 0.91744867;
constexpr double kZcosgs = 0.1945905;  //!< cos / sin of the solar perigee
constexpr double kZsings = -0.98088458;

//! [rad] Greenwich mean sidereal time (IAU-82) at a UT1 Julian date (UTC used for UT1).
double gmstIau82_rad(double jd_ut1) {
  const double tut1 = (jd_ut1 - 2451545.0) / 36525.0;
  double gmst_s = -6.2e-6 * tut1 * tut1 * tut1 + 0.093104 * tut1 * tut1 +
                  (876600.0 * 3600.0 + 8640184.812866) * tut1 + 67310.54841;
  double gmst = std::fmod(gmst_s * units::kDegree / 240.0, kTwoPi);  // 240 s of time per degree
  if (gmst < 0.0) gmst += kTwoPi;
  return gmst;
}

//! Terms of one perturbing body (Sun or Moon) on the orbit, DSCOM's loop body.
struct BodyTerms {
  double s1, s2, s3, s4, s5, s6, s7;
  double z1, z2, z3, z11, z12, z13, z21, z22, z23, z31, z32, z33;
};

struct OrbitAngles {
  double sin_i, cos_i, sin_w, cos_w;  // inclination and argument of perigee
  double em, emsq, betasq, rtemsq;    // eccentricity, e^2, 1 - e^2, sqrt(1 - e^2)
  double n_rad_per_min;
};

/*! Given the body's orbit orientation w.r.t. the equator (perigee g, inclination i, node h as
 *  sines/cosines relative to the satellite's node) and its perturbation constant, the
 *  Report #3 auxiliary quantities. */
BodyTerms bodyTerms(const OrbitAngles& o, double zcosg, double zsing, double zcosi, double zsini,
                    double zcosh, double zsinh, double cc) {
  const double a1 = zcosg * zcosh + zsing * zcosi * zsinh;
  const double a3 = -zsing * zcosh + zcosg * zcosi * zsinh;
  const double a7 = -zcosg * zsinh + zsing * zcosi * zcosh;
  const double a8 = zsing * zsini;
  const double a9 = zsing * zsinh + zcosg * zcosi * zcosh;
  const double a10 = zcosg * zsini;
  const double a2 = o.cos_i * a7 + o.sin_i * a8;
  const double a4 = o.cos_i * a9 + o.sin_i * a10;
  const double a5 = -o.sin_i * a7 + o.cos_i * a8;
  const double a6 = -o.sin_i * a9 + o.cos_i * a10;

  const double x1 = a1 * o.cos_w + a2 * o.sin_w;
  const double x2 = a3 * o.cos_w + a4 * o.sin_w;
  const double x3 = -a1 * o.sin_w + a2 * o.cos_w;
  const double x4 = -a3 * o.sin_w + a4 * o.cos_w;
  const double x5 = a5 * o.sin_w;
  const double x6 = a6 * o.sin_w;
  const double x7 = a5 * o.cos_w;
  const double x8 = a6 * o.cos_w;

  BodyTerms b{};
  const double emsq = o.emsq;
  b.z31 = 12.0 * x1 * x1 - 3.0 * x3 * x3;
  b.z32 = 24.0 * x1 * x2 - 6.0 * x3 * x4;
  b.z33 = 12.0 * x2 * x2 - 3.0 * x4 * x4;
  b.z1 = 3.0 * (a1 * a1 + a2 * a2) + b.z31 * emsq;
  b.z2 = 6.0 * (a1 * a3 + a2 * a4) + b.z32 * emsq;
  b.z3 = 3.0 * (a3 * a3 + a4 * a4) + b.z33 * emsq;
  b.z11 = -6.0 * a1 * a5 + emsq * (-24.0 * x1 * x7 - 6.0 * x3 * x5);
  b.z12 = -6.0 * (a1 * a6 + a3 * a5) + emsq * (-24.0 * (x2 * x7 + x1 * x8) - 6.0 * (x3 * x6 + x4 * x5));
  b.z13 = -6.0 * a3 * a6 + emsq * (-24.0 * x2 * x8 - 6.0 * x4 * x6);
  b.z21 = 6.0 * a2 * a5 + emsq * (24.0 * x1 * x5 - 6.0 * x3 * x7);
  b.z22 = 6.0 * (a4 * a5 + a2 * a6) + emsq * (24.0 * (x2 * x5 + x1 * x6) - 6.0 * (x4 * x7 + x3 * x8));
  b.z23 = 6.0 * a4 * a6 + emsq * (24.0 * x2 * x6 - 6.0 * x4 * x8);
  b.z1 = b.z1 + b.z1 + o.betasq * b.z31;
  b.z2 = b.z2 + b.z2 + o.betasq * b.z32;
  b.z3 = b.z3 + b.z3 + o.betasq * b.z33;
  b.s3 = cc / o.n_rad_per_min;
  b.s2 = -0.5 * b.s3 / o.rtemsq;
  b.s4 = b.s3 * o.rtemsq;
  b.s1 = -15.0 * o.em * b.s4;
  b.s5 = x1 * x3 + x2 * x4;
  b.s6 = x2 * x3 + x1 * x4;
  b.s7 = x2 * x4 - x1 * x3;
  return b;
}

//! One harmonic block of DPPER: the periodic part of one body at mean anomaly zm.
struct BodyPeriodic {
  double e, i, l, gh, h;
};

BodyPeriodic bodyPeriodic(double zm, double ecc_body, double ce2, double ce3, double ci2, double ci3,
                          double cl2, double cl3, double cl4, double cgh2, double cgh3, double cgh4,
                          double ch2, double ch3) {
  const double zf = zm + 2.0 * ecc_body * std::sin(zm);
  const double sinzf = std::sin(zf);
  const double f2 = 0.5 * sinzf * sinzf - 0.25;
  const double f3 = -0.5 * sinzf * std::cos(zf);
  return {ce2 * f2 + ce3 * f3, ci2 * f2 + ci3 * f3, cl2 * f2 + cl3 * f3 + cl4 * sinzf,
          cgh2 * f2 + cgh3 * f3 + cgh4 * sinzf, ch2 * f2 + ch3 * f3};
}

std::string formatMinutes(double t_min) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", t_min);
  return buf;
}

}  // namespace

Sgp4Propagator::Periodics Sgp4Propagator::lunarSolarPeriodics(double t_min) const {
  const DeepSpace& d = deep_;
  const BodyPeriodic sun = bodyPeriodic(d.zmos_rad + kZns * t_min, kZes, d.se2, d.se3, d.si2, d.si3,
                                        d.sl2, d.sl3, d.sl4, d.sgh2, d.sgh3, d.sgh4, d.sh2, d.sh3);
  const BodyPeriodic moon = bodyPeriodic(d.zmol_rad + kZnl * t_min, kZel, d.ee2, d.e3, d.xi2, d.xi3,
                                         d.xl2, d.xl3, d.xl4, d.xgh2, d.xgh3, d.xgh4, d.xh2, d.xh3);
  return {sun.e + moon.e, sun.i + moon.i, sun.l + moon.l, sun.gh + moon.gh, sun.h + moon.h};
}

void Sgp4Propagator::fail(int code, double t_min, const std::string& what) const {
  throw NumericalError("SGP4 error " + std::to_string(code) + " for satellite " +
                       std::to_string(catalog_number_) + " at " + formatMinutes(t_min) +
                       " min from the TLE epoch: " + what);
}

Sgp4Propagator::Sgp4Propagator(const TleElements& tle)
    : epoch_(tle.epoch), catalog_number_(tle.catalog_number) {
  const double ecc = tle.eccentricity;
  const double incl = tle.inclination_rad;
  const double n_kozai = tle.mean_motion_rev_per_day * kTwoPi / kMinutesPerDay;  // [rad/min]
  const double values[] = {ecc, incl, tle.raan_rad, tle.arg_perigee_rad, tle.mean_anomaly_rad,
                           n_kozai, tle.bstar_per_earth_radii, tle.epoch_day_of_year};
  for (double v : values)
    if (!std::isfinite(v)) fail(0, 0.0, "non-finite element in the TLE");
  if (!(ecc >= 0.0 && ecc < 1.0)) fail(1, 0.0, "eccentricity outside [0, 1)");
  if (!(n_kozai > 0.0)) fail(2, 0.0, "mean motion <= 0");
  if (!(incl >= 0.0 && incl <= kPi)) fail(0, 0.0, "inclination outside [0, pi]");

  Mean& m = mean_;
  m.ecc = ecc;
  m.incl_rad = incl;
  m.node_rad = tle.raan_rad;
  m.argp_rad = tle.arg_perigee_rad;
  m.m_rad = tle.mean_anomaly_rad;
  m.bstar_per_er = tle.bstar_per_earth_radii;
  // Days since 1949-12-31 00:00 (JD 2433281.5): JD at 0h of day 0 of the year, plus the day.
  const int y = tle.epoch_year;
  const double jd_epoch = 365.0 * y + std::floor((y - 1) / 4.0) + 1721044.5 + tle.epoch_day_of_year;
  m.epoch_days_since_1950 = jd_epoch - 2433281.5;

  // --- Recover the Brouwer mean motion and semi-major axis from the Kozai mean motion.
  const double eccsq = ecc * ecc;
  const double omeosq = 1.0 - eccsq;
  const double rteosq = std::sqrt(omeosq);
  const double cosio = std::cos(incl);
  const double sinio = std::sin(incl);
  const double cosio2 = cosio * cosio;
  {
    const double ak = std::pow(kXke / n_kozai, kTwoThirds);
    const double d1 = 0.75 * kJ2 * (3.0 * cosio2 - 1.0) / (rteosq * omeosq);
    double del = d1 / (ak * ak);
    const double adel = ak * (1.0 - del * del - del * (1.0 / 3.0 + 134.0 * del * del / 81.0));
    del = d1 / (adel * adel);
    m.n_rad_per_min = n_kozai / (1.0 + del);
  }
  const double n0 = m.n_rad_per_min;
  if (!(n0 > 0.0) || !std::isfinite(n0)) fail(2, 0.0, "mean motion <= 0 after un-Kozai");
  const double ao = std::pow(kXke / n0, kTwoThirds);   // [er]
  const double po = ao * omeosq;                       // [er] semi-latus rectum
  const double con42 = 1.0 - 5.0 * cosio2;
  c_.con41 = -con42 - cosio2 - cosio2;                 // 3 cos^2 i - 1
  const double posq = po * po;
  const double rp = ao * (1.0 - ecc);                  // [er] perigee radius
  m.gsto_rad = gmstIau82_rad(jd_epoch);                // opsmode 'i'

  // --- Atmosphere: s and (q0 - s)^4, adjusted for low perigees.
  c_.simple_drag = rp < (220.0 / kEarthRadius_km + 1.0);
  double sfour = 78.0 / kEarthRadius_km + 1.0;         // [er]
  double qzms24 = std::pow((120.0 - 78.0) / kEarthRadius_km, 4);
  const double perigee_km = (rp - 1.0) * kEarthRadius_km;
  if (perigee_km < 156.0) {
    double s_km = perigee_km - 78.0;
    if (perigee_km < 98.0) s_km = 20.0;
    qzms24 = std::pow((120.0 - s_km) / kEarthRadius_km, 4);
    sfour = s_km / kEarthRadius_km + 1.0;
  }
  const double pinvsq = 1.0 / posq;
  const double tsi = 1.0 / (ao - sfour);
  c_.eta = ao * ecc * tsi;
  const double eta = c_.eta;
  const double etasq = eta * eta;
  const double eeta = ecc * eta;
  const double psisq = std::fabs(1.0 - etasq);
  const double coef = qzms24 * std::pow(tsi, 4);
  const double coef1 = coef / std::pow(psisq, 3.5);
  const double cc2 = coef1 * n0 *
                     (ao * (1.0 + 1.5 * etasq + eeta * (4.0 + etasq)) +
                      0.375 * kJ2 * tsi / psisq * c_.con41 * (8.0 + 3.0 * etasq * (8.0 + etasq)));
  const double bstar = m.bstar_per_er;
  c_.cc1_per_min = bstar * cc2;
  double cc3 = 0.0;
  if (ecc > 1.0e-4) cc3 = -2.0 * coef * tsi * kJ3overJ2 * n0 * sinio / ecc;
  c_.x1mth2 = 1.0 - cosio2;
  c_.cc4_per_min = 2.0 * n0 * coef1 * ao * omeosq *
                   (eta * (2.0 + 0.5 * etasq) + ecc * (0.5 + 2.0 * etasq) -
                    kJ2 * tsi / (ao * psisq) *
                        (-3.0 * c_.con41 * (1.0 - 2.0 * eeta + etasq * (1.5 - 0.5 * eeta)) +
                         0.75 * c_.x1mth2 * (2.0 * etasq - eeta * (1.0 + etasq)) * std::cos(2.0 * m.argp_rad)));
  c_.cc5_er = 2.0 * coef1 * ao * omeosq * (1.0 + 2.75 * (etasq + eeta) + eeta * etasq);

  // --- Secular rates from J2, J4 (and J2^2).
  const double cosio4 = cosio2 * cosio2;
  const double temp1 = 1.5 * kJ2 * pinvsq * n0;
  const double temp2 = 0.5 * temp1 * kJ2 * pinvsq;
  const double temp3 = -0.46875 * kJ4 * pinvsq * pinvsq * n0;
  m.mdot_rad_per_min = n0 + 0.5 * temp1 * rteosq * c_.con41 +
                       0.0625 * temp2 * rteosq * (13.0 - 78.0 * cosio2 + 137.0 * cosio4);
  m.argpdot_rad_per_min = -0.5 * temp1 * con42 + 0.0625 * temp2 * (7.0 - 114.0 * cosio2 + 395.0 * cosio4) +
                          temp3 * (3.0 - 36.0 * cosio2 + 49.0 * cosio4);
  const double xhdot1 = -temp1 * cosio;
  m.nodedot_rad_per_min = xhdot1 + (0.5 * temp2 * (4.0 - 19.0 * cosio2) + 2.0 * temp3 * (3.0 - 7.0 * cosio2)) * cosio;
  const double xpidot = m.argpdot_rad_per_min + m.nodedot_rad_per_min;
  c_.omgcof_rad_per_min = bstar * cc3 * std::cos(m.argp_rad);
  c_.xmcof_er = ecc > 1.0e-4 ? -kTwoThirds * coef * bstar / eeta : 0.0;
  c_.nodecf_rad_per_min2 = 3.5 * omeosq * xhdot1 * c_.cc1_per_min;
  c_.t2cof_per_min2 = 1.5 * c_.cc1_per_min;
  // Guard against 1 + cos i = 0 at i = 180 degrees (Vallado 2006).
  const double one_plus_cos = std::fabs(cosio + 1.0) > 1.5e-12 ? 1.0 + cosio : 1.5e-12;
  c_.xlcof = -0.25 * kJ3overJ2 * sinio * (3.0 + 5.0 * cosio) / one_plus_cos;
  c_.aycof = -0.5 * kJ3overJ2 * sinio;
  c_.delmo = std::pow(1.0 + eta * std::cos(m.m_rad), 3);
  c_.sinmao = std::sin(m.m_rad);
  c_.x7thm1 = 7.0 * cosio2 - 1.0;

  // --- Deep space (SDP4) when the period is at least 225 minutes.
  if (kTwoPi / n0 >= 225.0) {
    deep_space_ = true;
    c_.simple_drag = true;
    DeepSpace& d = deep_;

    // DSCOM: lunar and solar geometry at epoch.
    const OrbitAngles o{sinio,       cosio, std::sin(m.argp_rad), std::cos(m.argp_rad), ecc, eccsq,
                        1.0 - eccsq, std::sqrt(1.0 - eccsq), n0};
    const double snodm = std::sin(m.node_rad);
    const double cnodm = std::cos(m.node_rad);
    const double day = m.epoch_days_since_1950 + 18261.5;  // days since J2000 - 0.5 (1900 Jan 0.5 based)
    const double xnodce = std::fmod(4.5236020 - 9.2422029e-4 * day, kTwoPi);  // lunar node
    const double stem = std::sin(xnodce);
    const double ctem = std::cos(xnodce);
    const double zcosil = 0.91375164 - 0.03568096 * ctem;
    const double zsinil = std::sqrt(1.0 - zcosil * zcosil);
    const double zsinhl = 0.089683511 * stem / zsinil;
    const double zcoshl = std::sqrt(1.0 - zsinhl * zsinhl);
    const double gam = 5.8351514 + 0.0019443680 * day;
    double zx = 0.39785416 * stem / zsinil;
    const double zy = zcoshl * ctem + 0.91744867 * zsinhl * stem;
    zx = std::atan2(zx, zy);
    zx = gam + zx - xnodce;
    const double zcosgl = std::cos(zx);
    const double zsingl = std::sin(zx);

    const BodyTerms sun = bodyTerms(o, kZcosgs, kZsings, kZcosis, kZsinis, cnodm, snodm, kC1ss);
    const BodyTerms moon = bodyTerms(o, zcosgl, zsingl, zcosil, zsinil, zcoshl * cnodm + zsinhl * snodm,
                                     snodm * zcoshl - cnodm * zsinhl, kC1l);
    d.zmol_rad = std::fmod(4.7199672 + 0.22997150 * day - gam, kTwoPi);
    d.zmos_rad = std::fmod(6.2565837 + 0.017201977 * day, kTwoPi);

    const double emsq = eccsq;
    d.se2 = 2.0 * sun.s1 * sun.s6;
    d.se3 = 2.0 * sun.s1 * sun.s7;
    d.si2 = 2.0 * sun.s2 * sun.z12;
    d.si3 = 2.0 * sun.s2 * (sun.z13 - sun.z11);
    d.sl2 = -2.0 * sun.s3 * sun.z2;
    d.sl3 = -2.0 * sun.s3 * (sun.z3 - sun.z1);
    d.sl4 = -2.0 * sun.s3 * (-21.0 - 9.0 * emsq) * kZes;
    d.sgh2 = 2.0 * sun.s4 * sun.z32;
    d.sgh3 = 2.0 * sun.s4 * (sun.z33 - sun.z31);
    d.sgh4 = -18.0 * sun.s4 * kZes;
    d.sh2 = -2.0 * sun.s2 * sun.z22;
    d.sh3 = -2.0 * sun.s2 * (sun.z23 - sun.z21);
    d.ee2 = 2.0 * moon.s1 * moon.s6;
    d.e3 = 2.0 * moon.s1 * moon.s7;
    d.xi2 = 2.0 * moon.s2 * moon.z12;
    d.xi3 = 2.0 * moon.s2 * (moon.z13 - moon.z11);
    d.xl2 = -2.0 * moon.s3 * moon.z2;
    d.xl3 = -2.0 * moon.s3 * (moon.z3 - moon.z1);
    d.xl4 = -2.0 * moon.s3 * (-21.0 - 9.0 * emsq) * kZel;
    d.xgh2 = 2.0 * moon.s4 * moon.z32;
    d.xgh3 = 2.0 * moon.s4 * (moon.z33 - moon.z31);
    d.xgh4 = -18.0 * moon.s4 * kZel;
    d.xh2 = -2.0 * moon.s2 * moon.z22;
    d.xh3 = -2.0 * moon.s2 * (moon.z23 - moon.z21);
    // The reference initialises the epoch offsets to zero and DPPER at init leaves the
    // elements alone (Vallado 2006): the periodics are applied as is, not relative to epoch.
    d.peo = d.pinco_rad = d.plo_rad = d.pgho_rad = d.pho_rad = 0.0;

    // DSINIT: lunar-solar secular rates.
    const double inclm = incl;
    const double sinim = sinio;
    const double cosim = cosio;
    const bool near_equatorial = inclm < 5.2359877e-2 || inclm > kPi - 5.2359877e-2;  // 3 degrees
    const double ses = sun.s1 * kZns * sun.s5;
    const double sis = sun.s2 * kZns * (sun.z11 + sun.z13);
    const double sls = -kZns * sun.s3 * (sun.z1 + sun.z3 - 14.0 - 6.0 * emsq);
    const double sghs = sun.s4 * kZns * (sun.z31 + sun.z33 - 6.0);
    double shs = -kZns * sun.s2 * (sun.z21 + sun.z23);
    if (near_equatorial) shs = 0.0;
    if (sinim != 0.0) shs = shs / sinim;
    const double sgs = sghs - cosim * shs;
    d.dedt_per_min = ses + moon.s1 * kZnl * moon.s5;
    d.didt_rad_per_min = sis + moon.s2 * kZnl * (moon.z11 + moon.z13);
    d.dmdt_rad_per_min = sls - kZnl * moon.s3 * (moon.z1 + moon.z3 - 14.0 - 6.0 * emsq);
    const double sghl = moon.s4 * kZnl * (moon.z31 + moon.z33 - 6.0);
    double shll = -kZnl * moon.s2 * (moon.z21 + moon.z23);
    if (near_equatorial) shll = 0.0;
    d.domdt_rad_per_min = sgs + sghl;
    d.dnodt_rad_per_min = shs;
    if (sinim != 0.0) {
      d.domdt_rad_per_min -= cosim / sinim * shll;
      d.dnodt_rad_per_min += shll / sinim;
    }

    // DSINIT: resonance classification and coefficients.
    if (n0 < 0.0052359877 && n0 > 0.0034906585) d.irez = 1;             // ~ 1 rev/day
    if (n0 >= 8.26e-3 && n0 <= 9.24e-3 && ecc >= 0.5) d.irez = 2;        // ~ 2 rev/day
    const double theta = std::fmod(m.gsto_rad, kTwoPi);
    if (d.irez != 0) {
      const double aonv = std::pow(n0 / kXke, kTwoThirds);
      if (d.irez == 2) {
        const double cosisq = cosim * cosim;
        const double e = ecc;
        const double e2 = eccsq;
        const double e3c = e * e2;
        const double g201 = -0.306 - (e - 0.64) * 0.440;
        double g211, g310, g322, g410, g422, g520, g521, g532, g533;
        if (e <= 0.65) {
          g211 = 3.616 - 13.2470 * e + 16.2900 * e2;
          g310 = -19.302 + 117.3900 * e - 228.4190 * e2 + 156.5910 * e3c;
          g322 = -18.9068 + 109.7927 * e - 214.6334 * e2 + 146.5816 * e3c;
          g410 = -41.122 + 242.6940 * e - 471.0940 * e2 + 313.9530 * e3c;
          g422 = -146.407 + 841.8800 * e - 1629.014 * e2 + 1083.4350 * e3c;
          g520 = -532.114 + 3017.977 * e - 5740.032 * e2 + 3708.2760 * e3c;
        } else {
          g211 = -72.099 + 331.819 * e - 508.738 * e2 + 266.724 * e3c;
          g310 = -346.844 + 1582.851 * e - 2415.925 * e2 + 1246.113 * e3c;
          g322 = -342.585 + 1554.908 * e - 2366.899 * e2 + 1215.972 * e3c;
          g410 = -1052.797 + 4758.686 * e - 7193.992 * e2 + 3651.957 * e3c;
          g422 = -3581.690 + 16178.110 * e - 24462.770 * e2 + 12422.520 * e3c;
          if (e > 0.715)
            g520 = -5149.66 + 29936.92 * e - 54087.36 * e2 + 31324.56 * e3c;
          else
            g520 = 1464.74 - 4664.75 * e + 3763.64 * e2;
        }
        if (e < 0.7) {
          g533 = -919.22770 + 4988.6100 * e - 9064.7700 * e2 + 5542.21 * e3c;
          g521 = -822.71072 + 4568.6173 * e - 8491.4146 * e2 + 5337.524 * e3c;
          g532 = -853.66600 + 4690.2500 * e - 8624.7700 * e2 + 5341.4 * e3c;
        } else {
          g533 = -37995.780 + 161616.52 * e - 229838.20 * e2 + 109377.94 * e3c;
          g521 = -51752.104 + 218913.95 * e - 309468.16 * e2 + 146349.42 * e3c;
          g532 = -40023.880 + 170470.89 * e - 242699.48 * e2 + 115605.82 * e3c;
        }
        const double sini2 = sinim * sinim;
        const double f220 = 0.75 * (1.0 + 2.0 * cosim + cosisq);
        const double f221 = 1.5 * sini2;
        const double f321 = 1.875 * sinim * (1.0 - 2.0 * cosim - 3.0 * cosisq);
        const double f322 = -1.875 * sinim * (1.0 + 2.0 * cosim - 3.0 * cosisq);
        const double f441 = 35.0 * sini2 * f220;
        const double f442 = 39.3750 * sini2 * sini2;
        const double f522 = 9.84375 * sinim *
                            (sini2 * (1.0 - 2.0 * cosim - 5.0 * cosisq) + 0.33333333 * (-2.0 + 4.0 * cosim + 6.0 * cosisq));
        const double f523 = sinim * (4.92187512 * sini2 * (-2.0 - 4.0 * cosim + 10.0 * cosisq) +
                                     6.56250012 * (1.0 + 2.0 * cosim - 3.0 * cosisq));
        const double f542 = 29.53125 * sinim * (2.0 - 8.0 * cosim + cosisq * (-12.0 + 8.0 * cosim + 10.0 * cosisq));
        const double f543 = 29.53125 * sinim * (-2.0 - 8.0 * cosim + cosisq * (12.0 + 8.0 * cosim - 10.0 * cosisq));
        // Tesseral harmonic strengths (Report #3 root22 ... root54).
        constexpr double root22 = 1.7891679e-6, root32 = 3.7393792e-7, root44 = 7.3636953e-9;
        constexpr double root52 = 1.1428639e-7, root54 = 2.1765803e-9;
        const double xno2 = n0 * n0;
        const double ainv2 = aonv * aonv;
        double t1 = 3.0 * xno2 * ainv2;
        double tt = t1 * root22;
        d.d2201 = tt * f220 * g201;
        d.d2211 = tt * f221 * g211;
        t1 *= aonv;
        tt = t1 * root32;
        d.d3210 = tt * f321 * g310;
        d.d3222 = tt * f322 * g322;
        t1 *= aonv;
        tt = 2.0 * t1 * root44;
        d.d4410 = tt * f441 * g410;
        d.d4422 = tt * f442 * g422;
        t1 *= aonv;
        tt = t1 * root52;
        d.d5220 = tt * f522 * g520;
        d.d5232 = tt * f523 * g532;
        tt = 2.0 * t1 * root54;
        d.d5421 = tt * f542 * g521;
        d.d5433 = tt * f543 * g533;
        d.xlamo_rad = std::fmod(m.m_rad + m.node_rad + m.node_rad - theta - theta, kTwoPi);
        d.xfact_rad_per_min = m.mdot_rad_per_min + d.dmdt_rad_per_min +
                              2.0 * (m.nodedot_rad_per_min + d.dnodt_rad_per_min - kEarthRotation_rad_per_min) - n0;
      } else {
        constexpr double q22 = 1.7891679e-6, q31 = 2.1460748e-6, q33 = 2.2123015e-7;
        const double g200 = 1.0 + emsq * (-2.5 + 0.8125 * emsq);
        const double g310 = 1.0 + 2.0 * emsq;
        const double g300 = 1.0 + emsq * (-6.0 + 6.60937 * emsq);
        const double f220 = 0.75 * (1.0 + cosim) * (1.0 + cosim);
        const double f311 = 0.9375 * sinim * sinim * (1.0 + 3.0 * cosim) - 0.75 * (1.0 + cosim);
        double f330 = 1.0 + cosim;
        f330 = 1.875 * f330 * f330 * f330;
        const double base = 3.0 * n0 * n0 * aonv * aonv;
        d.del2 = 2.0 * base * f220 * g200 * q22;
        d.del3 = 3.0 * base * f330 * g300 * q33 * aonv;
        d.del1 = base * f311 * g310 * q31 * aonv;
        d.xlamo_rad = std::fmod(m.m_rad + m.node_rad + m.argp_rad - theta, kTwoPi);
        d.xfact_rad_per_min = m.mdot_rad_per_min + xpidot - kEarthRotation_rad_per_min + d.dmdt_rad_per_min +
                              d.domdt_rad_per_min + d.dnodt_rad_per_min - n0;
      }
    }
  }

  if (!c_.simple_drag) {
    const double c1 = c_.cc1_per_min;
    const double cc1sq = c1 * c1;
    c_.d2_per_min2 = 4.0 * ao * tsi * cc1sq;
    const double tmp = c_.d2_per_min2 * tsi * c1 / 3.0;
    c_.d3_per_min3 = (17.0 * ao + sfour) * tmp;
    c_.d4_per_min4 = 0.5 * tmp * ao * tsi * (221.0 * ao + 31.0 * sfour) * c1;
    c_.t3cof_per_min3 = c_.d2_per_min2 + 2.0 * cc1sq;
    c_.t4cof_per_min4 = 0.25 * (3.0 * c_.d3_per_min3 + c1 * (12.0 * c_.d2_per_min2 + 10.0 * cc1sq));
    c_.t5cof_per_min5 = 0.2 * (3.0 * c_.d4_per_min4 + 12.0 * c1 * c_.d3_per_min3 +
                               6.0 * c_.d2_per_min2 * c_.d2_per_min2 + 15.0 * cc1sq * (2.0 * c_.d2_per_min2 + cc1sq));
  }
}

PosVel Sgp4Propagator::propagateTeme(const Epoch& t) const {
  return propagateTeme((t - epoch_).toSeconds() / units::kMinute);
}

PosVel Sgp4Propagator::propagateTeme(double t) const {
  if (!std::isfinite(t) || std::fabs(t) > kMaxMinutesFromEpoch)
    fail(0, t, "time from epoch not finite or beyond " + formatMinutes(kMaxMinutesFromEpoch) + " min");
  const Mean& m = mean_;
  const Coefficients& c = c_;

  // --- Secular gravity and atmospheric drag.
  const double xmdf = m.m_rad + m.mdot_rad_per_min * t;
  const double argpdf = m.argp_rad + m.argpdot_rad_per_min * t;
  const double nodedf = m.node_rad + m.nodedot_rad_per_min * t;
  double argpm = argpdf;
  double mm = xmdf;
  const double t2 = t * t;
  double nodem = nodedf + c.nodecf_rad_per_min2 * t2;
  double tempa = 1.0 - c.cc1_per_min * t;
  double tempe = m.bstar_per_er * c.cc4_per_min * t;
  double templ = c.t2cof_per_min2 * t2;
  if (!c.simple_drag) {
    const double delomg = c.omgcof_rad_per_min * t;
    const double delmtemp = 1.0 + c.eta * std::cos(xmdf);
    const double delm = c.xmcof_er * (delmtemp * delmtemp * delmtemp - c.delmo);
    mm = xmdf + delomg + delm;
    argpm = argpdf - (delomg + delm);
    const double t3 = t2 * t;
    const double t4 = t3 * t;
    tempa = tempa - c.d2_per_min2 * t2 - c.d3_per_min3 * t3 - c.d4_per_min4 * t4;
    tempe = tempe + m.bstar_per_er * c.cc5_er * (std::sin(mm) - c.sinmao);
    templ = templ + c.t3cof_per_min3 * t3 + t4 * (c.t4cof_per_min4 + t * c.t5cof_per_min5);
  }
  double nm = m.n_rad_per_min;
  double em = m.ecc;
  double inclm = m.incl_rad;

  if (deep_space_) {
    // --- DSPACE: lunar-solar secular terms and the resonance integration.
    const DeepSpace& d = deep_;
    em += d.dedt_per_min * t;
    inclm += d.didt_rad_per_min * t;
    argpm += d.domdt_rad_per_min * t;
    nodem += d.dnodt_rad_per_min * t;
    mm += d.dmdt_rad_per_min * t;
    if (d.irez != 0) {
      constexpr double fasx2 = 0.13130908, fasx4 = 2.8843198, fasx6 = 0.37448087;
      constexpr double g22 = 5.7686396, g32 = 0.95240898, g44 = 1.8014998, g52 = 1.0508330, g54 = 4.4108898;
      constexpr double step_min = 720.0;
      constexpr double step2_min2 = step_min * step_min / 2.0;
      const double theta = std::fmod(m.gsto_rad + t * kEarthRotation_rad_per_min, kTwoPi);
      // Always integrate from the epoch (the reference restarts there too whenever the
      // time is before its last step; the fixed 720 min grid makes both identical).
      double atime = 0.0;
      double xni = m.n_rad_per_min;
      double xli = d.xlamo_rad;
      const double delt = t > 0.0 ? step_min : -step_min;
      double xndt = 0, xldot = 0, xnddt = 0;
      for (;;) {
        if (d.irez != 2) {
          xndt = d.del1 * std::sin(xli - fasx2) + d.del2 * std::sin(2.0 * (xli - fasx4)) +
                 d.del3 * std::sin(3.0 * (xli - fasx6));
          xldot = xni + d.xfact_rad_per_min;
          xnddt = d.del1 * std::cos(xli - fasx2) + 2.0 * d.del2 * std::cos(2.0 * (xli - fasx4)) +
                  3.0 * d.del3 * std::cos(3.0 * (xli - fasx6));
          xnddt *= xldot;
        } else {
          const double xomi = m.argp_rad + m.argpdot_rad_per_min * atime;
          const double x2omi = xomi + xomi;
          const double x2li = xli + xli;
          xndt = d.d2201 * std::sin(x2omi + xli - g22) + d.d2211 * std::sin(xli - g22) +
                 d.d3210 * std::sin(xomi + xli - g32) + d.d3222 * std::sin(-xomi + xli - g32) +
                 d.d4410 * std::sin(x2omi + x2li - g44) + d.d4422 * std::sin(x2li - g44) +
                 d.d5220 * std::sin(xomi + xli - g52) + d.d5232 * std::sin(-xomi + xli - g52) +
                 d.d5421 * std::sin(xomi + x2li - g54) + d.d5433 * std::sin(-xomi + x2li - g54);
          xldot = xni + d.xfact_rad_per_min;
          xnddt = d.d2201 * std::cos(x2omi + xli - g22) + d.d2211 * std::cos(xli - g22) +
                  d.d3210 * std::cos(xomi + xli - g32) + d.d3222 * std::cos(-xomi + xli - g32) +
                  d.d5220 * std::cos(xomi + xli - g52) + d.d5232 * std::cos(-xomi + xli - g52) +
                  2.0 * (d.d4410 * std::cos(x2omi + x2li - g44) + d.d4422 * std::cos(x2li - g44) +
                         d.d5421 * std::cos(xomi + x2li - g54) + d.d5433 * std::cos(-xomi + x2li - g54));
          xnddt *= xldot;
        }
        if (std::fabs(t - atime) < step_min) break;
        xli = xli + xldot * delt + xndt * step2_min2;
        xni = xni + xndt * delt + xnddt * step2_min2;
        atime += delt;
      }
      const double ft = t - atime;
      nm = xni + xndt * ft + xnddt * ft * ft * 0.5;
      const double xl = xli + xldot * ft + xndt * ft * ft * 0.5;
      if (d.irez != 1)
        mm = xl - 2.0 * nodem + 2.0 * theta;
      else
        mm = xl - nodem - argpm + theta;
    }
  }

  if (!(nm > 0.0)) fail(2, t, "mean motion <= 0");
  const double am = std::pow(kXke / nm, kTwoThirds) * tempa * tempa;  // [er]
  nm = kXke / std::pow(am, 1.5);
  em -= tempe;
  if (!(em < 1.0 && em >= -0.001)) fail(1, t, "mean eccentricity outside [-0.001, 1)");
  if (em < 1.0e-6) em = 1.0e-6;
  mm += m.n_rad_per_min * templ;
  double xlm = mm + argpm + nodem;
  nodem = std::fmod(nodem, kTwoPi);
  argpm = std::fmod(argpm, kTwoPi);
  xlm = std::fmod(xlm, kTwoPi);
  mm = std::fmod(xlm - argpm - nodem, kTwoPi);

  // --- Lunar-solar long-period periodics (DPPER).
  double ep = em;
  double xincp = inclm;
  double argpp = argpm;
  double nodep = nodem;
  double mp = mm;
  double sinip = std::sin(inclm);
  double cosip = std::cos(inclm);
  double aycof = c.aycof;
  double xlcof = c.xlcof;
  double con41 = c.con41;
  double x1mth2 = c.x1mth2;
  double x7thm1 = c.x7thm1;
  if (deep_space_) {
    const Periodics p = lunarSolarPeriodics(t);
    const double pe = p.pe - deep_.peo;
    const double pinc = p.pinc_rad - deep_.pinco_rad;
    const double pl = p.pl_rad - deep_.plo_rad;
    const double pgh = p.pgh_rad - deep_.pgho_rad;
    double ph = p.ph_rad - deep_.pho_rad;
    xincp += pinc;
    ep += pe;
    const double sinp = std::sin(xincp);
    const double cosp = std::cos(xincp);
    if (xincp >= 0.2) {
      ph /= sinp;
      argpp += pgh - cosp * ph;
      nodep += ph;
      mp += pl;
    } else {
      // Lyddane's form for low inclinations: perturb (sin i sin h, sin i cos h) instead.
      const double sinop = std::sin(nodep);
      const double cosop = std::cos(nodep);
      const double alfdp = sinp * sinop + (ph * cosop + pinc * cosp * sinop);
      const double betdp = sinp * cosop + (-ph * sinop + pinc * cosp * cosop);
      nodep = std::fmod(nodep, kTwoPi);  // opsmode 'i': no shift of negative nodes
      double xls = mp + argpp + cosp * nodep;
      const double dls = pl + pgh - pinc * nodep * sinp;
      xls += dls;
      const double xnoh = nodep;
      nodep = std::atan2(alfdp, betdp);
      if (std::fabs(xnoh - nodep) > kPi) nodep += nodep < xnoh ? kTwoPi : -kTwoPi;
      mp += pl;
      argpp = xls - mp - cosp * nodep;
    }
    if (xincp < 0.0) {
      xincp = -xincp;
      nodep += kPi;
      argpp -= kPi;
    }
    if (ep < 0.0 || ep > 1.0) fail(3, t, "perturbed eccentricity outside [0, 1]");
    sinip = std::sin(xincp);
    cosip = std::cos(xincp);
    aycof = -0.5 * kJ3overJ2 * sinip;
    const double one_plus_cos = std::fabs(cosip + 1.0) > 1.5e-12 ? 1.0 + cosip : 1.5e-12;
    xlcof = -0.25 * kJ3overJ2 * sinip * (3.0 + 5.0 * cosip) / one_plus_cos;
    const double cosisq = cosip * cosip;
    con41 = 3.0 * cosisq - 1.0;
    x1mth2 = 1.0 - cosisq;
    x7thm1 = 7.0 * cosisq - 1.0;
  }

  // --- J3 long-period periodics.
  const double axnl = ep * std::cos(argpp);
  double temp = 1.0 / (am * (1.0 - ep * ep));
  const double aynl = ep * std::sin(argpp) + temp * aycof;
  const double xl = mp + argpp + nodep + temp * xlcof * axnl;

  // --- Kepler's equation for the eccentric longitude (damped Newton, at most 10 steps).
  const double u = std::fmod(xl - nodep, kTwoPi);
  double eo1 = u;
  double sineo1 = 0.0, coseo1 = 0.0;
  double tem5 = 9999.9;
  for (int k = 0; k < 10 && std::fabs(tem5) >= 1.0e-12; ++k) {
    sineo1 = std::sin(eo1);
    coseo1 = std::cos(eo1);
    tem5 = (u - aynl * coseo1 + axnl * sineo1 - eo1) / (1.0 - coseo1 * axnl - sineo1 * aynl);
    if (std::fabs(tem5) >= 0.95) tem5 = tem5 > 0.0 ? 0.95 : -0.95;
    eo1 += tem5;
  }

  // --- Short-period periodics.
  const double ecose = axnl * coseo1 + aynl * sineo1;
  const double esine = axnl * sineo1 - aynl * coseo1;
  const double el2 = axnl * axnl + aynl * aynl;
  const double pl = am * (1.0 - el2);
  if (pl < 0.0) fail(4, t, "semi-latus rectum < 0");
  const double rl = am * (1.0 - ecose);
  const double rdotl = std::sqrt(am) * esine / rl;
  const double rvdotl = std::sqrt(pl) / rl;
  const double betal = std::sqrt(1.0 - el2);
  temp = esine / (1.0 + betal);
  const double sinu = am / rl * (sineo1 - aynl - axnl * temp);
  const double cosu = am / rl * (coseo1 - axnl + aynl * temp);
  double su = std::atan2(sinu, cosu);
  const double sin2u = (cosu + cosu) * sinu;
  const double cos2u = 1.0 - 2.0 * sinu * sinu;
  temp = 1.0 / pl;
  const double temp1 = 0.5 * kJ2 * temp;
  const double temp2 = temp1 * temp;

  const double mrt = rl * (1.0 - 1.5 * temp2 * betal * con41) + 0.5 * temp1 * x1mth2 * cos2u;  // [er]
  su -= 0.25 * temp2 * x7thm1 * sin2u;
  const double xnode = nodep + 1.5 * temp2 * cosip * sin2u;
  const double xinc = xincp + 1.5 * temp2 * cosip * sinip * cos2u;
  const double mvt = rdotl - nm * temp1 * x1mth2 * sin2u / kXke;
  const double rvdot = rvdotl + nm * temp1 * (x1mth2 * cos2u + 1.5 * con41) / kXke;

  // --- Orientation: unit vectors along the radius (u) and the in-plane normal (v), TEME.
  const double sinsu = std::sin(su), cossu = std::cos(su);
  const double snod = std::sin(xnode), cnod = std::cos(xnode);
  const double sini = std::sin(xinc), cosi = std::cos(xinc);
  const double xmx = -snod * cosi;
  const double xmy = cnod * cosi;
  const Eigen::Vector3d uhat(xmx * sinsu + cnod * cossu, xmy * sinsu + snod * cossu, sini * sinsu);
  const Eigen::Vector3d vhat(xmx * cossu - cnod * sinsu, xmy * cossu - snod * sinsu, sini * cossu);

  if (mrt < 1.0) fail(6, t, "satellite has decayed (radius below one Earth radius)");
  PosVel pv;
  pv.position_m = (mrt * kEarthRadius_km * units::kKilometre) * uhat;
  pv.velocity_mps = ((mvt * uhat + rvdot * vhat) * kVelocityUnit_kmps) * units::kKilometre;
  if (!pv.position_m.allFinite() || !pv.velocity_mps.allFinite()) fail(0, t, "non-finite state");
  return pv;
}

}  // namespace lnss::gnss
