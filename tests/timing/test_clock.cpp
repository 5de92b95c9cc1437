// Clock models: the paper's table, TOML clock tables, h-coefficients from Allan deviation.
#include <gtest/gtest.h>

#include <cmath>

#include "lnss/core/error.hpp"
#include "lnss/timing/clock.hpp"

using namespace lnss::timing;

TEST(BuiltinClocks, AreTable2OfThePaper) {
  // Oracle: Table 2 of the case study (DESIGN.md repeats it).
  const ClockModel c = builtinClock("csac");
  EXPECT_EQ(c.name, "CSAC");
  EXPECT_EQ(c.h0, 1.3e-20);
  EXPECT_EQ(c.h_m1, 1.0e-24);
  EXPECT_EQ(c.h_m2, 3.7e-29);
  EXPECT_EQ(c.tdev_per_day_s, 1.5e-6);
  EXPECT_EQ(builtinClock("DSAC").h0, 1.8e-27);
  EXPECT_EQ(builtinClock("PRS-10").h_m2, 3.3e-31);
  ASSERT_EQ(builtinClocks().size(), 5u);
  for (const auto& k : builtinClocks()) EXPECT_NO_THROW(k.validate());
}

TEST(BuiltinClocks, UnknownNameListsTheKnownOnes) {
  try {
    builtinClock("quartz");
    FAIL();
  } catch (const lnss::UsageError& e) {
    const std::string w = e.what();
    for (const char* n : {"CSAC", "MAC", "PRS-10", "RAFS", "DSAC"}) EXPECT_NE(w.find(n), std::string::npos) << w;
  }
}

TEST(ClockTable, ScenesClocksTomlHoldsTheFiveBuiltins) {
  const auto t = readClockTable(std::string(LNSS_SOURCE_DIR) + "/scenes/clocks.toml");
  ASSERT_EQ(t.size(), builtinClocks().size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].name, builtinClocks()[i].name);
    EXPECT_EQ(t[i].h0, builtinClocks()[i].h0);
    EXPECT_EQ(t[i].h_m1, builtinClocks()[i].h_m1);
    EXPECT_EQ(t[i].h_m2, builtinClocks()[i].h_m2);
    EXPECT_EQ(t[i].tdev_per_day_s, builtinClocks()[i].tdev_per_day_s);
  }
}

TEST(ClockTable, BadEntriesNameFileLineAndField) {
  auto expectError = [](const std::string& toml, const std::string& field, std::size_t line) {
    try {
      parseClockTable(toml, "c.toml");
      ADD_FAILURE() << "accepted: " << toml;
    } catch (const lnss::InputError& e) {
      EXPECT_EQ(e.file(), "c.toml");
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      if (line) EXPECT_EQ(e.line(), line) << e.what();
    }
  };
  expectError("[[clocks]]\nname = \"X\"\nh0 = -1e-20\nh_m1 = 0.0\nh_m2 = 0.0\n", "X.h0", 0);
  expectError("[[clocks]]\nname = \"X\"\nh0 = 1e-20\nh_m1 = 0.0\n", "clocks[0].h_m2", 1);
  expectError("[[clocks]]\nname = \"X\"\nh0 = 1e-20\nh_m1 = 0.0\nh_m2 = 0.0\nh1 = 3\n", "clocks[0].h1", 6);
  expectError("[[clocks]]\nname = \"X\"\nh0 = \"big\"\nh_m1 = 0.0\nh_m2 = 0.0\n", "clocks[0].h0", 3);
  expectError("[[clocks]]\nname = \"X\"\nadev = [[1.0, 1e-10], [10.0, 3e-11]]\n", "clocks[0].adev", 0);
  expectError("[[clocks]]\nname = \"X\"\nh0 = 1e-20\nh_m1 = 0.0\nh_m2 = 0.0\n"
              "[[clocks]]\nname = \"X\"\nh0 = 1e-20\nh_m1 = 0.0\nh_m2 = 0.0\n", "repeats", 6);
  expectError("clocks = 3\n", "clocks", 0);
  expectError("[[clocks]\n", "valid TOML", 1);
}

