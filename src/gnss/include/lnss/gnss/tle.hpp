// lnss/gnss/tle.hpp — NORAD two-line element sets (TLE), read strictly.
//
// Concept: a TLE is a set of *mean* Brouwer/Kozai elements fitted by NORAD for the SGP4/SDP4
// theory (lnss/gnss/sgp4.hpp); it means nothing to any other propagator. A set is two
// 69-column lines, optionally preceded by a name line ("0 NAME" as on Space-Track, or a bare
// name as on CelesTrak). This reader checks the column layout of the Space-Track/CelesTrak
// format, the line numbers, the matching catalog numbers, the modulo-10 checksum (column 69:
// digits count their value, '-' counts 1) and the range of every element, and throws
// lnss::InputError(file, line, field, expected, detail) on the first violation.
//
// Conventions: angles in radians, mean motion in revolutions per day (as in the file: the
// mean motion is the Kozai one, SGP4 "un-Kozais" it), B* in 1/earth-radii. The epoch is UTC
// as NORAD defines it (2-digit year 57..99 -> 19xx, 00..56 -> 20xx, fractional day of year
// 1.0 = Jan 1 00:00 UTC) and is kept both as an lnss::Epoch and as the raw year/day pair,
// which is what SGP4's deep-space terms use. (UTC starts in 1960: epochs of 1957-1959 are
// read as TAI, within 2 s of the UT of the time.)
//
//   std::vector<TleElements> sets = readTleFile("TLE_20201201txt.txt");
//   const TleElements& g01 = sets.at(0);
//   Sgp4Propagator prop(g01);
//   PosVel pv_teme = prop.propagateTeme(g01.epoch + Duration::hours(2.0));
//   double i_deg = g01.inclination_rad / units::kDegree;
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "lnss/time/epoch.hpp"

namespace lnss::gnss {

struct TleElements {
  std::string name;              //!< satellite name (name line without "0 "), may be empty
  int catalog_number = 0;        //!< NORAD catalog number (Alpha-5 "A0000".."Z9999" -> 100000..)
  char classification = 'U';     //!< 'U', 'C' or 'S'
  std::string intl_designator;   //!< COSPAR id as in columns 10-17, e.g. "58002B", trimmed
  int epoch_year = 0;            //!< four-digit year of the epoch (from the 2-digit field)
  double epoch_day_of_year = 0;  //!< [d] fractional day of year, 1.0 = Jan 1 00:00 UTC
  Epoch epoch;                   //!< the same instant as an Epoch (UTC day count)
  double ndot_over_2_rev_per_day2 = 0;   //!< [rev/d^2] first derivative of mean motion / 2
  double nddot_over_6_rev_per_day3 = 0;  //!< [rev/d^3] second derivative of mean motion / 6
  double bstar_per_earth_radii = 0;      //!< [1/earth radii] B* drag term
  int ephemeris_type = 0;        //!< column 63 (0 for SGP4 sets)
  int element_set_number = 0;    //!< columns 65-68
  double inclination_rad = 0;    //!< [rad] in [0, pi]
  double raan_rad = 0;           //!< [rad] right ascension of the ascending node, [0, 2pi)
  double eccentricity = 0;       //!< [-] in [0, 1)
  double arg_perigee_rad = 0;    //!< [rad] argument of perigee, [0, 2pi)
  double mean_anomaly_rad = 0;   //!< [rad] mean anomaly, [0, 2pi)
  double mean_motion_rev_per_day = 0;  //!< [rev/d] Kozai mean motion, > 0
  int revolution_number = 0;     //!< revolution number at epoch (columns 64-68)
  std::string line1;             //!< the raw first line (69 columns, trailing blanks cut)
  std::string line2;             //!< the raw second line
};

/*! Parses one set from its two lines (and an optional name line, "0 NAME" or a bare name).
 *  `file` and `first_line` (the 1-based line number of `line1` in that file) only label the
 *  InputError thrown on the first violation. */
TleElements parseTle(std::string_view line1, std::string_view line2, std::string_view name = {},
                     const std::string& file = "<tle>", std::size_t first_line = 1);

/*! Parses a whole text of TLE sets: 2-line and 3-line sets may be mixed; blank lines between
 *  sets are skipped; CR-LF line ends are accepted. Throws InputError on the first bad set. */
std::vector<TleElements> parseTleText(std::string_view text, const std::string& file = "<tle>");

//! Reads and parses a TLE file; a missing or unreadable file is an InputError (line 0).
std::vector<TleElements> readTleFile(const std::filesystem::path& path);

//! The modulo-10 checksum of the first 68 columns (digits count their value, '-' counts 1).
int tleChecksum(std::string_view line);

}  // namespace lnss::gnss
