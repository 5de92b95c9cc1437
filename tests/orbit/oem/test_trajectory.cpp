// Trajectory: interpolation measured against closed-form two-body motion, polynomial
// reproduction, coverage and construction errors.
//
// Oracle for the error study: lnss::orbit::propagateTwoBody (closed form through Kepler's
// equation, |dE| < 1e-15 rad, i.e. < 1e-8 m at these radii), itself checked against poliastro in
// test_twobody_poliastro.cpp. The nodes are exact two-body states, so every difference is the
// interpolation error alone. Queries: 10 points per node interval over one full orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "lnss/core/constants.hpp"
#include "lnss/core/error.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"
#include "lnss/orbit/state_provider.hpp"
#include "lnss/orbit/trajectory.hpp"

namespace lnss::orbit {
namespace {

using units::kDegree;
using units::kKilometre;

const Epoch kT0 = Epoch::parse("2025-11-09T00:00:00", TimeScale::TDB);

// The study's orbits about the Moon (ELFO: fast perilune passage, the hardest case).
const KeplerElements kElfo{9750.5 * kKilometre, 0.7, 63.5 * kDegree, 0.0, 90.0 * kDegree, units::kPi};
const KeplerElements kLlo{1837.4 * kKilometre, 0.0, 90.0 * kDegree, 0.0, 0.0, 0.0};

double period_s(const KeplerElements& k) {
  return units::kTwoPi * std::sqrt(std::pow(k.semi_major_axis_m, 3) / constants::kMoonGm_m3ps2);
}

Eigen::Vector3d twoBodyAcceleration(const Eigen::Vector3d& r_m) {
  return -constants::kMoonGm_m3ps2 * r_m / std::pow(r_m.norm(), 3);
}

Trajectory sampled(const KeplerElements& k, double step_s, double span_s, bool with_acc,
                   InterpolationSettings settings = {}) {
  const PosVel rv0 = keplerToCartesian(k, constants::kMoonGm_m3ps2);
  std::vector<Trajectory::Node> nodes;
  const auto n = static_cast<std::int64_t>(std::ceil(span_s / step_s));
  for (std::int64_t i = 0; i <= n; ++i) {
    const double dt_s = static_cast<double>(i) * step_s;
    Trajectory::Node node{kT0 + Duration::seconds(dt_s), propagateTwoBody(rv0, constants::kMoonGm_m3ps2, dt_s),
                          std::nullopt};
    if (with_acc) node.acceleration_mps2 = twoBodyAcceleration(node.pv.position_m);
    nodes.push_back(node);
  }
  return Trajectory(FrameId::MoonInertial, std::move(nodes), settings, "two-body samples");
}

struct MaxError {
  double position_m = 0.0;
  double velocity_mps = 0.0;
};

MaxError measure(const KeplerElements& k, const Trajectory& traj, double step_s) {
  const PosVel rv0 = keplerToCartesian(k, constants::kMoonGm_m3ps2);
  MaxError e;
  const auto [t0, t1] = traj.span();
  const double span_s = (t1 - t0).toSeconds();
  const auto intervals = static_cast<std::int64_t>(std::llround(span_s / step_s));
  for (std::int64_t i = 0; i < intervals; ++i) {
    for (int j = 0; j < 10; ++j) {
      const double dt_s = (static_cast<double>(i) + (j + 0.5) / 10.0) * step_s;
      const PosVel truth = propagateTwoBody(rv0, constants::kMoonGm_m3ps2, dt_s);
      const PosVel got = traj.state(kT0 + Duration::seconds(dt_s));
      e.position_m = std::max(e.position_m, (got.position_m - truth.position_m).norm());
      e.velocity_mps = std::max(e.velocity_mps, (got.velocity_mps - truth.velocity_mps).norm());
    }
  }
  return e;
}

struct Case {
  const char* method;
  bool with_acc;
  InterpolationSettings settings;
};

const Case kCases[] = {
    {"Hermite cubic (pos+vel)", false, {InterpolationMethod::Hermite, 7}},
    {"Hermite quintic (+acc)", true, {InterpolationMethod::Hermite, 7}},
    {"Lagrange degree 7 (8 pts)", false, {InterpolationMethod::Lagrange, 7}},
};
constexpr double kSteps_s[] = {60.0, 300.0, 600.0};

// Measures every method and spacing over one period; prints the table; returns [case][step].
std::vector<std::vector<MaxError>> study(const char* name, const KeplerElements& k) {
  const double span_s = period_s(k);
  std::vector<std::vector<MaxError>> out;
  std::printf("\n%s (a = %.1f km, e = %.1f, period %.0f s): max interpolation error over one orbit\n",
              name, k.semi_major_axis_m / kKilometre, k.eccentricity, span_s);
  std::printf("  %-27s %8s %14s %14s\n", "method", "step[s]", "max|dr| [m]", "max|dv| [m/s]");
  for (const Case& c : kCases) {
    out.emplace_back();
    for (double step_s : kSteps_s) {
      const Trajectory traj = sampled(k, step_s, span_s, c.with_acc, c.settings);
      const MaxError e = measure(k, traj, step_s);
      std::printf("  %-27s %8.0f %14.3e %14.3e\n", c.method, step_s, e.position_m, e.velocity_mps);
      out.back().push_back(e);
    }
  }
  return out;
}

// Bounds: the measured values (this test prints them; see the README table) rounded up by a
// factor ~2. The study is deterministic (closed-form truth, no random input), so the margin only
// absorbs libm / compiler differences in the last bits and the rounding noise floor (~1e-8 m,
// ~1e-11 m/s) where the high-order methods reach it at 60 s. The convergence checks below make
// the bounds meaningful: cubic Hermite must lose ~h^4 (5^4 = 625 from 300 s to 60 s).
TEST(TrajectoryInterpolation, ElfoVsClosedFormTwoBody) {
  const auto e = study("ELFO", kElfo);
  // [case][step]: bounds on position [m] and velocity [m/s] for 60, 300, 600 s.
  // Measured (m):   cubic 1.2e-2 / 7.1 / 110, quintic 8.6e-7 / 1.3e-2 / 0.80,
  //                 Lagrange-7 8.8e-7 / 0.28 / 42;
  // measured (m/s): cubic 5.9e-4 / 7.3e-2 / 0.56, quintic 5.0e-8 / 1.5e-4 / 4.7e-3,
  //                 Lagrange-7 2.6e-9 / 7.9e-4 / 0.11.
  const double pos_bound_m[3][3] = {{2.5e-2, 15.0, 250.0}, {2e-6, 3e-2, 2.0}, {2e-6, 0.6, 100.0}};
  const double vel_bound_mps[3][3] = {{1.2e-3, 0.15, 1.2}, {1e-7, 3e-4, 1e-2}, {6e-9, 2e-3, 0.25}};
  for (int c = 0; c < 3; ++c) {
    for (int s = 0; s < 3; ++s) {
      EXPECT_LT(e[c][s].position_m, pos_bound_m[c][s]) << kCases[c].method << " step " << kSteps_s[s];
      EXPECT_LT(e[c][s].velocity_mps, vel_bound_mps[c][s]) << kCases[c].method << " step " << kSteps_s[s];
    }
  }
  EXPECT_GT(e[0][1].position_m / e[0][0].position_m, 300.0);  // O(h^4): 625 expected
}

TEST(TrajectoryInterpolation, LloVsClosedFormTwoBody) {
  const auto e = study("LLO", kLlo);
  // Measured (m):   cubic 3.8e-2 / 24 / 380, quintic 8.9e-7 / 1.4e-2 / 0.89,
  //                 Lagrange-7 1.9e-6 / 0.73 / 175;
  // measured (m/s): cubic 1.9e-3 / 0.24 / 1.9, quintic 5.2e-8 / 1.6e-4 / 5.1e-3,
  //                 Lagrange-7 1.7e-9 / 6.4e-4 / 0.16.
  const double pos_bound_m[3][3] = {{8e-2, 50.0, 800.0}, {2e-6, 3e-2, 2.0}, {4e-6, 1.5, 350.0}};
  const double vel_bound_mps[3][3] = {{4e-3, 0.5, 4.0}, {1.1e-7, 3.5e-4, 1.1e-2}, {4e-9, 1.3e-3, 0.35}};
  for (int c = 0; c < 3; ++c) {
    for (int s = 0; s < 3; ++s) {
      EXPECT_LT(e[c][s].position_m, pos_bound_m[c][s]) << kCases[c].method << " step " << kSteps_s[s];
      EXPECT_LT(e[c][s].velocity_mps, vel_bound_mps[c][s]) << kCases[c].method << " step " << kSteps_s[s];
    }
  }
  EXPECT_GT(e[0][1].position_m / e[0][0].position_m, 300.0);
}

// Oracle: polynomial reproduction. Cubic Hermite is exact for cubic motion, quintic Hermite for
// quintic motion, Lagrange of degree d for degree-d motion (to rounding: positions up to 2e8 m
// here, so ~1e-7 m and ~1e-9 m/s of noise; bounds 1e-6 m and 1e-8 m/s).
Eigen::Vector3d poly(double t, int degree, int deriv) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int p = deriv; p <= degree; ++p) {
    double c = 1.0;
    for (int q = 0; q < deriv; ++q) c *= (p - q);
    const double tp = c * std::pow(t / 1000.0, p - deriv) / std::pow(1000.0, deriv);
    out += tp * Eigen::Vector3d(1e6 * (p + 1), -2e6 / (p + 1), 5e5 * (p % 2 ? 1 : -1));
  }
  return out;
}

