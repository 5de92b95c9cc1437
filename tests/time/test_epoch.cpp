// Epoch and Duration. Oracle: astropy 5.2 (Debian python3-astropy over pyerfa), table made by
// scripts/fixtures/make_time_fixtures.py -> tests/data/time/scales.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lnss/core/error.hpp"
#include "lnss/time/epoch.hpp"

using namespace lnss;

namespace {

struct Row {
  std::string utc;
  double tai1, tai2, tt1, tt2, tdb1, tdb2;
  int week;
  double sow;
};

std::vector<Row> readScales() {
  std::ifstream in(std::string(LNSS_TEST_DATA_DIR) + "/time/scales.csv");
  std::vector<Row> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Row r;
    std::string cell;
    std::getline(ss, r.utc, ',');
    double* f[] = {&r.tai1, &r.tai2, &r.tt1, &r.tt2, &r.tdb1, &r.tdb2};
    for (double* p : f) {
      std::getline(ss, cell, ',');
      *p = std::stod(cell);
    }
    std::getline(ss, cell, ',');
    r.week = std::stoi(cell);
    std::getline(ss, cell, ',');
    r.sow = std::stod(cell);
    rows.push_back(r);
  }
  return rows;
}

// Difference of two two-part JDs, in seconds, without losing the fraction.
double jdDiff_s(const Jd2& a, double b1, double b2) {
  return ((a.jd1 - b1) + (a.jd2 - b2)) * 86400.0;
}

}  // namespace

TEST(EpochScales, MatchesAstropyTaiTtTdbGps) {
  const auto rows = readScales();
  ASSERT_GE(rows.size(), 15u);
  for (const Row& r : rows) {
    SCOPED_TRACE(r.utc);
    const Epoch e = Epoch::parse(r.utc, TimeScale::UTC);
    // astropy's two-part JDs carry ~1e-11 d rounding at most (~1 us); our own arithmetic is
    // exact to 1e-9 s, so 2 us bounds the comparison. TDB adds eraDtdb in both: same bound.
    EXPECT_NEAR(jdDiff_s(e.toJd2(TimeScale::TAI), r.tai1, r.tai2), 0.0, 2e-6);
    EXPECT_NEAR(jdDiff_s(e.toJd2(TimeScale::TT), r.tt1, r.tt2), 0.0, 2e-6);
    EXPECT_NEAR(jdDiff_s(e.toJd2(TimeScale::TDB), r.tdb1, r.tdb2), 0.0, 2e-6);
    int week = 0;
    double sow = 0;
    e.toGpsWeekSeconds(week, sow);
    EXPECT_EQ(week, r.week);
    EXPECT_NEAR(sow, r.sow, 1e-6);
  }
}

TEST(EpochUtc, RoundTripsThroughCalendarIncludingLeapSecond) {
  for (const char* s : {"2016-12-31T23:59:60.500", "2016-12-31T23:59:59.999", "2017-01-01T00:00:00.000",
                        "2025-11-09T00:00:00.000", "1999-12-31T23:59:59.500", "2008-12-31T23:59:60.250"}) {
    SCOPED_TRACE(s);
    const Epoch e = Epoch::parse(s, TimeScale::UTC);
    EXPECT_EQ(e.toIso8601(TimeScale::UTC, 3), s);
  }
  // The leap second is a real second: 23:59:60 -> 00:00:00 is 1 s, 23:59:59 -> 00:00:00 is 2 s.
  const Epoch a = Epoch::parse("2016-12-31T23:59:59", TimeScale::UTC);
  const Epoch b = Epoch::parse("2017-01-01T00:00:00", TimeScale::UTC);
  EXPECT_EQ((b - a).toSeconds(), 2.0);
  EXPECT_EQ(b.taiMinusUtc_s(), 37.0);
  EXPECT_EQ(a.taiMinusUtc_s(), 36.0);
}

