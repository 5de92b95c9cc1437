// lnss/orbit/oem.hpp — CCSDS Orbit Ephemeris Messages (OEM 1.0, 2.0 and 3.0; KVN and XML),
// read and written.
//
// Concept: an OEM (CCSDS 502.0-B-2 "Orbit Data Messages", Blue Book issue 2, Nov. 2009,
// section 5) is a header plus one or more segments; each segment is a metadata block
// (META_START .. META_STOP), ephemeris data lines "epoch X Y Z X_DOT Y_DOT Z_DOT
// [X_DDOT Y_DDOT Z_DDOT]" and optional covariance blocks (COVARIANCE_START .. STOP). An
// OemSegment keeps what the file says (SI inside: the km, km/s, km/s^2, km^2... of the file are
// converted at this edge only, lnss::units) and turns into an lnss Trajectory with
// trajectory() when its CENTER_NAME/REF_FRAME pair maps onto an lnss FrameId.
//
// Supported values (the rest of CCSDS 502.0-B-2 Annex A is an InputError naming the field):
//   TIME_SYSTEM  UTC, TAI, TT, TDB, GPS (-> TimeScale::GPST), TCG and TCB (coordinate times,
//                converted at this edge: CoordinateTime). UT1 is refused: it needs the Earth's
//                UT1 - UTC, which an OEM does not carry. Epochs are "YYYY-MM-DDThh:mm:ss[.d..]"
//                or day-of-year "YYYY-DDDThh:mm:ss[.d..]", optional trailing "Z" (502.0-B-2
//                §7.5.10), always read in the segment's TIME_SYSTEM. CREATION_DATE is UTC.
//   CENTER_NAME  EARTH, MOON, SOLAR SYSTEM BARYCENTER, EARTH-MOON BARYCENTER (alias EARTH
//                BARYCENTER). The last is read and written but has no lnss frame: trajectory()
//                throws InputError for it (lnss cannot convert barycentric-EMB states).
//   REF_FRAME    ICRF, GCRF, EME2000, MOD, TOD, ITRF-93, ITRF-97, ITRF2000, ITRFyyyy, TEME, and the lnss
//                extensions MOON_PA, MOON_ME (not in Annex A of 502.0-B-2 nor in the SANA
//                registry used by 502.0-B-2; named after the NAIF frames MOON_PA/MOON_ME, i.e.
//                the DE440 principal-axis and mean-Earth lunar frames of frames.hpp).
//                "MCI" is *Mars* centred inertial in Annex A, so it is rejected, not mapped to
//                lnss's Moon-centred inertial frame.
// Centre/frame -> FrameId: EARTH+{ICRF,GCRF,EME2000,MOD,TOD} -> GCRF; EARTH+ITRF* -> ITRF;
//   EARTH+TEME -> TEME; MOON+{ICRF,GCRF,EME2000,MOD,TOD} -> MoonInertial; MOON+MOON_PA -> MoonPA;
//   MOON+MOON_ME -> MoonME; SOLAR SYSTEM BARYCENTER+{ICRF,EME2000} -> ICRF; others none.
// EME2000, MOD, TOD: the classical mean equator and equinox of J2000, the mean and the true
//   equator and equinox of date (IAU 2006/2000A, ERFA). trajectory() rotates them to ICRS axes
//   (GCRF about the Earth, MoonInertial about the Moon, ICRF about the SSB): EME2000 by the
//   23 mas frame bias (|bias| = 1.1e-7 rad: 0.2 m at the LLO radius, 0.8 m for LEO, 43 m at
//   lunar distance), MOD/TOD by the bias-precession(-nutation) of each epoch. The segment keeps
//   the file's values and REF_FRAME text, so a file is written back as it was read.
//
// Strictness (every problem is an InputError(file, line, field, expected)): CCSDS_OEM_VERS
//   first (1.0, 2.0 or 3.0); mandatory keywords present exactly once (header: CCSDS_OEM_VERS,
//   CREATION_DATE, ORIGINATOR, 502.0-B-2 Table 5-2, and in 3.0 the optional CLASSIFICATION and
//   MESSAGE_ID of 502.0-B-3; metadata: OBJECT_NAME, OBJECT_ID, CENTER_NAME, REF_FRAME,
//   TIME_SYSTEM, START_TIME, STOP_TIME, Table 5-3, plus USEABLE_*, INTERPOLATION*, and
//   USER_DEFINED_<name> parameters kept in order); no unknown or misplaced keyword; META_START /
//   COVARIANCE_START closed; COMMENT lines only at the start of the header, metadata, data and
//   covariance sections (§7.8); data lines with 7 or 10 columns, each line with or without its
//   accelerations (the 502.0-B-3 example mixes them; trajectory() uses them only when every
//   line has them), finite numbers; data epochs strictly increasing and inside [START_TIME,
//   STOP_TIME], USEABLE_* inside them too; at least one data line. CENTER_NAME = LUNA (GMAT's
//   name for the Moon) is read as MOON.
// XML (CCSDS 505.0-B NDM/XML, oem_xml.cpp): the <oem> element tree, read with libxml2 (no
//   network, no DTD) and translated element by element into the KVN statements it stands for,
//   which the one KVN grammar above checks; errors name the XML line. Units attributes are
//   optional and must be the standard's. Written from the KVN text, so both forms round-trip
//   bit for bit and convert into each other. The ndmxml XSD is not available offline: the
//   element structure is checked by the translation instead.
//
// Units at the edge: the file's km (km/s, km/s^2, km^2...) become SI by shifting the decimal
//   exponent of the text (x 10^3, x 10^6 = units::kKilometre, its square) before the one
//   decimal->double rounding, so a value is the correctly rounded SI double of the decimal text.
// Writing: numbers are the shortest decimal that reads back to the same SI double (std::to_chars,
//   <= 17 significant digits) with the exponent lowered by 3 (or 6), e.g. "-5.809073402E+03", so
//   Trajectory -> OEM -> Trajectory is bit-identical in positions, velocities, accelerations and
//   covariances (a plain "x 1000" could not do it: ~2 % of doubles are not k*1000 for any k).
//   Epochs are written with `epoch_decimals` (default 9) decimals of seconds in the segment's
//   TIME_SYSTEM: the epoch round trip is within 0.5 ns (rounding to 9 decimals) plus the scale
//   conversion noise (< 1e-12 s for TDB); epochs on whole nanoseconds of UTC/TAI/TT/GPS come back
//   to 1e-14 s (the parse of the fraction), and read -> write -> read reproduces epochs exactly.
//   writeOem goes through a temporary file renamed over `path` (atomic on POSIX), and refuses to
//   write a message its own reader would reject.
//
//   OemFile f = readOem("elfo.oem");
//   Trajectory traj = f.segments.front().trajectory();      // FrameId::MoonInertial, say
//   PosVel rv = traj.state(Epoch::parse("2025-11-09T06:00:00", TimeScale::UTC));
//   OemFile out = makeOem({oemSegmentFrom(traj, {"LNSS-1", "2025-001A"}, TimeScale::UTC)}, "LNSS",
//                         Epoch::parse("2025-11-01T00:00:00", TimeScale::UTC));
//   writeOem("lnss1.oem", out);
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lnss/frames/frames.hpp"
#include "lnss/orbit/trajectory.hpp"
#include "lnss/time/epoch.hpp"

