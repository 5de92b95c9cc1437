// UtcGridLabels: the arithmetic labels of a grid against Epoch::toIso8601 (ERFA's calendar)
// at every epoch, across month, year and leap-day boundaries, and the conversion of each epoch
// where the grid holds a leap second.
#include <gtest/gtest.h>

#include "lnss/time/utc_labels.hpp"

using namespace lnss;

namespace {
// Oracle: Epoch::toIso8601(UTC, 3) + "Z" of each epoch (the calendar through ERFA), exactly.
void expectAllEqual(const Epoch& start, double step_s, std::size_t n) {
  const UtcGridLabels u(start, step_s, n);
  ASSERT_EQ(u.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string want = (start + Duration::seconds(static_cast<double>(i) * step_s)).toIso8601(TimeScale::UTC, 3) + "Z";
    ASSERT_EQ(u[i], want) << "epoch " << i;
  }
}
}  // namespace

TEST(UtcGridLabels, ArithmeticLabelsAreTheCalendarsOnA1sGrid) {
  const Epoch start = Epoch::parse("2025-11-09T00:00:00Z", TimeScale::UTC);
  EXPECT_TRUE(UtcGridLabels(start, 1.0, 10).arithmetic());
  expectAllEqual(start, 1.0, 2 * 86400 + 1);
}

TEST(UtcGridLabels, ArithmeticLabelsCrossMonthsYearsAndALeapDay) {
  // 2027-12-31 -> 2028-01-01 and 2028-02-28 -> 29 -> 03-01, at a step of 61.25 s.
  const Epoch start = Epoch::parse("2027-12-30T23:59:58.500Z", TimeScale::UTC);
  EXPECT_TRUE(UtcGridLabels(start, 61.25, 10).arithmetic());
  expectAllEqual(start, 61.25, 100000);
}

TEST(UtcGridLabels, AGridWithALeapSecondIsConvertedEpochByEpoch) {
  // 2016-12-31T23:59:60 UTC: the labels include the leap second itself.
  const Epoch start = Epoch::parse("2016-12-31T23:58:00Z", TimeScale::UTC);
  const UtcGridLabels u(start, 1.0, 240);
  EXPECT_FALSE(u.arithmetic());
  expectAllEqual(start, 1.0, 240);
  EXPECT_EQ(u[120], "2016-12-31T23:59:60.000Z");
}

TEST(UtcGridLabels, FractionalMillisecondsAreConvertedEpochByEpoch) {
  const Epoch start = Epoch::parse("2025-11-09T00:00:00.0004Z", TimeScale::UTC);
  EXPECT_FALSE(UtcGridLabels(start, 1.0, 10).arithmetic());
  expectAllEqual(start, 1.0, 1000);
  EXPECT_FALSE(UtcGridLabels(Epoch::parse("2025-11-09T00:00:00Z", TimeScale::UTC), 0.0001, 10).arithmetic());
}