TEST(EpochOffsets, GpstAndTtAreExactOffsetsOfTai) {
  // IS-GPS-200 §3.3.4: GPST = TAI - 19 s; TT = TAI + 32.184 s (exact by definition).
  const Epoch e = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
  EXPECT_EQ(e.toIso8601(TimeScale::TAI, 9), "2025-11-09T00:00:37.000000000");
  EXPECT_EQ(e.toIso8601(TimeScale::GPST, 9), "2025-11-09T00:00:18.000000000");
  EXPECT_EQ(e.toIso8601(TimeScale::TT, 9), "2025-11-09T00:01:09.184000000");
  const Epoch g = Epoch::fromGpsWeekSeconds(0, 0.0);
  EXPECT_EQ(g.toIso8601(TimeScale::UTC, 3), "1980-01-06T00:00:00.000");
}

TEST(EpochPrecision, KeepsSubNanosecondOverDecades) {
  // 2e9 s from J2000 plus 1e-10 s: a single double would lose it (ulp ~ 2.4e-7 s).
  const Epoch base = Epoch::fromSecondsSinceJ2000(2'000'000'000, 0.0, TimeScale::TAI);
  const Epoch later = base + Duration::fromParts(0, 1e-10);
  EXPECT_NEAR((later - base).toSeconds(), 1e-10, 1e-16);
  // 87 840 steps of 60 s add up exactly (the 61-day filter grid).
  Epoch t = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
  const Epoch t0 = t;
  for (int i = 0; i < 87840; ++i) t = t + Duration::seconds(60.0);
  EXPECT_EQ(t - t0, Duration::days(61.0));
  EXPECT_EQ((t - t0) / Duration::seconds(60.0), 87840);
}

TEST(EpochTdb, RoundTripsThroughJd) {
  const Epoch e = Epoch::parse("2025-11-08T23:22:07.10353 TDB", TimeScale::UTC);
  EXPECT_EQ(e.toIso8601(TimeScale::TDB, 5), "2025-11-08T23:22:07.10353");
  const Jd2 jd = e.toJd2(TimeScale::TDB);
  EXPECT_NEAR((Epoch::fromJd2(jd.jd1, jd.jd2, TimeScale::TDB) - e).toSeconds(), 0.0, 1e-9);
}

TEST(EpochParse, AcceptsDayOfYearZuluAndScaleSuffix) {
  EXPECT_EQ(Epoch::parse("2025-313T00:00:00", TimeScale::UTC), Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC));
  EXPECT_EQ(Epoch::parse("2025-11-09T00:00:00Z", TimeScale::TAI), Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC));
  EXPECT_EQ(Epoch::parse("2025-11-09 00:00:37 TAI", TimeScale::UTC), Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC));
  EXPECT_EQ(Epoch::parse("2025-11-09", TimeScale::UTC), Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC));
}

TEST(EpochParse, RejectsImpossibleDatesNamingTheField) {
  struct Case { const char* text; const char* field; };
  for (const Case& c : {Case{"2026-02-30T00:00:00", "day"}, Case{"2026-13-01T00:00:00", "month"},
                        Case{"2026-01-01T24:00:00", "hour"}, Case{"2026-01-01T12:60:00", "minute"},
                        Case{"2026-01-01T12:00:60", "second"}, Case{"2025-366T00:00:00", "day of year"},
                        Case{"26-01-01", "year"}, Case{"2026-01-01T12:00:00.", "second"},
                        Case{"2026-01-01T12:00:00 XYZ", "time scale"}, Case{"", "epoch"},
                        Case{"1950-01-01T00:00:00", "epoch"}}) {
    SCOPED_TRACE(c.text);
    try {
      Epoch::parse(c.text, TimeScale::UTC);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
    }
  }
}

TEST(Duration, NormalisesNegativeFractionsAndDividesExactly) {
  const Duration d = Duration::seconds(-0.25);
  EXPECT_EQ(d.wholeSeconds(), -1);
  EXPECT_DOUBLE_EQ(d.fractionSeconds(), 0.75);
  EXPECT_EQ(Duration::days(61.0) / Duration::seconds(60.0), 87840);
  EXPECT_EQ(TimeGrid::inclusive(Epoch(), Epoch() + Duration::days(61.0), Duration::seconds(60.0)).count, 87841);
  EXPECT_EQ(TimeGrid::exclusive(Epoch(), Epoch() + Duration::days(61.0), Duration::seconds(60.0)).count, 87840);
}