namespace lnss::orbit {

//! The header (502.0-B-2 §5.2.2, Table 5-2).
struct OemHeader {
  std::string version = "2.0";        //!< CCSDS_OEM_VERS: "1.0", "2.0" or "3.0"
  std::vector<std::string> comments;  //!< COMMENT lines (text after "COMMENT ")
  std::optional<std::string> classification;  //!< CLASSIFICATION (3.0 only, 502.0-B-3)
  Epoch creation_date;                //!< CREATION_DATE (written in UTC)
  std::string originator;             //!< ORIGINATOR
  std::optional<std::string> message_id;      //!< MESSAGE_ID (3.0 only, 502.0-B-3)
};

//! TIME_SYSTEM values that are coordinate times (no lnss TimeScale): TCG (IAU 2000 B1.9), TCB
//! (IAU 2006 B3). Their epoch text is read as a TT (TCG) or TDB (TCB) reading of the coordinate
//! time and converted at this edge.
enum class CoordinateTime { None, TCG, TCB };

//! The metadata block (502.0-B-2 §5.2.3, Table 5-3). Text values are kept as written (trimmed).
struct OemMetadata {
  std::vector<std::string> comments;
  std::string object_name;                     //!< OBJECT_NAME
  std::string object_id;                       //!< OBJECT_ID
  std::string center_name;                     //!< CENTER_NAME, one of the supported values
  std::string ref_frame;                       //!< REF_FRAME, one of the supported values
  std::optional<Epoch> ref_frame_epoch;        //!< REF_FRAME_EPOCH (kept, unused by lnss frames)
  TimeScale time_system = TimeScale::UTC;      //!< TIME_SYSTEM (TT for TCG, TDB for TCB)
  CoordinateTime coordinate_time = CoordinateTime::None;  //!< TIME_SYSTEM TCG or TCB
  Epoch start_time;                            //!< START_TIME
  std::optional<Epoch> useable_start_time;     //!< USEABLE_START_TIME
  std::optional<Epoch> useable_stop_time;      //!< USEABLE_STOP_TIME
  Epoch stop_time;                             //!< STOP_TIME
  std::optional<std::string> interpolation;    //!< INTERPOLATION (HERMITE, LAGRANGE, LINEAR)
  std::optional<int> interpolation_degree;     //!< INTERPOLATION_DEGREE
  //! USER_DEFINED_<name> = value, in the order read (kept and written back).
  std::vector<std::pair<std::string, std::string>> user_defined;
};

//! One ephemeris data line (§5.2.4), SI.
struct OemDataLine {
  Epoch epoch;
  PosVel pv;                                         //!< [m], [m/s]
  std::optional<Eigen::Vector3d> acceleration_mps2;  //!< [m/s^2]
};

//! One covariance matrix (§5.2.5, Table 5-4): 6x6 position/velocity covariance, SI
//! ([m^2], [m^2/s], [m^2/s^2]), symmetric (the file holds the lower triangle in km units).
struct OemCovariance {
  std::vector<std::string> comments;
  Epoch epoch;                                 //!< EPOCH
  std::optional<std::string> cov_ref_frame;    //!< COV_REF_FRAME (absent: the segment's REF_FRAME)
  Eigen::Matrix<double, 6, 6> covariance_si = Eigen::Matrix<double, 6, 6>::Zero();
};

struct OemSegment {
  OemMetadata metadata;
  std::vector<std::string> data_comments;  //!< COMMENT lines at the start of the data section
  std::vector<OemDataLine> lines;
  std::vector<OemCovariance> covariances;
  std::string source;               //!< file the segment came from ("" if built in memory)
  std::size_t meta_start_line = 0;  //!< line of its META_START (0 if built in memory)

