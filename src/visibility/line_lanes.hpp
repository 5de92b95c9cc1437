// line_lanes.hpp (private to the visibility module) — the lines of sight of one epoch as
// structure-of-arrays lanes: the vectorised kernel behind VisibilityModel's batch and, with one
// lane, its single lines (the same arithmetic for both, so the scan and the edge refinement
// agree bit for bit).
//
// Stages, each a loop over lanes without branches on the data (compilers vectorise them; on
// x86-64 with GCC an AVX2 clone is chosen at run time, without FMA so that every clone rounds
// as the scalar code does):
//   transmit   the GPS table's Hermite interpolation at t_rx - |r_L|/c (interp::apply's
//              arithmetic), one light-time step and the GPS-bus test;
//   geometry   range, range rate (light-time corrected);
//   shells     the occluder's bounding shells (shapes::shellVerdict's arithmetic);
//   angles     transmit off-boresight and azimuth in the yaw-steered frame, receive
//              off-boresight (link::detail::gpsBodyAnglesRegular and crossNormDot, the
//              functions link::gpsBodyAngles and offBoresight are made of).
// The link budget itself (antenna patterns by block, log10) stays per line.
#pragma once

#include <cstddef>
#include <cstdint>

#include "lnss/core/interpolation.hpp"

namespace lnss::visibility::lanes {

constexpr std::size_t kLanes = 64;  //!< lines per pass (an epoch holds up to 68 GPS + Galileo)

//! What every line of the epoch shares.
struct EpochInputs {
  const double* node_a = nullptr;  //!< GPS table node i: 6 rows of `stride` values
  const double* node_b = nullptr;  //!< node i + 1
  std::size_t stride = 0;          //!< satellites per row
  interp::CubicHermite w{};        //!< Hermite weights at t_rx - dt1
  double lnss[6] = {};             //!< LNSS position [m] and velocity [m/s], GCRF, at reception
  double dt1_s = 0.0;              //!< |r_L| / c (0 without light time)
  bool light_time = true;
  double sun[3] = {};              //!< the Sun [m], GCRF (yaw steering)
  double earth_c[3] = {}, moon_c[3] = {};  //!< body centres [m], GCRF (shells)
};

//! Up to kLanes lines: which satellite, and what the stages computed.
struct Lanes {
  std::size_t n = 0;
  std::uint32_t sat[kLanes];
  alignas(64) double gx[kLanes], gy[kLanes], gz[kLanes], gvx[kLanes], gvy[kLanes], gvz[kLanes];  //!< transmitter
  alignas(64) double range_m[kLanes], rate_mps[kLanes];
  alignas(64) double tx_off_rad[kLanes], tx_az_rad[kLanes], rx_off_rad[kLanes];
  std::uint8_t flag[kLanes];  //!< transmit: 1 = ends in the GPS bus; shells: a shapes::ShellVerdict pair
};

//! Shell radii as shapes::BoundingShells holds them.
struct Shells {
  double margin_m, earth_in_m, earth_out_m, moon_in_m, moon_out_m;
};

void transmit(const EpochInputs& e, std::size_t first, Lanes& x);  //!< x.n given: satellites first ..; sets sat, g*, flag (bus)
void geometry(const EpochInputs& e, Lanes& x);  //!< range_m, rate_mps
//! flag = earth verdict | moon verdict << 2 (shapes::ShellVerdict values; the Moon's is Clear
//! when the Earth blocks).
void shells(const EpochInputs& e, const Shells& s, Lanes& x);
void angles(const EpochInputs& e, Lanes& x);  //!< tx_off_rad, tx_az_rad, rx_off_rad

//! Lanes of x whose flag satisfies keep, moved to the front of y (y.n set).
template <class Keep>
void compact(const Lanes& x, Lanes& y, Keep keep) {
  std::size_t m = 0;
  for (std::size_t j = 0; j < x.n; ++j) {
    if (!keep(x.flag[j])) continue;
    y.sat[m] = x.sat[j];
    y.gx[m] = x.gx[j], y.gy[m] = x.gy[j], y.gz[m] = x.gz[j];
    y.gvx[m] = x.gvx[j], y.gvy[m] = x.gvy[j], y.gvz[m] = x.gvz[j];
    y.range_m[m] = x.range_m[j], y.rate_mps[m] = x.rate_mps[j];
    y.flag[m] = x.flag[j];
    ++m;
  }
  y.n = m;
}

}  // namespace lnss::visibility::lanes
