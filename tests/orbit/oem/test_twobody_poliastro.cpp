// lnss two-body motion against an independent library: poliastro 0.17 (Farnocchia propagator),
// tests/data/twobody/*.csv made by scripts/fixtures/make_twobody_fixtures.py with the same GM
// (4902.800066 km^3/s^2). Rows every 6 h over 61 days for the ELFO, the LLO and a PCO-like orbit.
//
// Tolerance: both sides are closed-form two-body motion in double precision, so they differ
// only by rounding in Kepler's equation, the element rotations and (poliastro) astropy unit
// conversions. At t0 they agree to 7e-10 m. Over 61 days the difference grows with the phase
// (a relative error eps in n*t gives |dr| ~ eps * n * t * r): measured maxima (printed below,
// see tests/data/twobody/README.md) 1.1e-5 m / 3.7e-9 m/s (ELFO), 1.9e-6 m / 1.7e-9 m/s (LLO),
// 7.9e-6 m / 2.5e-9 m/s (PCO-like), i.e. ~7e-13 relative. The bounds 1e-4 m and 1e-7 m/s leave
// a factor ~10 (position) and ~30 (velocity) for libm differences, and still fail on any real
// model error: a GM mismatch of 1e-12 relative alone gives ~1e-5 m... 1e-4 m after 61 days, and
// the 4902.800066 vs 4902.8 km^3/s^2 confusion gives ~1 km.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lnss/core/constants.hpp"
#include "lnss/core/units.hpp"
#include "lnss/orbit/kepler.hpp"

namespace lnss::orbit {
namespace {

struct Fixture {
  KeplerElements elements{};
  std::vector<double> t_s;
  std::vector<PosVel> states;  // SI
};

double valueAfter(const std::string& line, const std::string& key) {
  const auto p = line.find(key + "=");
  EXPECT_NE(p, std::string::npos) << key;
  return std::stod(line.substr(p + key.size() + 1));
}

Fixture load(const std::string& name) {
  const std::string path = std::string(LNSS_TEST_DATA_DIR) + "/twobody/" + name + ".csv";
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  Fixture f;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# elements", 0) == 0) {
      f.elements = {valueAfter(line, "a_km") * units::kKilometre, valueAfter(line, "e"),
                    valueAfter(line, "i_deg") * units::kDegree, valueAfter(line, "raan_deg") * units::kDegree,
                    valueAfter(line, "argp_deg") * units::kDegree, valueAfter(line, "m0_deg") * units::kDegree};
      continue;
    }
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    EXPECT_EQ(v.size(), 7u);
    f.t_s.push_back(v[0]);
    f.states.push_back({Eigen::Vector3d(v[1], v[2], v[3]) * units::kKilometre,
                        Eigen::Vector3d(v[4], v[5], v[6]) * units::kKilometre});
  }
  return f;
}

void compare(const std::string& name, double pos_tol_m, double vel_tol_mps) {
  const Fixture f = load(name);
  ASSERT_EQ(f.states.size(), 245u);
  const PosVel rv0 = keplerToCartesian(f.elements, constants::kMoonGm_m3ps2);
  double max_r0_m = (rv0.position_m - f.states[0].position_m).norm();
  double max_dr_m = 0.0, max_dv_mps = 0.0;
  for (std::size_t k = 0; k < f.states.size(); ++k) {
    const PosVel got = propagateTwoBody(rv0, constants::kMoonGm_m3ps2, f.t_s[k]);
    max_dr_m = std::max(max_dr_m, (got.position_m - f.states[k].position_m).norm());
    max_dv_mps = std::max(max_dv_mps, (got.velocity_mps - f.states[k].velocity_mps).norm());
  }
  std::printf("%s vs poliastro: |dr(t0)| = %.3e m, max over 61 d |dr| = %.3e m, |dv| = %.3e m/s\n",
              name.c_str(), max_r0_m, max_dr_m, max_dv_mps);
  EXPECT_LT(max_r0_m, pos_tol_m);
  EXPECT_LT(max_dr_m, pos_tol_m);
  EXPECT_LT(max_dv_mps, vel_tol_mps);
}

TEST(TwoBodyVsPoliastro, Elfo61Days) { compare("elfo", 1e-4, 1e-7); }
TEST(TwoBodyVsPoliastro, Llo61Days) { compare("llo", 1e-4, 1e-7); }
TEST(TwoBodyVsPoliastro, PcoLike61Days) { compare("pco", 1e-4, 1e-7); }

}  // namespace
}  // namespace lnss::orbit