  //! The lnss frame of CENTER_NAME + REF_FRAME (see the table above), or nullopt.
  std::optional<FrameId> lnssFrame() const;
  /*! The data as a Trajectory in lnssFrame(), interpolated as INTERPOLATION says (HERMITE ->
   *  Hermite, LAGRANGE -> Lagrange of INTERPOLATION_DEGREE, LINEAR -> Lagrange degree 1,
   *  absent -> Hermite) unless `override_settings` is given. Throws InputError (source,
   *  meta_start_line, "CENTER_NAME"/"REF_FRAME") when no lnss frame matches, and the
   *  Trajectory's InputError when there are too few lines. */
  Trajectory trajectory(std::optional<InterpolationSettings> override_settings = std::nullopt) const;
  /*! Covariance `index` in the axes of `trajectory` (this segment's trajectory(): ICRS axes for
   *  EME2000/MOD/TOD segments; built once by the caller for all its covariances):
   *  COV_REF_FRAME absent or an inertial frame of the list above is rotated like the states;
   *  RTN (alias RSW: radial, transverse, normal) and TNW (along the velocity, the orbit
   *  normal, W x T; 502.0-B-3 Annex A) are rotated by the local axes of the state interpolated at
   *  the covariance's epoch, C = M C_local M^T with M = diag(A, A) (the frame's rotation rate
   *  left out of the velocity block). InputError (source, line of META_START, "COV_REF_FRAME")
   *  for any other frame. */
  Eigen::Matrix<double, 6, 6> covarianceInTrajectoryAxes(std::size_t index, const Trajectory& trajectory) const;
};

struct OemFile {
  OemHeader header;
  std::vector<OemSegment> segments;
};

struct OemObject {
  std::string name;  //!< OBJECT_NAME
  std::string id;    //!< OBJECT_ID (e.g. the international designator "2025-001A")
};

//! Reads an OEM file, KVN or XML (by its first character); throws InputError (file, line,
//! field, expected) on any violation, in the XML form naming the element's line.
OemFile readOem(const std::string& path);
//! Parses OEM text (KVN, or XML if it starts with '<'); `source` names it in errors.
OemFile parseOem(std::string_view text, const std::string& source);

enum class OemFormat { Kvn, Xml };
struct OemWriteOptions {
  int epoch_decimals = 9;            //!< decimals of seconds in every epoch, 0..12
  OemFormat format = OemFormat::Kvn; //!< KVN text or the XML form (CCSDS 505.0-B)
};
//! The KVN (or XML) text of `file` (checked by parsing it back: throws InputError if the reader
//! would reject it, e.g. epochs closer than the written resolution).
std::string formatOem(const OemFile& file, const OemWriteOptions& options = {});
//! Writes formatOem(file) to `path` atomically (temporary "<path>.tmp-<pid>" then rename).
//! Throws InputError(path, 0, "file", ...) if the file cannot be written.
void writeOem(const std::string& path, const OemFile& file, const OemWriteOptions& options = {});

/*! A segment holding the nodes of `traj`: CENTER_NAME/REF_FRAME from its frame (GCRF ->
 *  EARTH/GCRF, MoonInertial -> MOON/ICRF, ICRF -> SOLAR SYSTEM BARYCENTER/ICRF, ITRF ->
 *  EARTH/ITRF2000, TEME -> EARTH/TEME, MoonPA/MoonME -> MOON/MOON_PA, MOON_ME;
 *  EarthMoonRotating is an InputError), START/STOP = its span, INTERPOLATION from its settings
 *  (HERMITE degree 3 or 5, LAGRANGE degree d), epochs to be written in `time_system`. */
OemSegment oemSegmentFrom(const Trajectory& traj, const OemObject& object, TimeScale time_system);
//! A file with CREATION_DATE = `creation_date` and the given segments.
OemFile makeOem(std::vector<OemSegment> segments, std::string originator, const Epoch& creation_date,
                std::vector<std::string> comments = {});

}  // namespace lnss::orbit
