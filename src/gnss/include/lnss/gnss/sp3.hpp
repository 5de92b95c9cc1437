// lnss/gnss/sp3.hpp — SP3-c / SP3-d precise orbits and their Lagrange-interpolated table.
//
// Concept: an SP3 file tabulates Earth-fixed satellite positions (km, optional velocities in
// dm/s) and clocks (µs) on a regular grid (5 or 15 min). parseSp3 reads every system of a
// multi-GNSS file; Sp3Table turns one file into a GpsOrbitProvider that interpolates positions
// with a sliding-window Lagrange polynomial and takes the velocity from the derivative of that
// same polynomial (so velocity and position are consistent).
//
// Conventions: positions in the file's ITRF realisation (header coordinate system, e.g. IGS20),
// metres; velocities m/s; clocks seconds (NaN when the file says 999999.999999). Epoch lines are
// read in the header's time system (%c): GPS (also GAL, QZS, whose offsets from GPST are below
// the file's resolution), TAI, UTC, BDT (= GPST - 14 s) and GLO (= UTC + 3 h). A position of
// 0.000000 0.000000 0.000000 means "missing": that node is dropped.
// Satellites are named "G01", "E05", "R24"...; an SP3-a/b style blank system letter means 'G'.
//
//   Sp3File sp3 = readSp3("IAC0MGXFIN_20231150000_01D_05M_ORB.SP3");
//   Sp3Table gps(sp3);                          // GPS ('G') by default, 10 nodes (degree 9)
//   PosVel s = gps.stateEcef(12, t);            // ITRF [m], [m/s]; CoverageError outside span
//   PosVel e = gps.stateEcef("E05", t);         // any system of the file
//   auto [first, last] = gps.span("G12");
#pragma once

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "lnss/gnss/orbit_provider.hpp"

namespace lnss::gnss {

//! One tabulated node of one satellite.
struct Sp3Record {
  Epoch epoch;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  //!< [m], ECEF
  bool has_velocity = false;                            //!< a V record followed
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  //!< [m/s], ECEF (if has_velocity)
  double clock_s = 0.0;                                 //!< [s] clock offset; NaN if missing
};

struct Sp3File {
  char version = 'c';                 //!< 'c' or 'd'
  char data_flag = 'P';               //!< 'P' positions, 'V' positions and velocities
  std::string coordinate_system;      //!< e.g. "IGS14"
  std::string agency;                 //!< e.g. "IAC"
  std::string time_system;            //!< %c time system, e.g. "GPS"
  Epoch start;                        //!< first epoch (header line 1)
  Duration interval;                  //!< epoch interval (header line 2)
  int declared_epochs = 0;            //!< number of epochs (header line 1)
  std::vector<std::string> header_satellites;  //!< the '+' lines
  std::vector<Epoch> epochs;          //!< every '*' line, increasing
  std::map<std::string, std::vector<Sp3Record>> satellites;  //!< by "G01" etc., epoch order
};

/*! Parses an SP3-c or SP3-d file held in `text` (`source` names it in messages). Accepts CRLF,
 *  any number of '+', '++', '%c', '%f', '%i' and comment ('/' '*') header lines, optional V records and EP/EV
 *  correlation records (ignored). Throws InputError(source, line, field, expected) for a bad
 *  header, a malformed record, an epoch count that does not match the header, or a missing
 *  "EOF" line (a truncated file). */
Sp3File parseSp3(std::string_view text, const std::string& source);
//! parseSp3 on the file at `path` (gzip-compressed files are inflated).
Sp3File readSp3(const std::string& path);

/*! Lagrange interpolation of `values` (3-vectors) tabulated at `nodes_s` (distinct, any order,
 *  seconds from any origin) at `t_s`: returns the polynomial's value and its time derivative.
 *  Given: 1 <= n <= 33 nodes (UsageError beyond); returned position in the unit of `values`,
 *  velocity per second. The basis is interp::lagrangeBasis (lnss/core/interpolation.hpp). */
PosVel lagrangeInterpolate(std::span<const double> nodes_s,
                           std::span<const Eigen::Vector3d> values, double t_s);

struct Sp3TableOptions {
  char system = 'G';            //!< the system stateEcef(int prn, ...) and prns() refer to
  int window_points = 10;       //!< nodes per interpolation window (10 -> degree 9), 2..20
  //! Largest spacing between neighbouring nodes accepted inside a window, in file intervals:
  //! beyond it (missing positions) the query is a CoverageError rather than a wild polynomial.
  double max_gap_intervals = 3.0;
};

class Sp3Table final : public GpsOrbitProvider {
 public:
  explicit Sp3Table(const Sp3File& file, Sp3TableOptions options = {});

  //! ECEF state of `options.system` PRN `prn` (GPS by default).
  PosVel stateEcef(int prn, const Epoch& t) const override;
  //! ECEF state of satellite `sat` ("G01", "E05", ...). CoverageError outside its first..last
  //! node, for an unknown satellite, or across a data gap.
  PosVel stateEcef(std::string_view sat, const Epoch& t) const;
  //! PRNs of `options.system`, ascending.
  std::vector<int> prns() const override;
  //! Every satellite name in the table.
  std::vector<std::string> satellites() const;
  //! First and last node of `sat`; CoverageError if unknown.
  std::pair<Epoch, Epoch> span(std::string_view sat) const;

 private:
  struct Series {
    std::vector<double> t_s;              //!< [s] since origin_
    std::vector<Eigen::Vector3d> r_m;     //!< [m]
  };
  const Series& series(std::string_view sat) const;

  Epoch origin_;
  double interval_s_ = 0.0;  //!< [s]
  Sp3TableOptions options_;
  std::map<std::string, Series, std::less<>> series_;
};

}  // namespace lnss::gnss
