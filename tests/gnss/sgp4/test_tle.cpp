// TLE reader: field values against hand-decoded columns (oracle: the Space-Track/CelesTrak
// format description, decoded by hand in the comments), and one test per class of error,
// asserting the InputError's field() and line().
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/gnss/sgp4.hpp"
#include "lnss/gnss/tle.hpp"

namespace lnss::gnss {
namespace {

const std::string kDataDir = std::string(LNSS_TEST_DATA_DIR) + "/sgp4/";

// Vanguard 1 from the Space-Track catalogue of 2020-12-01 (Debian rtklib), "0 NAME" form.
const std::string kName = "0 VANGUARD 1";
const std::string kLine1 = "1     5U 58002B   20335.63240427 -.00000035  00000-0 -25591-4 0  9997";
const std::string kLine2 = "2     5  34.2471  76.3221 1846276  20.1893 346.2957 10.84867605223408";

//! Replaces column `col` (1-based) and fixes the checksum, so only the intended error remains.
std::string edit(std::string line, std::size_t col, std::string_view text, bool fix_checksum = true) {
  line.replace(col - 1, text.size(), text);
  if (fix_checksum && line.size() >= 69) line[68] = static_cast<char>('0' + tleChecksum(line));
  return line;
}

std::string text3(const std::string& l1, const std::string& l2) { return kName + "\n" + l1 + "\n" + l2 + "\n"; }

//! Parses a 3-line text (name on line 1) and returns the InputError it must raise.
InputError parseError(const std::string& text) {
  try {
    parseTleText(text, "test.tle");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(Sgp4Tle, DecodesVanguard1Columns) {
  const std::vector<TleElements> sets = parseTleText(text3(kLine1, kLine2), "v.tle");
  ASSERT_EQ(sets.size(), 1u);
  const TleElements& e = sets[0];
  EXPECT_EQ(e.name, "VANGUARD 1");
  EXPECT_EQ(e.catalog_number, 5);
  EXPECT_EQ(e.classification, 'U');
  EXPECT_EQ(e.intl_designator, "58002B");
  EXPECT_EQ(e.epoch_year, 2020);
  EXPECT_DOUBLE_EQ(e.epoch_day_of_year, 335.63240427);
  // Day 335 of leap year 2020 is Nov 30; 0.63240427 d = 54639.729 s = 15:10:39.729.
  EXPECT_EQ(e.epoch.toIso8601(TimeScale::UTC, 3), "2020-11-30T15:10:39.729");
  EXPECT_DOUBLE_EQ(e.ndot_over_2_rev_per_day2, -0.00000035);
  EXPECT_DOUBLE_EQ(e.nddot_over_6_rev_per_day3, 0.0);      // " 00000-0"
  EXPECT_DOUBLE_EQ(e.bstar_per_earth_radii, -0.25591e-4);  // "-25591-4"
  EXPECT_EQ(e.ephemeris_type, 0);
  EXPECT_EQ(e.element_set_number, 999);
  EXPECT_DOUBLE_EQ(e.inclination_rad, 34.2471 * units::kDegree);
  EXPECT_DOUBLE_EQ(e.raan_rad, 76.3221 * units::kDegree);
  EXPECT_DOUBLE_EQ(e.eccentricity, 0.1846276);
  EXPECT_DOUBLE_EQ(e.arg_perigee_rad, 20.1893 * units::kDegree);
  EXPECT_DOUBLE_EQ(e.mean_anomaly_rad, 346.2957 * units::kDegree);
  EXPECT_DOUBLE_EQ(e.mean_motion_rev_per_day, 10.84867605);
  EXPECT_EQ(e.revolution_number, 22340);
  EXPECT_EQ(e.line1, kLine1);
}

TEST(Sgp4Tle, TwoLineSetsBareNamesCrLfAndSignedFields) {
  // CelesTrak style: bare name, CR-LF, explicit '+' signs (as in the rtklib catalogue).
  const std::string l1 = "1    11U 59001A   20335.85448721 +.00000387 +00000-0 +20960-3 0  9997";
  const std::string l2 = "2    11 032.8630 150.6449 1466480 110.8895 265.4597 11.85699992294738";
  const std::string text = "VANGUARD 2\r\n" + l1 + "\r\n" + l2 + "\r\n\r\n" + kLine1 + "\n" + kLine2;
  const std::vector<TleElements> sets = parseTleText(text, "mixed.tle");
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].name, "VANGUARD 2");
  EXPECT_DOUBLE_EQ(sets[0].ndot_over_2_rev_per_day2, 0.00000387);
  EXPECT_DOUBLE_EQ(sets[0].bstar_per_earth_radii, 0.20960e-3);
  EXPECT_EQ(sets[1].name, "");
  EXPECT_EQ(sets[1].catalog_number, 5);
}

TEST(Sgp4Tle, TwoDigitYearPivotAndAlpha5) {
  // 57 -> 1957 (day 1.5 = Jan 1 12:00), 56 -> 2056; "A0001" is Alpha-5 for 100001.
  std::string l1 = edit(kLine1, 19, "57001.50000000");
  EXPECT_EQ(parseTle(l1, kLine2).epoch_year, 1957);
  // UTC starts in 1960: a 1957 epoch is read on the TAI scale.
  EXPECT_EQ(parseTle(l1, kLine2).epoch.toIso8601(TimeScale::TAI, 0), "1957-01-01T12:00:00");
  EXPECT_EQ(parseTle(edit(kLine1, 19, "56"), kLine2).epoch_year, 2056);
  const TleElements a5 = parseTle(edit(kLine1, 3, "A0001"), edit(kLine2, 3, "A0001"));
  EXPECT_EQ(a5.catalog_number, 100001);
}

TEST(Sgp4Tle, BadChecksumNamesFieldAndLine) {
  const InputError e = parseError(text3(edit(kLine1, 69, "5", false), kLine2));
  EXPECT_EQ(e.field(), "checksum");
  EXPECT_EQ(e.line(), 2u);  // line 1 of the set is line 2 of the file (after the name)
  EXPECT_EQ(e.expected(), "7");
  EXPECT_NE(std::string(e.what()).find("test.tle:2: field 'checksum': expected 7, got '5'"), std::string::npos)
      << e.what();
}

TEST(Sgp4Tle, WrongLineNumber) {
  const InputError e = parseError(text3(kLine1, edit(kLine2, 1, "3")));
  EXPECT_EQ(e.field(), "line number");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.expected(), "2");
}

TEST(Sgp4Tle, TruncatedLine) {
  const InputError e = parseError(text3(kLine1, kLine2.substr(0, 60)));
  EXPECT_EQ(e.field(), "line length");
  EXPECT_EQ(e.line(), 3u);
  const InputError eof = parseError(kName + "\n" + kLine1 + "\n");
  EXPECT_EQ(eof.field(), "line number");
  EXPECT_EQ(eof.line(), 3u);
}

TEST(Sgp4Tle, MismatchedCatalogNumbers) {
  const InputError e = parseError(text3(kLine1, edit(kLine2, 3, "    6")));
  EXPECT_EQ(e.field(), "catalog number");
  EXPECT_EQ(e.line(), 3u);
}

TEST(Sgp4Tle, NonNumericFields) {
  const InputError incl = parseError(text3(kLine1, edit(kLine2, 9, " 34.2x71")));
  EXPECT_EQ(incl.field(), "inclination");
  EXPECT_EQ(incl.line(), 3u);
  const InputError bstar = parseError(text3(edit(kLine1, 54, "-2559A-4"), kLine2));
  EXPECT_EQ(bstar.field(), "bstar");
  EXPECT_EQ(bstar.line(), 2u);
  const InputError day = parseError(text3(edit(kLine1, 21, "335.6324O427"), kLine2));
  EXPECT_EQ(day.field(), "epoch day");
  const InputError ecc = parseError(text3(kLine1, edit(kLine2, 27, "18462-6")));
  EXPECT_EQ(ecc.field(), "eccentricity");
}

TEST(Sgp4Tle, OutOfRangeElementsAndLayout) {
  EXPECT_EQ(parseError(text3(kLine1, edit(kLine2, 9, "180.0001"))).field(), "inclination");
  EXPECT_EQ(parseError(text3(kLine1, edit(kLine2, 44, "360.2957"))).field(), "mean anomaly");
  EXPECT_EQ(parseError(text3(edit(kLine1, 21, "367.00000000"), kLine2)).field(), "epoch day");
  EXPECT_EQ(parseError(text3(edit(kLine1, 21, "000.50000000"), kLine2)).field(), "epoch day");
  EXPECT_EQ(parseError(text3(kLine1, edit(kLine2, 53, "00.00000000"))).field(), "mean motion");
  EXPECT_EQ(parseError(text3(edit(kLine1, 8, "X"), kLine2)).field(), "classification");
  EXPECT_EQ(parseError(text3(edit(kLine1, 18, "0"), kLine2)).field(), "column 18");
  EXPECT_EQ(parseError(text3(kLine1, kLine2 + " extra")).field(), "line length");
}

TEST(Sgp4Tle, MissingFileIsInputError) {
  try {
    readTleFile("/nonexistent/x.tle");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/x.tle");
    EXPECT_EQ(e.line(), 0u);
  }
}

TEST(Sgp4Tle, ReadsGpsFixtureFile) {
  const std::vector<TleElements> sets = readTleFile(kDataDir + "gps_tle_20201201.txt");
  ASSERT_EQ(sets.size(), 31u);
  for (const TleElements& e : sets) {
    EXPECT_NE(e.name.find("NAVSTAR"), std::string::npos) << e.name;
    EXPECT_NEAR(e.mean_motion_rev_per_day, 2.0, 0.01);  // 12-hour orbits
  }
}

// The whole 2020-12-01 Space-Track catalogue (~20k sets) parses, and fast.
TEST(Sgp4Tle, ParsesWholeRtklibCatalogueQuickly) {
  const std::filesystem::path path = "/usr/share/rtklib/TLE_20201201txt.txt";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "rtklib not installed";
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<TleElements> sets = readTleFile(path);
  const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(sets.size(), 20000u);
  EXPECT_LT(dt_s, 1.0);
  std::printf("parsed %zu sets in %.3f s\n", sets.size(), dt_s);
}

}  // namespace
}  // namespace lnss::gnss