TEST(TrajectoryInterpolation, ReproducesPolynomialsOfItsDegree) {
  for (const auto& [settings, degree, acc] :
       {std::tuple{InterpolationSettings{InterpolationMethod::Hermite, 7}, 3, false},
        std::tuple{InterpolationSettings{InterpolationMethod::Hermite, 7}, 5, true},
        std::tuple{InterpolationSettings{InterpolationMethod::Lagrange, 4}, 4, false}}) {
    std::vector<Trajectory::Node> nodes;
    const double ts[] = {0.0, 250.0, 700.0, 900.0, 1600.0, 2000.0};  // uneven spacing
    for (double t : ts) {
      nodes.push_back({kT0 + Duration::seconds(t), {poly(t, degree, 0), poly(t, degree, 1)},
                       acc ? std::optional<Eigen::Vector3d>(poly(t, degree, 2)) : std::nullopt});
    }
    const Trajectory traj(FrameId::GCRF, nodes, settings);
    for (double t = 0.0; t <= 2000.0; t += 37.0) {
      const PosVel pv = traj.state(kT0 + Duration::seconds(t));
      EXPECT_LT((pv.position_m - poly(t, degree, 0)).norm(), 1e-6) << "degree " << degree << " t " << t;
      EXPECT_LT((pv.velocity_mps - poly(t, degree, 1)).norm(), 1e-8) << "degree " << degree << " t " << t;
    }
  }
}

