#include "line_lanes.hpp"

#include <cmath>
#include <cstdint>

#include "lnss/core/constants.hpp"
#include "lnss/core/units.hpp"
#include "lnss/link/attitude.hpp"
#include "lnss/shapes/segment_clip.hpp"

// An AVX2 clone of each stage beside the baseline one, chosen at load time (GCC's function
// multi-versioning). AVX2 without FMA: no product is fused into a sum, so every clone rounds as
// the scalar code (the module compiles with -ffp-contract=off as well).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define LNSS_LANE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define LNSS_LANE_CLONES
#endif

namespace lnss::visibility::lanes {
namespace {

constexpr double kC = units::kSpeedOfLight_mps;

// The transmit loop for one light-time setting, on restrict-qualified rows (the vectoriser
// needs to know that no store of the loop aliases a node row or another output).
template <bool kLightTime>
inline void transmitLoop(const EpochInputs& e, std::size_t first, std::size_t n, const double* __restrict a,
                         const double* __restrict b, double* __restrict gx, double* __restrict gy, double* __restrict gz,
                         double* __restrict gvx, double* __restrict gvy, double* __restrict gvz,
                         std::uint8_t* __restrict bus) {
  const std::size_t S = e.stride;
  const double Lx = e.lnss[0], Ly = e.lnss[1], Lz = e.lnss[2], dt1_s = e.dt1_s;
  // The weights rebuilt from scalars: a copy of e.w is read back through e, which the loop's
  // stores might alias, and the loop would not vectorise.
  const interp::CubicWeights wv{e.w.value.y0, e.w.value.dy0, e.w.value.y1, e.w.value.dy1};
  const interp::CubicWeights wd{e.w.derivative.y0, e.w.derivative.dy0, e.w.derivative.y1, e.w.derivative.dy1};
  // The twelve node rows of these satellites (x, y, z, vx, vy, vz at nodes i and i + 1).
  const double *rx0 = a + first, *ry0 = a + S + first, *rz0 = a + 2 * S + first;
  const double *vx0 = a + 3 * S + first, *vy0 = a + 4 * S + first, *vz0 = a + 5 * S + first;
  const double *rx1 = b + first, *ry1 = b + S + first, *rz1 = b + 2 * S + first;
  const double *vx1 = b + 3 * S + first, *vy1 = b + 4 * S + first, *vz1 = b + 5 * S + first;
  for (std::size_t j = 0; j < n; ++j) {
    // The GPS state at t_rx - dt1 (interp::apply, component by component).
    double px = interp::apply(wv, rx0[j], vx0[j], rx1[j], vx1[j]);
    double py = interp::apply(wv, ry0[j], vy0[j], ry1[j], vy1[j]);
    double pz = interp::apply(wv, rz0[j], vz0[j], rz1[j], vz1[j]);
    double vx = interp::apply(wd, rx0[j], vx0[j], rx1[j], vx1[j]);
    double vy = interp::apply(wd, ry0[j], vy0[j], ry1[j], vy1[j]);
    double vz = interp::apply(wd, rz0[j], vz0[j], rz1[j], vz1[j]);
    if constexpr (kLightTime) {
      // Light time: t_tx = t_rx - |r_L(t_rx) - r_G(t_tx)| / c by one fixed-point step from the
      // Earth-centre light time dt1 = |r_L| / c, within 0.09 s (26 560 km / c) of the solution:
      // the step contracts the error by |v_G| / c = 1.3e-5, to 1.2e-6 s (< 5 mm of GPS motion).
      // The state at the stepped time by a second-order Taylor step with the two-body
      // acceleration (|tau| < 0.09 s: the J2 part left out moves the satellite by < 5 um and
      // its velocity by < 1e-4 m/s), not by a second table lookup.
      const double dx = Lx - px, dy = Ly - py, dz = Lz - pz;
      const double tau = dt1_s - std::sqrt(dx * dx + dy * dy + dz * dz) / kC;
      const double r2 = px * px + py * py + pz * pz;
      const double f = -constants::kEarthGm_m3ps2 / (r2 * std::sqrt(r2));
      const double ax = f * px, ay = f * py, az = f * pz, c = 0.5 * tau * tau;
      px = px + (tau * vx + c * ax);
      py = py + (tau * vy + c * ay);
      pz = pz + (tau * vz + c * az);
      vx = vx + tau * ax;
      vy = vy + tau * ay;
      vz = vz + tau * az;
    }
    gx[j] = px, gy[j] = py, gz[j] = pz, gvx[j] = vx, gvy[j] = vy, gvz[j] = vz;
    // The back hemisphere of the Earth-deck panel looks through the satellite's own bus: the
    // angle from the nadir boresight -r_G exceeds 90 deg exactly when r_G.(r_L - r_G) > 0.
    bus[j] = px * (Lx - px) + py * (Ly - py) + pz * (Lz - pz) > 0.0;
  }
}

}  // namespace

LNSS_LANE_CLONES void transmit(const EpochInputs& e, std::size_t first, Lanes& x) {
  const std::size_t n = x.n;
  for (std::size_t j = 0; j < n; ++j) x.sat[j] = static_cast<std::uint32_t>(first + j);
  // Two loops (with and without light time) rather than a test per lane: each vectorises.
  if (e.light_time)
    transmitLoop<true>(e, first, n, e.node_a, e.node_b, x.gx, x.gy, x.gz, x.gvx, x.gvy, x.gvz, x.flag);
  else
    transmitLoop<false>(e, first, n, e.node_a, e.node_b, x.gx, x.gy, x.gz, x.gvx, x.gvy, x.gvz, x.flag);
}

LNSS_LANE_CLONES void geometry(const EpochInputs& e, Lanes& x) {
  const double Lx = e.lnss[0], Ly = e.lnss[1], Lz = e.lnss[2], Lvx = e.lnss[3], Lvy = e.lnss[4], Lvz = e.lnss[5];
  for (std::size_t j = 0; j < x.n; ++j) {
    const double dx = Lx - x.gx[j], dy = Ly - x.gy[j], dz = Lz - x.gz[j];
    const double range = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double ux = dx / range, uy = dy / range, uz = dz / range;
    const double closing = ux * (Lvx - x.gvx[j]) + uy * (Lvy - x.gvy[j]) + uz * (Lvz - x.gvz[j]);
    // d(range)/dt_rx with dt_tx/dt_rx = 1 - rangerate/c: rate = u.(v_L - v_G) / (1 - u.v_G/c).
    const double uv = ux * x.gvx[j] + uy * x.gvy[j] + uz * x.gvz[j];
    x.range_m[j] = range;
    x.rate_mps[j] = e.light_time ? closing / (1.0 - uv / kC) : closing;
  }
}

LNSS_LANE_CLONES void shells(const EpochInputs& e, const Shells& s, Lanes& x) {
  const double Lx = e.lnss[0], Ly = e.lnss[1], Lz = e.lnss[2];
  for (std::size_t j = 0; j < x.n; ++j) {
    const double dx = Lx - x.gx[j], dy = Ly - x.gy[j], dz = Lz - x.gz[j];
    const shapes::InnerSpan span = shapes::innerSpan(x.range_m[j], s.margin_m);  // less the end margins
    const std::uint8_t ev = shapes::shellVerdictComponents(x.gx[j] - e.earth_c[0], x.gy[j] - e.earth_c[1], x.gz[j] - e.earth_c[2],
                                                           dx, dy, dz, span.t_lo, span.t_hi, s.earth_in_m, s.earth_out_m);
    const std::uint8_t mv = shapes::shellVerdictComponents(x.gx[j] - e.moon_c[0], x.gy[j] - e.moon_c[1], x.gz[j] - e.moon_c[2],
                                                           dx, dy, dz, span.t_lo, span.t_hi, s.moon_in_m, s.moon_out_m);
    const auto blocked = static_cast<std::uint8_t>(shapes::ShellVerdict::Blocked);
    const auto clear = static_cast<std::uint8_t>(shapes::ShellVerdict::Clear);
    x.flag[j] = static_cast<std::uint8_t>(ev | ((ev == blocked ? clear : mv) << 2));
  }
}

LNSS_LANE_CLONES void angles(const EpochInputs& e, Lanes& x) {
  const double Lx = e.lnss[0], Ly = e.lnss[1], Lz = e.lnss[2];
  std::uint8_t general[kLanes];
  for (std::size_t j = 0; j < x.n; ++j) {
    double off, az, c, d;
    const bool regular = link::detail::gpsBodyAnglesRegular(x.gx[j], x.gy[j], x.gz[j], e.sun[0], e.sun[1], e.sun[2], Lx,
                                                            Ly, Lz, off, az);
    // Receive: the angle from the LNSS antenna's boresight -r_L to the GPS direction -d.
    link::detail::crossNormDot(-Lx, -Ly, -Lz, -(Lx - x.gx[j]), -(Ly - x.gy[j]), -(Lz - x.gz[j]), c, d);
    x.tx_off_rad[j] = off;
    x.tx_az_rad[j] = az;
    x.rx_off_rad[j] = fastAtan2Regular(c, d);
    general[j] = !regular || fastAtan2Special(c, d);
  }
  // The rare lanes off the regular path (the Sun on a boresight line, a zero argument pair).
  for (std::size_t j = 0; j < x.n; ++j) {
    if (!general[j]) continue;
    const Eigen::Vector3d g(x.gx[j], x.gy[j], x.gz[j]), l(Lx, Ly, Lz);
    const link::BodyAngles a = link::gpsBodyAngles(g, Eigen::Vector3d(e.sun[0], e.sun[1], e.sun[2]), l);
    x.tx_off_rad[j] = a.off_boresight_rad;
    x.tx_az_rad[j] = a.azimuth_rad;
    x.rx_off_rad[j] = link::offBoresight(-l, -(l - g));
  }
}

}  // namespace lnss::visibility::lanes
