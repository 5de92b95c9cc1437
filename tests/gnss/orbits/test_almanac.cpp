// Almanac orbit tests. Oracle: scripts/fixtures/make_almanac_fixtures.py, an independent Python
// implementation of IS-GPS-200 Table 20-IV (see tests/data/almanac/README.md).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/gnss/almanac.hpp"

using namespace lnss;
using namespace lnss::gnss;

namespace {

const std::string kData = std::string(LNSS_TEST_DATA_DIR) + "/almanac/";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct OracleRow {
  int prn;
  int week;
  double sow_s;
  Eigen::Vector3d r_m;
};

std::vector<OracleRow> readOracle(const std::string& path) {
  std::ifstream in(path);
  std::vector<OracleRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'p') continue;
    OracleRow r{};
    char c = 0;
    std::istringstream s(line);
    s >> r.prn >> c >> r.week >> c >> r.sow_s >> c >> r.r_m.x() >> c >> r.r_m.y() >> c >> r.r_m.z();
    rows.push_back(r);
  }
  return rows;
}

AlmanacReadOptions optionsNear(int week) {
  return {.week_reference = Epoch::fromGpsWeekSeconds(week, 0.0)};
}

// Both implementations evaluate the same IS-GPS-200 equations in double precision; the rounding
// of M = M0 + n tk at |tk| <= 3.5 d (|M| ~ 50 rad, ulp ~ 7e-15 rad) times a = 26,560 km is
// ~2e-7 m, and the CSV keeps 1e-6 m. 1 mm is therefore a generous bound that still catches any
// formula or unit error (the smallest such error, e.g. a wrong Ω̇e toa term, is kilometres).
constexpr double kOracleTolerance_m = 1e-3;

double maxOracleDifference_m(const std::vector<AlmanacRecord>& records, const std::string& csv,
                             std::size_t& compared) {
  AlmanacConstellation constellation(records);
  double worst_m = 0.0;
  compared = 0;
  for (const OracleRow& row : readOracle(csv)) {
    const PosVel s = constellation.stateEcef(row.prn, Epoch::fromGpsWeekSeconds(row.week, row.sow_s));
    worst_m = std::max(worst_m, (s.position_m - row.r_m).norm());
    ++compared;
  }
  return worst_m;
}

}  // namespace

TEST(AlmanacOrbit, YumaMatchesIndependentPythonOracle) {
  const auto records = readYuma(kData + "almanac.yuma.week0278.061440.txt", optionsNear(2326));
  ASSERT_EQ(records.size(), 31u);
  std::size_t compared = 0;
  const double worst_m = maxOracleDifference_m(records, kData + "yuma_week0278_ecef.csv", compared);
  EXPECT_EQ(compared, 31u * 5u);
  EXPECT_LT(worst_m, kOracleTolerance_m);
  RecordProperty("max_diff_m", std::to_string(worst_m));
  std::printf("YUMA week 278 vs Python oracle: max |dr| = %.3e m over %zu states\n", worst_m, compared);
}

TEST(AlmanacOrbit, SemMatchesIndependentPythonOracle) {
  const auto records = readSem(kData + "almanac.sem.week0238.061440.txt", optionsNear(2286));
  ASSERT_EQ(records.size(), 31u);
  std::size_t compared = 0;
  const double worst_m = maxOracleDifference_m(records, kData + "sem_week0238_ecef.csv", compared);
  EXPECT_EQ(compared, 31u * 5u);
  EXPECT_LT(worst_m, kOracleTolerance_m);
  std::printf("SEM week 238 vs Python oracle: max |dr| = %.3e m over %zu states\n", worst_m, compared);
}

