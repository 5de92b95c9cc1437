// Metrics: lunar UERE (the paper's eq. 1) and the chi-square machinery of the consistency tests.
#include <gtest/gtest.h>

#include <cmath>

#include "lnss/timing/metrics.hpp"

using namespace lnss::timing;

TEST(LunarUere, PaperFormulaWithDesignMdBudget) {
  // Oracle: DESIGN.md, sqrt(s_clk^2 + 0.15^2 + 3^2 + 0.1^2), evaluated by hand.
  EXPECT_NEAR(lunarUere_m(0.0), std::sqrt(9.0325), 1e-14);
  EXPECT_NEAR(lunarUere_m(12.0), std::sqrt(144.0 + 9.0325), 1e-13);
  // The paper's LLO + CSAC at m = 1 reads 18.4 m: s_clk = sqrt(18.4^2 - 9.0325) = 18.15 m.
  EXPECT_NEAR(lunarUere_m(18.153), 18.4, 1e-3);
}

TEST(ChiSquare, QuantilesMatchPublishedTables) {
  // Oracle: NIST/SEMATECH e-Handbook of Statistical Methods, table 1.3.6.7.4 (3 decimals).
  EXPECT_NEAR(chiSquareQuantile(0.975, 10), 20.483, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.025, 10), 3.247, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.95, 2), 5.991, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.99, 100), 135.807, 1e-3);
  EXPECT_NEAR(chiSquareQuantile(0.01, 100), 70.065, 1e-3);
  // chi2 with 2 dof is exponential: quantile = -2 ln(1 - p), closed form.
  EXPECT_NEAR(chiSquareQuantile(0.5, 2), -2 * std::log(0.5), 1e-10);
  EXPECT_NEAR(normalQuantile(0.975), 1.959963984540054, 1e-12);
}
