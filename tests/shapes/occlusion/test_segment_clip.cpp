// clipSegmentToBall (lnss/shapes/segment_clip.hpp), the one segment-to-ball clip of the Embree
// and CGAL engines. Oracle: closed form. The chord's ends solve |o + t d|^2 = R^2, so they are
// checked by |o + t d| = R (and by the textbook values for lines through or beside the centre);
// tolerance: R-scale double rounding, 1e-9 relative (|o|, |d| ~ 4e8 m: a few ulps through the
// dot product, the difference and the square root).
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "lnss/shapes/segment_clip.hpp"

namespace lnss::shapes {
namespace {

constexpr double kR_m = 1737400.0 + 1.0;  // a Moon mesh's bounding ball (+1 m, as the CGAL tester)
constexpr double kL_m = 4.0e8;            // GPS -> LNSS scale

TEST(SegmentClip, ChordEndsLieOnTheSphere) {
  // A GPS -> LNSS line passing 1000 km from the centre, the ball a third of the way along it.
  const Eigen::Vector3d o(-kL_m / 3, 1000e3, 0.0), d(kL_m, 0.0, 0.0);
  const std::optional<Chord> c = clipSegmentToBall(o, d, kR_m, 0.0, 1.0);
  ASSERT_TRUE(c);
  // Closed form: x = +-sqrt(R^2 - y^2), t = (x - o_x) / |d|.
  const double x = std::sqrt(kR_m * kR_m - 1000e3 * 1000e3);
  EXPECT_NEAR(c->t0, (-x + kL_m / 3) / kL_m, 1e-15);
  EXPECT_NEAR(c->t1, (x + kL_m / 3) / kL_m, 1e-15);
  for (double t : {c->t0, c->t1}) EXPECT_NEAR((o + t * d).norm(), kR_m, 1e-9 * kR_m);
}

TEST(SegmentClip, MissTangentAndDegenerateSegmentsHaveNoChord) {
  const Eigen::Vector3d d(kL_m, 0.0, 0.0);
  EXPECT_FALSE(clipSegmentToBall(Eigen::Vector3d(-kL_m / 2, kR_m + 1.0, 0.0), d, kR_m, 0.0, 1.0));   // 1 m outside
  EXPECT_FALSE(clipSegmentToBall(Eigen::Vector3d(-kL_m / 2, 0.0, kR_m), d, kR_m, 0.0, 1.0));         // tangent: open ball
  EXPECT_FALSE(clipSegmentToBall(Eigen::Vector3d(1e6, 0.0, 0.0), Eigen::Vector3d::Zero(), kR_m, 0.0, 1.0));  // d = 0
  EXPECT_TRUE(clipSegmentToBall(Eigen::Vector3d(-kL_m / 2, kR_m - 1.0, 0.0), d, kR_m, 0.0, 1.0));    // 1 m inside
}

TEST(SegmentClip, TheKeptRangeClipsTheChord) {
  // Through the centre, chord t in 0.5 -+ R / L.
  const Eigen::Vector3d o(-kL_m / 2, 0.0, 0.0), d(kL_m, 0.0, 0.0);
  const double h = kR_m / kL_m;
  // A segment ending inside the ball (t_hi = 0.5): the chord stops at t_hi.
  std::optional<Chord> c = clipSegmentToBall(o, d, kR_m, 0.0, 0.5);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->t0, 0.5 - h, 1e-15);
  EXPECT_EQ(c->t1, 0.5);
  // Both ends inside: the kept range itself.
  c = clipSegmentToBall(o, d, kR_m, 0.5 - h / 2, 0.5 + h / 2);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->t0, 0.5 - h / 2);
  EXPECT_EQ(c->t1, 0.5 + h / 2);
  // The segment stops before the ball (endpoint margin on the near side): no chord.
  EXPECT_FALSE(clipSegmentToBall(o, d, kR_m, 0.0, 0.5 - 2 * h));
  EXPECT_FALSE(clipSegmentToBall(o, d, kR_m, 0.5 + 2 * h, 1.0));
}

}  // namespace
}  // namespace lnss::shapes