TEST(AlmanacOrbit, WeekRolloverResolvesToNearestFullWeek) {
  // README: 278 -> 2326 (2024-08-04), 238 -> 2286 (2023-10-29): two rollovers.
  const Epoch aug2024 = Epoch::parse("2024-08-01T00:00:00", TimeScale::GPST);
  EXPECT_EQ(resolveGpsWeek(278, aug2024), 2326);
  EXPECT_EQ(resolveGpsWeek(238, Epoch::parse("2023-11-01T00:00:00", TimeScale::GPST)), 2286);
  EXPECT_EQ(resolveGpsWeek(1000, Epoch::parse("2019-03-01T00:00:00", TimeScale::GPST)), 2024);  // week 2042
  EXPECT_EQ(resolveGpsWeek(2, Epoch::parse("2019-03-01T00:00:00", TimeScale::GPST)), 2050);
  EXPECT_EQ(resolveGpsWeek(2100, aug2024), 2100);  // already full
  const auto records = readYuma(kData + "almanac.yuma.week0278.061440.txt", {.week_reference = aug2024});
  EXPECT_EQ(records.front().week, 2326);
  EXPECT_EQ(records.front().week_mod1024, 278);
  EXPECT_EQ(records.front().toa().toIso8601(TimeScale::GPST, 0), "2024-08-04T17:04:00");
}

TEST(AlmanacOrbit, VelocityMatchesCentralDifferenceOfPosition) {
  // Oracle: a central difference with h = 1 s; its truncation error is |r'''| h^2 / 6
  // ~ a n^3 / 6 ~ 1.4e-5 m/s, and rounding ~ 1e-8 m / 1 s: tolerance 1e-4 m/s.
  const auto records = readYuma(kData + "almanac.yuma.week0278.061440.txt", optionsNear(2326));
  const Duration h = Duration::seconds(1.0);
  double worst_mps = 0.0;
  for (const AlmanacRecord& r : records) {
    for (double offset_s : {-86400.0, 0.0, 3600.0, 250000.0}) {
      const Epoch t = r.toa() + Duration::seconds(offset_s);
      const PosVel s = almanacStateEcef(r, t);
      const Eigen::Vector3d fd_mps =
          (almanacStateEcef(r, t + h).position_m - almanacStateEcef(r, t - h).position_m) / (2.0 * h.toSeconds());
      worst_mps = std::max(worst_mps, (s.velocity_mps - fd_mps).norm());
    }
  }
  EXPECT_LT(worst_mps, 1e-4);
}

TEST(AlmanacOrbit, SqrtAGivesTwelveSiderealHourOrbitAndRadius) {
  // README: √A ≈ 5153.6 m^½ -> a ≈ 26 560 km, period ≈ 11 h 58 m.
  const auto records = readSem(kData + "almanac.sem.week0238.061440.txt", optionsNear(2286));
  for (const AlmanacRecord& r : records) {
    const double a_m = r.sqrt_a_sqrtm * r.sqrt_a_sqrtm;
    const double period_s = units::kTwoPi * std::sqrt(a_m * a_m * a_m / kGpsEarthGravitationalParameter_m3ps2);
    EXPECT_NEAR(period_s, 11.0 * 3600.0 + 58.0 * 60.0, 60.0) << "PRN " << r.prn;
    const double radius_m = almanacStateEcef(r, r.toa()).position_m.norm();
    EXPECT_NEAR(radius_m, a_m, r.eccentricity * a_m + 1.0) << "PRN " << r.prn;
  }
}

TEST(AlmanacOrbit, SemFieldsConvertSemicirclesAndInclinationOffset) {
  const auto records = readSem(kData + "almanac.sem.week0238.061440.txt", optionsNear(2286));
  const AlmanacRecord& prn2 = records.front();
  EXPECT_EQ(prn2.prn, 2);
  EXPECT_EQ(prn2.svn, 61);
  EXPECT_EQ(prn2.config_code, 9);
  // δi = 8.05091857910156E-03 semicircles on top of 0.30 semicircles.
  EXPECT_DOUBLE_EQ(prn2.inclination_rad, (0.30 + 8.05091857910156E-03) * units::kPi);
  EXPECT_DOUBLE_EQ(prn2.raan_rate_radps, -2.50292941927910E-09 * units::kPi);
  EXPECT_DOUBLE_EQ(prn2.mean_anomaly_rad, -9.38085436820984E-01 * units::kPi);
  EXPECT_DOUBLE_EQ(prn2.af0_s, -5.35964965820312E-04);
}

