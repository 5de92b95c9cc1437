// CCSDS 502.0-B-2 OEM (KVN): the example file, round trips, frames/centres, and every class of
// malformed input -> InputError naming the line and the field.
//
// Oracles: the file text itself (a value read back must equal the double nearest to the decimal
// text in SI, e.g. "-5809.073402" km -> -5809073.402 m), round-trip identity (bit-identical doubles; epochs exact or < 1 ns, see
// oem.hpp), and the standard's rules for the malformed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <utility>
#include <vector>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/oem.hpp"

namespace lnss::orbit {
namespace {

const std::string kExample = std::string(LNSS_TEST_DATA_DIR) + "/oem/example_moon_elfo.oem";

// A minimal valid OEM; the malformed cases edit one line of it (line numbers below are 1-based).
const char* kBase =
    "CCSDS_OEM_VERS = 2.0\n"                                                  // 1
    "COMMENT minimal OEM for the malformed-input tests\n"                     // 2
    "CREATION_DATE = 2025-11-01T00:00:00\n"                                   // 3
    "ORIGINATOR = LNSS\n"                                                     // 4
    "\n"                                                                      // 5
    "META_START\n"                                                            // 6
    "OBJECT_NAME = LNSS-1\n"                                                  // 7
    "OBJECT_ID = 2025-999A\n"                                                 // 8
    "CENTER_NAME = MOON\n"                                                    // 9
    "REF_FRAME = ICRF\n"                                                      // 10
    "TIME_SYSTEM = UTC\n"                                                     // 11
    "START_TIME = 2025-11-09T00:00:00\n"                                      // 12
    "STOP_TIME = 2025-11-09T00:02:00\n"                                       // 13
    "META_STOP\n"                                                             // 14
    "\n"                                                                      // 15
    "2025-11-09T00:00:00 1000.0 2000.0 3000.0 1.0 0.5 -0.25\n"                // 16
    "2025-11-09T00:01:00 1060.0 2030.0 2985.0 1.0 0.5 -0.25\n"                // 17
    "2025-11-09T00:02:00 1120.0 2060.0 2970.0 1.0 0.5 -0.25\n"                // 18
    "\n"                                                                      // 19
    "COVARIANCE_START\n"                                                      // 20
    "EPOCH = 2025-11-09T00:00:00\n"                                           // 21
    "COV_REF_FRAME = RTN\n"                                                   // 22
    "1.0e-3\n"                                                                // 23
    "1.0e-5 1.0e-3\n"                                                         // 24
    "0 0 1.0e-3\n"                                                            // 25
    "0 0 0 1.0e-9\n"                                                          // 26
    "0 0 0 0 1.0e-9\n"                                                        // 27
    "0 0 0 0 0 1.0e-9\n"                                                      // 28
    "COVARIANCE_STOP\n";                                                      // 29

std::vector<std::string> baseLines() {
  std::vector<std::string> out;
  std::stringstream ss(kBase);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}
std::string join(const std::vector<std::string>& ls) {
  std::string s;
  for (const auto& l : ls) s += l + "\n";
  return s;
}
std::string withLine(std::size_t n, const std::string& text) {
  auto ls = baseLines();
  ls.at(n - 1) = text;
  return join(ls);
}
std::string withoutLine(std::size_t n) {
  auto ls = baseLines();
  ls.erase(ls.begin() + static_cast<std::ptrdiff_t>(n - 1));
  return join(ls);
}
std::string insertBefore(std::size_t n, const std::string& text) {
  auto ls = baseLines();
  ls.insert(ls.begin() + static_cast<std::ptrdiff_t>(n - 1), text);
  return join(ls);
}

Epoch utc(const char* s) { return Epoch::parse(s, TimeScale::UTC); }

TEST(OemRead, BaseIsValid) {
  const OemFile f = parseOem(kBase, "base.oem");
  ASSERT_EQ(f.segments.size(), 1u);
  EXPECT_EQ(f.segments[0].lines.size(), 3u);
  ASSERT_EQ(f.segments[0].covariances.size(), 1u);
  // km^2 -> m^2: 1.0e-3 km^2 = 1e3 m^2 (decimal exponent shifted, then rounded once).
  const auto& c = f.segments[0].covariances[0].covariance_si;
  EXPECT_EQ(c(0, 0), 1.0e3);
  EXPECT_EQ(c(1, 0), c(0, 1));
  EXPECT_EQ(c(1, 0), 10.0);
  EXPECT_EQ(f.segments[0].covariances[0].cov_ref_frame, "RTN");
}

TEST(OemRead, ExampleModelledOnCcsdsAnnex) {
  const OemFile f = readOem(kExample);
  EXPECT_EQ(f.header.version, "2.0");
  EXPECT_EQ(f.header.originator, "LNSS TEST SUITE");
  EXPECT_EQ(f.header.creation_date, utc("2025-11-01T12:00:00"));
  EXPECT_EQ(f.header.comments.size(), 4u);
  ASSERT_EQ(f.segments.size(), 2u);

  const OemSegment& s1 = f.segments[0];
  EXPECT_EQ(s1.meta_start_line, 9u);
  EXPECT_EQ(s1.metadata.object_name, "LNSS-ELFO-1");
  EXPECT_EQ(s1.metadata.center_name, "MOON");
  EXPECT_EQ(s1.metadata.time_system, TimeScale::UTC);
  EXPECT_EQ(s1.metadata.useable_stop_time, utc("2025-11-10T00:00:00"));
  EXPECT_EQ(s1.metadata.interpolation_degree, 3);
  EXPECT_EQ(s1.data_comments.size(), 1u);
  ASSERT_EQ(s1.lines.size(), 5u);
  EXPECT_EQ(s1.lines[1].epoch, utc("2025-11-09T06:00:00"));
  EXPECT_EQ(s1.lines[1].pv.position_m.x(), -5809073.402);
  EXPECT_EQ(s1.lines[1].pv.velocity_mps.z(), -381.979363);
  EXPECT_FALSE(s1.lines[1].acceleration_mps2.has_value());
  EXPECT_EQ(s1.lnssFrame(), FrameId::MoonInertial);

  // Segment 2: day-of-year epochs ("2025-314" = 10 November 2025) with 'Z', accelerations.
  const OemSegment& s2 = f.segments[1];
  EXPECT_EQ(s2.metadata.start_time, utc("2025-11-10T06:00:00"));
  ASSERT_EQ(s2.lines.size(), 4u);
  EXPECT_EQ(s2.lines[3].epoch, utc("2025-11-11T00:00:00"));
  ASSERT_TRUE(s2.lines[0].acceleration_mps2.has_value());
  EXPECT_EQ(s2.lines[0].acceleration_mps2->x(), 1.153637802e-02);
  ASSERT_EQ(s2.covariances.size(), 2u);
  EXPECT_EQ(s2.covariances[1].covariance_si(5, 5), 2.0E-4);
  EXPECT_FALSE(s2.covariances[1].cov_ref_frame.has_value());

  // As trajectories: Hermite for segment 1, Lagrange degree 3 for segment 2; exact at nodes.
  const Trajectory t1 = s1.trajectory();
  EXPECT_EQ(t1.frame(), FrameId::MoonInertial);
  EXPECT_EQ(t1.interpolation().method, InterpolationMethod::Hermite);
  EXPECT_EQ(t1.state(s1.lines[2].epoch).position_m, s1.lines[2].pv.position_m);
  const Trajectory t2 = s2.trajectory();
  EXPECT_EQ(t2.interpolation().method, InterpolationMethod::Lagrange);
  EXPECT_EQ(t2.interpolation().lagrange_degree, 3);
  EXPECT_THROW((void)t2.state(utc("2025-11-10T05:59:59")), CoverageError);
}

// Two-body ELFO nodes at non-round epochs, with accelerations.
Trajectory elfoTable(const Epoch& t0, double step_s, int n) {
  const KeplerElements k{9750.5e3, 0.7, 63.5 * units::kDegree, 0.3, 90 * units::kDegree, 0.0};
  const PosVel rv0 = keplerToCartesian(k, constants::kMoonGm_m3ps2);
  std::vector<Trajectory::Node> nodes;
  for (int i = 0; i < n; ++i) {
    const PosVel pv = propagateTwoBody(rv0, constants::kMoonGm_m3ps2, i * step_s);
    nodes.push_back({t0 + Duration::seconds(i * step_s), pv,
                     Eigen::Vector3d(-constants::kMoonGm_m3ps2 * pv.position_m / std::pow(pv.position_m.norm(), 3))});
  }
  return Trajectory(FrameId::MoonInertial, std::move(nodes));
}

void expectSameData(const OemSegment& a, const OemSegment& b, double epoch_tol_s) {
  ASSERT_EQ(a.lines.size(), b.lines.size());
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    EXPECT_LE(std::abs((a.lines[i].epoch - b.lines[i].epoch).toSeconds()), epoch_tol_s) << i;
    for (int k = 0; k < 3; ++k) {  // bit-identical doubles
      EXPECT_EQ(a.lines[i].pv.position_m[k], b.lines[i].pv.position_m[k]) << i;
      EXPECT_EQ(a.lines[i].pv.velocity_mps[k], b.lines[i].pv.velocity_mps[k]) << i;
    }
    ASSERT_EQ(a.lines[i].acceleration_mps2.has_value(), b.lines[i].acceleration_mps2.has_value());
    if (a.lines[i].acceleration_mps2) EXPECT_EQ(*a.lines[i].acceleration_mps2, *b.lines[i].acceleration_mps2);
  }
}

TEST(OemRoundTrip, WriteReadGivesBitIdenticalDoubles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lnss_oem_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "elfo.oem").string();
  for (TimeScale ts : {TimeScale::UTC, TimeScale::TAI, TimeScale::TT, TimeScale::TDB, TimeScale::GPST}) {
    // Epochs on whole nanoseconds of UTC: the text is exact, and parsing it back reproduces the
    // epoch to the rounding of the double fraction (measured 2.2e-15 s) for UTC/TAI/TT/GPS
    // (fixed offsets); < 1 ns for TDB (periodic ERFA term evaluated in double).
    const Trajectory traj = elfoTable(utc("2025-11-09T00:00:00.123456789"), 60.0, 200);
    const OemFile out = makeOem({oemSegmentFrom(traj, {"LNSS-ELFO", "2025-999A"}, ts)}, "LNSS",
                                utc("2025-11-01T00:00:00"), {"round-trip test"});
    writeOem(path, out);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp-" + std::to_string(::getpid())));
    const OemFile back = readOem(path);
    ASSERT_EQ(back.segments.size(), 1u);
    const double tol_s = ts == TimeScale::TDB ? 1e-9 : 1e-14;
    expectSameData(out.segments[0], back.segments[0], tol_s);
    const Trajectory t2 = back.segments[0].trajectory();
    EXPECT_EQ(t2.frame(), FrameId::MoonInertial);
    EXPECT_TRUE(t2.hasAccelerations());
    EXPECT_EQ(back.header.creation_date, out.header.creation_date);
  }
  // Arbitrary (non-nanosecond) epochs: rounding to 9 decimals, error <= 0.5 ns (+ conversion).
  const Trajectory odd = elfoTable(utc("2025-11-09T00:00:00") + Duration::seconds(0.1234567891234), 60.0000000003, 50);
  const OemFile out = makeOem({oemSegmentFrom(odd, {"X", "Y"}, TimeScale::TDB)}, "LNSS", utc("2025-11-01T00:00:00"));
  const OemFile back = parseOem(formatOem(out), "mem");
  expectSameData(out.segments[0], back.segments[0], 0.5e-9 + 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(OemRoundTrip, ReadWriteReadIsIdentical) {
  const OemFile a = readOem(kExample);
  const std::string text = formatOem(a);
  const OemFile b = parseOem(text, "rewritten");
  ASSERT_EQ(b.segments.size(), a.segments.size());
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    expectSameData(a.segments[s], b.segments[s], 0.0);  // text epochs: exact
    const auto& ma = a.segments[s].metadata;
    const auto& mb = b.segments[s].metadata;
    EXPECT_EQ(ma.start_time, mb.start_time);
    EXPECT_EQ(ma.stop_time, mb.stop_time);
    EXPECT_EQ(ma.useable_start_time, mb.useable_start_time);
    EXPECT_EQ(ma.interpolation, mb.interpolation);
    EXPECT_EQ(ma.comments, mb.comments);
    ASSERT_EQ(a.segments[s].covariances.size(), b.segments[s].covariances.size());
    for (std::size_t c = 0; c < a.segments[s].covariances.size(); ++c) {
      EXPECT_EQ(a.segments[s].covariances[c].covariance_si, b.segments[s].covariances[c].covariance_si);
      EXPECT_EQ(a.segments[s].covariances[c].epoch, b.segments[s].covariances[c].epoch);
    }
  }
  EXPECT_EQ(a.header.comments, b.header.comments);
  EXPECT_EQ(formatOem(b), text);  // the writer is a fixed point after one pass
}

TEST(OemRead, CentresAndFrames) {
  auto frameOf = [](const std::string& centre, const std::string& frame) {
    std::string t = withLine(9, "CENTER_NAME = " + centre);
    t = t.replace(t.find("REF_FRAME = ICRF"), 16, "REF_FRAME = " + frame);
    return parseOem(t, "f.oem").segments.at(0);
  };
  EXPECT_EQ(frameOf("EARTH", "EME2000").lnssFrame(), FrameId::GCRF);  // 23 mas bias not applied
  EXPECT_EQ(frameOf("EARTH", "GCRF").lnssFrame(), FrameId::GCRF);
  EXPECT_EQ(frameOf("EARTH", "ITRF-93").lnssFrame(), FrameId::ITRF);
  EXPECT_EQ(frameOf("EARTH", "ITRF2014").lnssFrame(), FrameId::ITRF);
  EXPECT_EQ(frameOf("EARTH", "TEME").lnssFrame(), FrameId::TEME);
  EXPECT_EQ(frameOf("MOON", "MOON_PA").lnssFrame(), FrameId::MoonPA);
  EXPECT_EQ(frameOf("MOON", "MOON_ME").lnssFrame(), FrameId::MoonME);
  EXPECT_EQ(frameOf("SOLAR SYSTEM BARYCENTER", "ICRF").lnssFrame(), FrameId::ICRF);
  EXPECT_EQ(frameOf("MOON", "ITRF2000").lnssFrame(), std::nullopt);
  // EARTH-MOON BARYCENTER: read, kept, written back; no lnss frame to convert it to.
  const OemSegment emb = frameOf("EARTH-MOON BARYCENTER", "ICRF");
  EXPECT_EQ(emb.lnssFrame(), std::nullopt);
  try {
    (void)emb.trajectory();
    FAIL() << "EMB segment converted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "CENTER_NAME");
    EXPECT_EQ(e.line(), 6u);
  }
  const OemFile f{parseOem(kBase, "b").header, {emb}};
  EXPECT_EQ(parseOem(formatOem(f), "w").segments[0].metadata.center_name, "EARTH-MOON BARYCENTER");
}

TEST(OemRead, MultiSegmentFileKeepsSegmentsApart) {
  // Two segments of different objects, frames and time systems; segment 2 overlaps segment 1
  // in time (allowed: each segment's epochs are checked against its own START/STOP).
  std::string second = std::string(kBase).substr(std::string(kBase).find("META_START"));
  second.replace(second.find("LNSS-1"), 6, "LNSS-2");
  second.replace(second.find("TIME_SYSTEM = UTC"), 17, "TIME_SYSTEM = TAI");
  const OemFile f = parseOem(std::string(kBase) + "\n" + second, "multi.oem");
  ASSERT_EQ(f.segments.size(), 2u);
  EXPECT_EQ(f.segments[1].meta_start_line, 31u);
  EXPECT_EQ(f.segments[1].metadata.object_name, "LNSS-2");
  EXPECT_EQ(f.segments[1].metadata.time_system, TimeScale::TAI);
  // Same text, other scale: 37 s apart (TAI - UTC in 2025).
  EXPECT_NEAR((f.segments[0].lines[0].epoch - f.segments[1].lines[0].epoch).toSeconds(), 37.0, 1e-9);
}

struct Bad {
  const char* what;
  std::string text;
  std::size_t line;
  const char* field;
};

TEST(OemRead, MalformedInputNamesLineAndField) {
  const std::string d17 = "2025-11-09T00:01:00 1060.0 2030.0 2985.0 1.0 0.5 -0.25";
  const std::string d18 = "2025-11-09T00:02:00 1120.0 2060.0 2970.0 1.0 0.5 -0.25";
  const std::vector<Bad> cases = {
      {"missing mandatory metadata", withoutLine(8), 13, "OBJECT_ID"},
      {"missing mandatory header", withoutLine(3), 5, "CREATION_DATE"},
      {"missing ORIGINATOR", withoutLine(4), 5, "ORIGINATOR"},
      {"META_START without META_STOP", withoutLine(14), 15, "META_STOP"},
      {"unknown metadata keyword", insertBefore(9, "FOO = 1"), 9, "FOO"},
      {"duplicate keyword", insertBefore(9, "OBJECT_NAME = X"), 9, "OBJECT_NAME"},
      {"3.0 header keyword in 2.0", insertBefore(4, "MESSAGE_ID = 1"), 4, "MESSAGE_ID"},
      {"unknown header keyword", insertBefore(4, "MESSAGE_IDX = 1"), 4, "MESSAGE_IDX"},
      {"epochs out of order", [&] { auto ls = baseLines(); std::swap(ls[16], ls[17]); return join(ls); }(), 18, "EPOCH"},
      {"epoch after STOP_TIME", withLine(18, "2025-11-09T00:03:00 1.0 2.0 3.0 0.1 0.2 0.3"), 18, "EPOCH"},
      {"epoch before START_TIME", withLine(16, "2025-11-08T23:59:59 1.0 2.0 3.0 0.1 0.2 0.3"), 16, "EPOCH"},
      {"wrong column count", withLine(17, "2025-11-09T00:01:00 1060.0 2030.0 2985.0 1.0 0.5"), 17,
       "ephemeris data line"},
      {"8 columns", withLine(17, d17 + " 1.0"), 17, "ephemeris data line"},
      {"non-numeric", withLine(17, "2025-11-09T00:01:00 1060.0 2030.0x 2985.0 1.0 0.5 -0.25"), 17, "Y"},
      {"nan", withLine(17, "2025-11-09T00:01:00 nan 2030.0 2985.0 1.0 0.5 -0.25"), 17, "X"},
      {"bad epoch", withLine(16, "2025/11/09T00:00:00 1000.0 2000.0 3000.0 1.0 0.5 -0.25"), 16, "EPOCH"},
      {"epoch with scale", withLine(12, "START_TIME = 2025-11-09T00:00:00 UTC"), 12, "START_TIME"},
      {"day 366 of 2025", withLine(13, "STOP_TIME = 2025-366T00:00:00"), 13, "STOP_TIME"},
      {"unknown frame (MCI is Mars)", withLine(10, "REF_FRAME = MCI"), 10, "REF_FRAME"},
      {"unknown centre", withLine(9, "CENTER_NAME = MARS"), 9, "CENTER_NAME"},
      {"unsupported time system", withLine(11, "TIME_SYSTEM = UT1"), 11, "TIME_SYSTEM"},
      {"not an OEM", withLine(1, "CCSDS_OPM_VERS = 2.0"), 1, "CCSDS_OEM_VERS"},
      {"bad version", withLine(1, "CCSDS_OEM_VERS = 4.0"), 1, "CCSDS_OEM_VERS"},
      {"COVARIANCE_START without STOP", withoutLine(29), 28, "COVARIANCE_STOP"},
      {"covariance row length", withLine(24, "1.0e-5"), 24, "covariance"},
      {"comment inside data", insertBefore(17, "COMMENT late"), 17, "COMMENT"},
      {"keyword in data", insertBefore(17, "OBJECT_NAME = X"), 17, "OBJECT_NAME"},
      {"STOP before START", withLine(13, "STOP_TIME = 2025-11-08T00:00:00"), 13, "STOP_TIME"},
      {"bad degree", insertBefore(14, "INTERPOLATION_DEGREE = 0"), 14, "INTERPOLATION_DEGREE"},
      {"empty value", withLine(7, "OBJECT_NAME ="), 7, "OBJECT_NAME"},
  };
  for (const Bad& b : cases) {
    try {
      (void)parseOem(b.text, "bad.oem");
      ADD_FAILURE() << b.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.oem") << b.what;
      EXPECT_EQ(e.line(), b.line) << b.what << ": " << e.what();
      EXPECT_EQ(e.field(), b.field) << b.what << ": " << e.what();
    }
  }
  // A segment with no data lines at all: META_STOP then the end of the file.
  const std::string base = kBase;
  try {
    (void)parseOem(base.substr(0, base.find("2025-11-09T00:00:00 1000")), "bad.oem");
    ADD_FAILURE() << "empty segment accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ephemeris data line");
    EXPECT_EQ(e.line(), 14u);
  }
}

TEST(OemWrite, RefusesWhatItsReaderRejects) {
  OemFile f = parseOem(kBase, "b");
  f.segments[0].metadata.object_name = "two\nlines";
  EXPECT_THROW((void)formatOem(f), InputError);
  // Epochs 0.1 ns apart merge at 9 decimals: the self-check catches it.
  OemFile g = parseOem(kBase, "b");
  g.segments[0].lines[1].epoch = g.segments[0].lines[0].epoch + Duration::seconds(1e-10);
  EXPECT_THROW((void)formatOem(g), InputError);
  EXPECT_NO_THROW((void)formatOem(g, {12}));
  EXPECT_THROW(writeOem("/nonexistent-dir/x.oem", parseOem(kBase, "b")), InputError);
}

}  // namespace
}  // namespace lnss::orbit
