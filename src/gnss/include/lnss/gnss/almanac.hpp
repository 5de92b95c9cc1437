// lnss/gnss/almanac.hpp — GPS almanacs: YUMA and SEM readers and the IS-GPS-200 almanac orbit.
//
// Concept: an almanac gives, per SV, reduced Keplerian elements at the time of applicability
// (toa, week). IS-GPS-200 §20.3.3.5.2.1 evaluates them with the ephemeris user algorithm of
// Table 20-IV, with Δn, IDOT and the six harmonic terms zero and toe replaced by toa; that is
// exactly evaluateGpsOrbit (broadcast.hpp) on the elements almanacOrbitElements() builds.
// The almanac clock is af0 + af1 tk (§20.3.3.5.2.3).
//
// Conventions: angles in radians (SEM semicircles are converted on reading; SEM's δi is relative
// to i0 = 0.30 semicircles, YUMA gives the absolute inclination). The 10-bit week in both formats
// is resolved to a full GPS week: the one nearest to `week_reference` (a caller-given Epoch, e.g.
// the scenario start). Outputs are WGS84 ECEF (≈ ITRF) positions [m] and velocities [m/s].
//
//   AlmanacReadOptions opt{.week_reference = Epoch::parse("2024-08-04", TimeScale::GPST)};
//   std::vector<AlmanacRecord> alm = readYuma("almanac.yuma.week0278.061440.txt", opt);
//   AlmanacConstellation gps(alm, {.healthy_only = true});
//   PosVel s = gps.stateEcef(5, t);                 // PRN 5, ECEF [m], [m/s]
//   double clk_s = almanacClockOffset_s(alm[0], t); // af0 + af1 tk [s]
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lnss/gnss/broadcast.hpp"
#include "lnss/gnss/orbit_provider.hpp"

namespace lnss::gnss {

enum class AlmanacFormat { Yuma, Sem };

//! One SV of an almanac, in SI units.
struct AlmanacRecord {
  int prn = 0;                    //!< PRN (YUMA "ID", SEM PRN line)
  int svn = 0;                    //!< SV number (SEM only; 0 if unknown)
  int ura_index = 0;              //!< average URA index (SEM only)
  int health = 0;                 //!< health code, 0 = usable
  int config_code = 0;            //!< satellite configuration code (SEM only; 9 IIR, ..., 12 GPS III)
  double eccentricity = 0.0;      //!< [-]
  double inclination_rad = 0.0;   //!< [rad] absolute inclination (SEM: (0.30 + δi) semicircles)
  double raan_rate_radps = 0.0;   //!< [rad/s] Ω̇
  double sqrt_a_sqrtm = 0.0;      //!< [m^½]
  double raan0_rad = 0.0;         //!< [rad] Ω0, longitude of the ascending node at the weekly epoch
  double arg_perigee_rad = 0.0;   //!< [rad] ω
  double mean_anomaly_rad = 0.0;  //!< [rad] M0 at toa
  double af0_s = 0.0;             //!< [s] clock bias
  double af1_sps = 0.0;           //!< [s/s] clock drift
  double toa_s = 0.0;             //!< [s] time of applicability, seconds of week
  int week_mod1024 = 0;           //!< week as written in the file (10 bits)
  int week = 0;                   //!< full GPS week of toa (resolved with week_reference)
  std::size_t source_line = 0;    //!< first line of the record in its file

  Epoch toa() const { return Epoch::fromGpsWeekSeconds(week, toa_s); }
  bool healthy() const { return health == 0; }
};

struct AlmanacReadOptions {
  //! The full week chosen for a 10-bit week is the one nearest to this instant's GPS week.
  Epoch week_reference;
  //! Drop records whose health code is not 0.
  bool healthy_only = false;
};

/*! Full GPS week for a week number modulo 1024: week_mod1024 + 1024 k with the k that puts it
 *  nearest to `reference`'s GPS week (ties go to the later week). A week >= 1024 is returned
 *  unchanged (already full). */
int resolveGpsWeek(int week_mod1024, const Epoch& reference);

/*! Parses a YUMA almanac held in `text`; `source` names it in error messages. Blocks start with a
 *  line of '*' holding "PRN-xx" (also "almanac A1 PRN-01" slot headers), followed by "Name: value"
 *  lines; CRLF, a trailing Ctrl-Z and a missing final newline are accepted. Throws InputError
 *  (source, line, field, expected) on any malformed or missing field. */
std::vector<AlmanacRecord> parseYuma(std::string_view text, const std::string& source,
                                     const AlmanacReadOptions& options);
//! parseYuma on the contents of the file at `path`.
std::vector<AlmanacRecord> readYuma(const std::string& path, const AlmanacReadOptions& options);

/*! Parses a SEM almanac (line 1: record count and title; line 2: week and toa; then per SV:
 *  PRN, SVN, URA, e δi Ω̇, √A Ω0 ω, M0 af0 af1, health, configuration). Angles in semicircles
 *  are converted to radians. Throws InputError as parseYuma does. */
std::vector<AlmanacRecord> parseSem(std::string_view text, const std::string& source,
                                    const AlmanacReadOptions& options);
//! parseSem on the contents of the file at `path`.
std::vector<AlmanacRecord> readSem(const std::string& path, const AlmanacReadOptions& options);

//! Reads either format, by the given format.
std::vector<AlmanacRecord> readAlmanac(const std::string& path, AlmanacFormat format,
                                       const AlmanacReadOptions& options);

//! The Table 20-IV inputs of an almanac record (§20.3.3.5.2.1: harmonic terms, Δn, IDOT zero).
GpsOrbitElements almanacOrbitElements(const AlmanacRecord& record);

//! ECEF state of one almanac record at `t` (GPST), via evaluateGpsOrbit.
PosVel almanacStateEcef(const AlmanacRecord& record, const Epoch& t);

//! Almanac SV clock offset af0 + af1 tk [s] (IS-GPS-200 §20.3.3.5.2.3), tk = t - toa.
double almanacClockOffset_s(const AlmanacRecord& record, const Epoch& t);

struct AlmanacConstellationOptions {
  bool healthy_only = false;  //!< ignore records whose health code is not 0
};

//! A set of almanac records as a GpsOrbitProvider (one record per PRN; a later duplicate wins).
class AlmanacConstellation final : public GpsOrbitProvider {
 public:
  explicit AlmanacConstellation(std::vector<AlmanacRecord> records,
                                AlmanacConstellationOptions options = {});

  PosVel stateEcef(int prn, const Epoch& t) const override;
  std::vector<int> prns() const override;
  //! The record of `prn`; throws CoverageError if absent.
  const AlmanacRecord& record(int prn) const;
  const std::vector<AlmanacRecord>& records() const { return records_; }

 private:
  std::vector<AlmanacRecord> records_;  //!< sorted by PRN, unique
};

}  // namespace lnss::gnss