TEST(KeplerSolver, SatisfiesKeplersEquationForAllEccentricities) {
  for (double e : {0.0, 0.01, 0.3, 0.7, 0.95, 0.999}) {
    for (double m = -10.0; m <= 10.0; m += 0.37) {
      const double ea = solveKepler(m, e);
      EXPECT_NEAR(std::remainder(ea - e * std::sin(ea) - m, units::kTwoPi), 0.0, 1e-14)
          << "e=" << e << " M=" << m;
    }
  }
}

TEST(YumaReader, AcceptsCrlfCtrlZAndMissingFinalNewline) {
  std::string text = slurp(kData + "almanac.yuma.week0278.061440.txt");
  const auto crlf = parseYuma(text, "crlf", optionsNear(2326));
  std::string lf;
  for (char c : text) {
    if (c != '\r') lf += c;
  }
  while (!lf.empty() && lf.back() == '\n') lf.pop_back();  // no final newline
  const auto bare = parseYuma(lf, "lf", optionsNear(2326));
  const auto ctrlz = parseYuma(text + "\x1a", "ctrlz", optionsNear(2326));
  ASSERT_EQ(crlf.size(), 31u);
  ASSERT_EQ(bare.size(), 31u);
  ASSERT_EQ(ctrlz.size(), 31u);
  EXPECT_EQ(bare.back().prn, 32);
  EXPECT_DOUBLE_EQ(bare.back().af1_sps, crlf.back().af1_sps);
}

TEST(YumaReader, BadFieldNamesFileLineAndField) {
  std::string text = slurp(kData + "almanac.yuma.week0278.061440.txt");
  const std::string bad = "Eccentricity:               0.57263x7433E-002";
  const std::size_t at = text.find("Eccentricity:               0.5726337433E-002");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, bad.size(), bad);
  try {
    parseYuma(text, "bad.yuma", optionsNear(2326));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yuma");
    EXPECT_EQ(e.line(), 19u);  // PRN-03 block: header on line 16, Eccentricity three lines below
    EXPECT_EQ(e.field(), "Eccentricity");
  }
}

TEST(YumaReader, MissingFieldIsReportedAtTheBlockHeader) {
  const std::string text =
      "******** Week 278 almanac for PRN-02 ********\n"
      "ID:                         02\n"
      "Health:                     000\n";
  try {
    parseYuma(text, "short.yuma", optionsNear(2326));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_EQ(e.field(), "Eccentricity");
  }
}

TEST(SemReader, TruncatedFileNamesTheMissingField) {
  std::string text = slurp(kData + "almanac.sem.week0238.061440.txt");
  text.resize(text.size() / 2);
  try {
    parseSem(text, "half.sem", optionsNear(2286));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "half.sem");
    EXPECT_GT(e.line(), 2u);
  }
}

TEST(AlmanacConstellation, HealthyOnlyDropsUnhealthyRecords) {
  auto records = readYuma(kData + "almanac.yuma.week0278.061440.txt", optionsNear(2326));
  records[3].health = 63;
  const int sick = records[3].prn;
  const AlmanacConstellation all(records);
  const AlmanacConstellation healthy(records, {.healthy_only = true});
  EXPECT_EQ(all.prns().size(), 31u);
  EXPECT_EQ(healthy.prns().size(), 30u);
  EXPECT_THROW(healthy.stateEcef(sick, records[3].toa()), CoverageError);
  EXPECT_NO_THROW(all.stateEcef(sick, records[3].toa()));
}