TEST(ClockTable, AdevEntryIsFitted) {
  // Points made from the CSAC's h by eq. (1): the fit must give the CSAC back (see below).
  std::string toml = "[[clocks]]\nname = \"fit\"\ntdev_per_day_s = 1e-6\nadev = [";
  const ClockModel csac = builtinClock("CSAC");
  for (double tau : {1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    char buf[80];
    std::snprintf(buf, sizeof buf, "[%.17g, %.17g],", tau, std::sqrt(allanVariance(csac, tau)));
    toml += buf;
  }
  toml.back() = ']';
  toml += "\n";
  const auto t = parseClockTable(toml, "fit.toml");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].h0, csac.h0, 1e-9 * csac.h0);
  EXPECT_NEAR(t[0].h_m1, csac.h_m1, 1e-9 * csac.h_m1);
  EXPECT_NEAR(t[0].h_m2, csac.h_m2, 1e-9 * csac.h_m2);
  EXPECT_EQ(t[0].tdev_per_day_s, 1e-6);
}

TEST(AdevFit, RecoversKnownCoefficientsOfEveryPaperClock) {
  // Oracle: exact Allan deviations of eq. (1) from known h; a linear least-squares fit of
  // consistent data returns them to rounding (1e-9 relative: the design matrix spans 10
  // decades of tau and is column-scaled, condition ~1e4).
  for (const ClockModel& c : builtinClocks()) {
    std::vector<AdevPoint> pts;
    for (double tau = 1.0; tau <= 1e6; tau *= 3.0) pts.push_back({tau, std::sqrt(allanVariance(c, tau))});
    const ClockModel f = clockFromAllanDeviation(c.name, pts, c.tdev_per_day_s);
    EXPECT_NEAR(f.h0, c.h0, 1e-9 * c.h0) << c.name;
    EXPECT_NEAR(f.h_m1, c.h_m1, 1e-9 * std::max(c.h_m1, 1e-40)) << c.name;
    EXPECT_NEAR(f.h_m2, c.h_m2, 1e-9 * std::max(c.h_m2, 1e-45)) << c.name;
  }
}

TEST(AdevFit, NeverReturnsNegativeCoefficients) {
  // A white-PM-like slope (tau^-1 in ADEV) lies outside the model: the unconstrained fit
  // goes negative on h_-2; the constrained one must keep every h >= 0 and still fit h0.
  std::vector<AdevPoint> pts;
  for (double tau : {1.0, 10.0, 100.0, 1000.0}) pts.push_back({tau, 1e-11 / tau});
  const ClockModel f = clockFromAllanDeviation("wpm", pts, 0.0);
  EXPECT_GE(f.h0, 0.0);
  EXPECT_GE(f.h_m1, 0.0);
  EXPECT_GE(f.h_m2, 0.0);
  EXPECT_GT(f.h0 + f.h_m1 + f.h_m2, 0.0);
}

TEST(AdevFit, RefusesTooFewOrBadPoints) {
  EXPECT_THROW(clockFromAllanDeviation("x", {{1, 1e-10}, {10, 3e-11}}, 0.0), lnss::InputError);
  EXPECT_THROW(clockFromAllanDeviation("x", {{1, 1e-10}, {1, 3e-11}, {10, 1e-11}}, 0.0), lnss::InputError);
  EXPECT_THROW(clockFromAllanDeviation("x", {{-1, 1e-10}, {2, 3e-11}, {10, 1e-11}}, 0.0), lnss::InputError);
  EXPECT_THROW(clockFromAllanDeviation("x", {{1, NAN}, {2, 3e-11}, {10, 1e-11}}, 0.0), lnss::InputError);
}

TEST(ClockModel, ValidateNamesTheBadField) {
  ClockModel c{"bad", 1e-20, -1e-24, 0.0, 0.0};
  try {
    c.validate("f.toml");
    FAIL();
  } catch (const lnss::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.h_m1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((ClockModel{"zero", 0, 0, 0, 0}.validate()), lnss::InputError);
}