TEST(Trajectory, ExactAtNodesAndCoverageErrorOutsideSpan) {
  const Trajectory traj = sampled(kLlo, 60.0, 3600.0, false);
  for (const auto& n : traj.nodes()) {
    const PosVel pv = traj.state(n.epoch);
    EXPECT_EQ(pv.position_m, n.pv.position_m);
    EXPECT_EQ(pv.velocity_mps, n.pv.velocity_mps);
  }
  const auto [t0, t1] = traj.span();
  EXPECT_EQ(t0, kT0);
  EXPECT_EQ(t1, kT0 + Duration::seconds(3600.0));
  EXPECT_THROW((void)traj.state(t0 - Duration::seconds(1e-6)), CoverageError);
  EXPECT_THROW((void)traj.state(t1 + Duration::seconds(1e-6)), CoverageError);
  // Usable through the StateProvider seam.
  const StateProvider& p = traj;
  EXPECT_EQ(p.frame(), FrameId::MoonInertial);
  EXPECT_EQ(p.state(t1).position_m, traj.nodes().back().pv.position_m);
}

// A uniform grid is indexed directly. Oracle: the same nodes plus one more at an irregular
// spacing (which forces the binary search): identical states, bit for bit, at every node, just
// before and after each node and between nodes, with and without accelerations.
TEST(Trajectory, UniformGridLookupEqualsTheSearch) {
  for (bool with_acc : {false, true}) {
    const Trajectory uni = sampled(kElfo, 60.0, 7200.0, with_acc);
    std::vector<Trajectory::Node> nodes = uni.nodes();
    Trajectory::Node extra = nodes.back();
    extra.epoch = extra.epoch + Duration::seconds(37.0);
    nodes.push_back(extra);
    const Trajectory irr(FrameId::MoonInertial, nodes, {}, "irregular");
    for (const auto& n : uni.nodes())
      for (const double dt : {-1e-9, 0.0, 1e-9, 17.3, 30.0}) {
        const Epoch t = n.epoch + Duration::seconds(dt);
        if (t < uni.span().first || t > uni.span().second) continue;
        const PosVel a = uni.state(t), b = irr.state(t);
        ASSERT_EQ(a.position_m, b.position_m) << dt;
        ASSERT_EQ(a.velocity_mps, b.velocity_mps) << dt;
      }
  }
}

