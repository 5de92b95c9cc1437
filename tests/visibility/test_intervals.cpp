// Interval-set algebra against brute force on a fine sampling grid.
#include <gtest/gtest.h>

#include <random>

#include "lnss/visibility/interval_set.hpp"

using lnss::visibility::Interval;
using lnss::visibility::IntervalSet;

namespace {

IntervalSet randomSet(std::mt19937& g, int n) {
  std::uniform_real_distribution<double> u(0.0, 1000.0), len(0.0, 60.0);
  std::vector<Interval> v;
  for (int i = 0; i < n; ++i) {
    const double a = u(g);
    v.push_back({a, a + len(g)});
  }
  return IntervalSet(v);
}

}  // namespace

// Oracle: membership of every sample point t = 0.05 k, decided from the definitions.
// Samples within 1e-9 s of an edge are skipped (closed vs open ends are not the point here).
TEST(IntervalSet, AlgebraMatchesPointwiseDefinitions) {
  std::mt19937 g(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<IntervalSet> sets;
    for (int k = 0; k < 5; ++k) sets.push_back(randomSet(g, 12));
    const IntervalSet u = sets.at(0).unite(sets[1]), x = sets[0].intersect(sets[1]), c = sets[0].complement(100.0, 900.0);
    const IntervalSet m = sets[0].withMinDuration(40.0), two = IntervalSet::atLeast(sets, 2);
    for (const IntervalSet* s : {static_cast<const IntervalSet*>(&sets[0]), &u, &x, &c, &m, &two})
      for (std::size_t i = 1; i < s->size(); ++i) EXPECT_GT(s->intervals()[i].start_s, s->intervals()[i - 1].stop_s);
    for (int k = 0; k <= 20000; ++k) {
      const double t = 0.05 * k;
      bool near = false;
      for (const IntervalSet& s : sets)
        for (const Interval& i : s.intervals()) near |= std::abs(t - i.start_s) < 1e-9 || std::abs(t - i.stop_s) < 1e-9;
      if (near) continue;
      const bool a = sets[0].contains(t), b = sets[1].contains(t);
      EXPECT_EQ(u.contains(t), a || b);
      EXPECT_EQ(x.contains(t), a && b);
      if (t > 100.0 && t < 900.0) EXPECT_EQ(c.contains(t), !a);
      int count = 0;
      for (const IntervalSet& s : sets) count += s.contains(t);
      EXPECT_EQ(two.contains(t), count >= 2) << t;
    }
    for (const Interval& i : m.intervals()) EXPECT_GE(i.duration_s(), 40.0);
    double kept = 0.0;
    for (const Interval& i : sets[0].intervals())
      if (i.duration_s() >= 40.0) kept += i.duration_s();
    EXPECT_DOUBLE_EQ(m.totalDuration_s(), kept);
  }
}

TEST(IntervalSet, NormalisesTouchingAndEmptyIntervals) {
  const IntervalSet s({{10, 20}, {20, 30}, {5, 5}, {40, 35}, {50, 60}});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.intervals()[0], (Interval{10, 30}));
  EXPECT_EQ(s.complement(0, 100).size(), 3u);
  EXPECT_DOUBLE_EQ(s.complement(0, 100).totalDuration_s(), 70.0);
  // touching intervals of different sets do not overlap
  EXPECT_TRUE(IntervalSet::atLeast({IntervalSet({{0, 10}}), IntervalSet({{10, 20}})}, 2).empty());
}
