// BodyStateTable (lnss/ephem/body_state_table.hpp): its derivative rule, its coverage rule and
// its accuracy against the ephemeris it tabulates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lnss/core/error.hpp"
#include "lnss/ephem/body_state_table.hpp"

namespace lnss {
namespace {

const Epoch kStart = Epoch::parse("2025-11-09T00:00:00", TimeScale::UTC);
constexpr double kSpan_s = 61 * 86400.0;

// An ephemeris whose "Moon" moves on a quartic in time (seconds since kStart), with the exact
// derivative as its velocity.
class QuarticEphemeris final : public Ephemeris {
 public:
  PosVel state(Body, Body, const Epoch& t) const override {
    const double x = (t - kStart).toSeconds() / 86400.0;  // days, to keep the terms O(1e8 m)
    const Eigen::Vector3d c1(2.1e8, -1.3e8, 0.4e8), c2(-3.0e6, 1.1e6, 0.7e6), c3(2.0e4, -5.0e4, 1.0e4);
    const Eigen::Vector3d c4(-90.0, 40.0, 15.0);
    PosVel s;
    s.position_m = Eigen::Vector3d(3.8e8, 1.0e7, -2.0e7) + x * (c1 + x * (c2 + x * (c3 + x * c4)));
    s.velocity_mps = (c1 + x * (2 * c2 + x * (3 * c3 + x * 4 * c4))) / 86400.0;
    return s;
  }
  std::string_view name() const override { return "quartic"; }
};

}  // namespace

// Oracle: closed form. The 5-point differences (central and one-sided) are exact for
// polynomials of degree <= 4, so every node velocity is the quartic's derivative to rounding;
// between nodes the cubic Hermite then misses the quartic by exactly (x''''/24) t^2 (t - h)^2
// (tests/core), i.e. (h/2)^4 c4 / (86400 s/d)^4 at a midpoint. Tolerance: the positions'
// rounding (eps |r| = 9e-8 m) through the stencils' coefficient sums (18 central, 128
// one-sided) over 12 h = 21600 s: <= 5e-10 m/s; bound 1e-9 m/s. Midpoint: that velocity error
// times 0.1 h, plus eps |r|: < 1e-6 m.
TEST(BodyStateTable, DifferencedNodeVelocitiesAreExactForQuartics) {
  const QuarticEphemeris eph;
  const double h = 1800.0;
  const BodyStateTable t(eph, Body::Moon, Body::Earth, kStart, 0.0, 2 * 86400.0, 3600.0, h);
  for (double s = t.firstNode_s(); s <= t.lastNode_s(); s += h) {  // every node, ends included
    const PosVel want = eph.state(Body::Moon, Body::Earth, kStart + Duration::seconds(s));
    EXPECT_EQ(t.state(s).position_m, want.position_m) << "node at " << s << " s";
    EXPECT_LT((t.state(s).velocity_mps - want.velocity_mps).norm(), 1e-9) << "node at " << s << " s";
  }
  // Between nodes: the quartic's Hermite remainder, (c4 / d^4) (h/2)^4 at the midpoint.
  const Eigen::Vector3d c4(-90.0, 40.0, 15.0);
  const double q = std::pow(h / 2 / 86400.0, 4);
  const PosVel mid = t.state(0.5 * h), want = eph.state(Body::Moon, Body::Earth, kStart + Duration::seconds(0.5 * h));
  EXPECT_LT((want.position_m - mid.position_m - q * c4).norm(), 1e-6);
}

// Oracle: the rules in the header. Nodes from first - margin to the first node at or past
// last + margin; a query beyond either end node (by 1 ms) throws CoverageError naming the
// table; the ends themselves and any epoch inside are served. An empty table throws too.
TEST(BodyStateTable, ThrowsOutsideItsNodesOnly) {
  const QuarticEphemeris eph;
  const BodyStateTable t(eph, Body::Moon, Body::Earth, kStart, 0.0, 10000.0, 3600.0, 1800.0);
  EXPECT_EQ(t.firstNode_s(), -3600.0);
  EXPECT_EQ(t.lastNode_s(), 14400.0);  // 13600 s rounded up to the grid
  EXPECT_NO_THROW(t.state(-3600.0));
  EXPECT_NO_THROW(t.state(14400.0));
  EXPECT_NO_THROW(t.position_m(12345.6));
  EXPECT_THROW(t.state(-3600.001), CoverageError);
  EXPECT_THROW(t.position_m(14400.001), CoverageError);
  EXPECT_THROW(t.state(std::nan("")), CoverageError);
  try {
    t.state(20000.0);
    FAIL();
  } catch (const CoverageError& e) {
    EXPECT_NE(std::string(e.what()).find("Moon relative to Earth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BodyStateTable().state(0.0), CoverageError);
  EXPECT_THROW(BodyStateTable(eph, Body::Moon, Body::Earth, kStart, 0.0, 1e5, -1.0, 600.0), UsageError);
}

// A span and margin of fewer than 5 nodes (the stencil) is widened symmetrically to 5: 1000 s
// at 600 s nodes, no margin, takes -700 .. 1700 s (it had been a UsageError, which failed every
// study shorter than an hour in its proper-time tables). Oracle: closed form of the nodes, and
// the quartic's own derivative at every node (exact for the one-sided stencils too, tolerance
// as in DifferencedNodeVelocitiesAreExactForQuartics).
TEST(BodyStateTable, AShortSpanIsWidenedToTheStencilsFiveNodes) {
  const QuarticEphemeris eph;
  const BodyStateTable t(eph, Body::Moon, Body::Earth, kStart, 0.0, 1000.0, 0.0, 600.0);
  EXPECT_EQ(t.grid().nodes, 5u);
  EXPECT_EQ(t.firstNode_s(), -700.0);
  EXPECT_EQ(t.lastNode_s(), 1700.0);
  for (double s = t.firstNode_s(); s <= t.lastNode_s(); s += 600.0) {
    const PosVel want = eph.state(Body::Moon, Body::Earth, kStart + Duration::seconds(s));
    EXPECT_EQ(t.state(s).position_m, want.position_m) << "node at " << s << " s";
    EXPECT_LT((t.state(s).velocity_mps - want.velocity_mps).norm(), 1e-9) << "node at " << s << " s";
  }
  // A longer span keeps its own nodes (the widening only replaces the former refusal).
  const BodyStateTable u(eph, Body::Moon, Body::Earth, kStart, 0.0, 3000.0, 0.0, 600.0);
  EXPECT_EQ(u.firstNode_s(), 0.0);
  EXPECT_EQ(u.lastNode_s(), 3000.0);
}

// Why positions are differenced (the header's derivative rule), measured: ERFA's eraMoon98
// velocity against the derivative of its own position (4th-order central differences at
// 60 s: truncation h^4/30 |x^(5)| = 2e-14 m/s, rounding 18 eps |r| / 720 s = 2e-9 m/s), hourly
// over the 61 days.
// Measured 2.99 mm/s rms, 3.15 mm/s max; the check brackets it (2.5..3.5 mm/s) so that a
// future ERFA that fixes it shows up here. The table's own velocity (5-point differences at
// h = 1 h) agrees with the position derivative to 3.7e-6 m/s (measured; Moon98's short-period
// terms make h^4/30 |x^(5)| larger than the 3e-7 m/s of the mean motion alone): bound 1e-5 m/s,
// 300 times below ERFA's own inconsistency.
TEST(BodyStateTable, ErfaMoonVelocityIsNotTheDerivativeOfItsPosition) {
  const ErfaEphemeris eph;
  const BodyStateTable t(eph, Body::Moon, Body::Earth, kStart, 0.0, kSpan_s, 86400.0, 3600.0);
  const auto r = [&](const Epoch& e) { return eph.state(Body::Moon, Body::Earth, e).position_m; };
  double worst_erfa = 0, sum2 = 0, worst_table = 0;
  int n = 0;
  for (double s = 0; s <= kSpan_s; s += 3600.0) {
    const Epoch e = kStart + Duration::seconds(s);
    const double d = 60.0;
    const Eigen::Vector3d v_diff = (r(e - Duration::seconds(2 * d)) - 8.0 * r(e - Duration::seconds(d)) +
                                    8.0 * r(e + Duration::seconds(d)) - r(e + Duration::seconds(2 * d))) / (12 * d);
    const double erfa = (eph.state(Body::Moon, Body::Earth, e).velocity_mps - v_diff).norm();
    worst_erfa = std::max(worst_erfa, erfa);
    sum2 += erfa * erfa;
    ++n;
    worst_table = std::max(worst_table, (t.state(s).velocity_mps - v_diff).norm());
  }
  const double rms = std::sqrt(sum2 / n);
  std::printf("eraMoon98 |v - dr/dt|: rms %.3f mm/s, max %.3f mm/s; table %.2e m/s\n", rms * 1e3, worst_erfa * 1e3,
              worst_table);
  EXPECT_GT(rms, 2.5e-3);
  EXPECT_LT(worst_erfa, 3.5e-3);
  EXPECT_LT(worst_table, 1e-5);
}

// Oracle: the ephemeris itself, between the nodes over the 61 days (s = 0.21, 0.5, 0.79 of
// each interval, where the cubic Hermite's error terms peak). Moon from Earth at the
// visibility run's 1800 s: h^4/384 r w^4 = 0.5 mm from the mean motion, measured 1.0 mm; the
// Sun from the Moon at the force models' 1 h: 8 mm from the mean lunar motion, measured 1.9 cm
// (Moon98's shorter-period terms). Bounds 3 mm and 5 cm. With ERFA's own velocities at the nodes
// the same points were off by up to 0.55 m and 1.1 m (the 3 mm/s through h (h10 + h11)).
TEST(BodyStateTable, ReproducesTheErfaEphemerisBetweenNodes) {
  const ErfaEphemeris eph;
  struct Case {
    Body target, center;
    double step_s, bound_m;
  } cases[] = {{Body::Moon, Body::Earth, 1800.0, 3e-3}, {Body::Sun, Body::Moon, 3600.0, 5e-2}};
  for (const Case& c : cases) {
    const BodyStateTable t(eph, c.target, c.center, kStart, 0.0, kSpan_s, 3600.0, c.step_s);
    double worst = 0;
    for (double s0 = 0; s0 < kSpan_s; s0 += c.step_s)
      for (double f : {0.21, 0.5, 0.79}) {
        const double s = s0 + f * c.step_s;
        worst = std::max(worst, (t.position_m(s) - eph.state(c.target, c.center, kStart + Duration::seconds(s)).position_m).norm());
      }
    std::printf("%s from %s, %.0f s nodes: worst %.2e m\n", std::string(toString(c.target)).c_str(),
                std::string(toString(c.center)).c_str(), c.step_s, worst);
    EXPECT_LT(worst, c.bound_m);
  }
}

}  // namespace lnss