TEST(Trajectory, ResampledKeepsSpanAndAccuracy) {
  // Oracle: closed-form two-body. Resampling a 60 s quintic table at 300 s adds at most the 60 s
  // quintic error (< 1e-6 m) to each new node, so the 300 s table must stay within its own bound.
  const Trajectory fine = sampled(kElfo, 60.0, period_s(kElfo), true);
  const Trajectory coarse = fine.resampled(Duration::seconds(300.0));
  EXPECT_EQ(coarse.span(), fine.span());
  EXPECT_TRUE(coarse.hasAccelerations());
  EXPECT_EQ(coarse.nodes()[1].epoch - coarse.nodes()[0].epoch, Duration::seconds(300.0));
  EXPECT_LT(measure(kElfo, coarse, 300.0).position_m, 2e-2);
  EXPECT_THROW((void)fine.resampled(Duration::seconds(0.0)), InputError);
}

TEST(Trajectory, RejectsBadTables) {
  const PosVel pv{Eigen::Vector3d(1.0, 2.0, 3.0), Eigen::Vector3d::Zero()};
  const Epoch t = kT0;
  auto nodes = [&](std::vector<double> ts) {
    std::vector<Trajectory::Node> out;
    for (double s : ts) out.push_back({t + Duration::seconds(s), pv, std::nullopt});
    return out;
  };
  try {
    Trajectory(FrameId::GCRF, nodes({0.0, 60.0, 60.0}));
    FAIL() << "duplicate epoch accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.field(), "epoch");
  }
  EXPECT_THROW(Trajectory(FrameId::GCRF, nodes({0.0})), InputError);
  EXPECT_THROW(Trajectory(FrameId::GCRF, nodes({0.0, 60.0, 120.0}),
                          {InterpolationMethod::Lagrange, 5}),
               InputError);
  auto mixed = nodes({0.0, 60.0});
  mixed[1].acceleration_mps2 = Eigen::Vector3d::Zero();
  EXPECT_THROW(Trajectory(FrameId::GCRF, mixed), InputError);
  auto nan = nodes({0.0, 60.0});
  nan[0].pv.position_m.x() = std::nan("");
  EXPECT_THROW(Trajectory(FrameId::GCRF, nan), InputError);
}

}  // namespace
}  // namespace lnss::orbit
