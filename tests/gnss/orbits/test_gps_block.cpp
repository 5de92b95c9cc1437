// gnss::GpsBlock's one name pair (lnss/gnss/gps_block.hpp). Oracle: the spellings of
// lnss-schedule/1 (docs/schedule-format.md) and scenes/antennas/gps_l1_blocks.toml.
#include <gtest/gtest.h>

#include "lnss/gnss/gps_block.hpp"
#include "lnss/gnss/satellite_catalog.hpp"

using namespace lnss::gnss;

TEST(GpsBlock, ToStringAndParseRoundTrip) {
  for (GpsBlock b : {GpsBlock::IIA, GpsBlock::IIR, GpsBlock::IIRM, GpsBlock::IIF, GpsBlock::III})
    EXPECT_EQ(parseGpsBlock(toString(b)), b) << toString(b);
  EXPECT_EQ(toString(GpsBlock::IIRM), "IIR-M");
  // Only the exact names: no catalogue spellings ("IIRM"), no case folding, not "unknown".
  for (const char* bad : {"IIRM", "iir", "IIR ", "", "unknown", "IV"}) EXPECT_FALSE(parseGpsBlock(bad)) << bad;
}

TEST(GpsBlock, ModelledBlocksAreIirToIiiInLaunchOrder) {
  ASSERT_EQ(kModelledGpsBlocks.size(), 4u);
  EXPECT_EQ(kModelledGpsBlocks[0], GpsBlock::IIR);
  EXPECT_EQ(kModelledGpsBlocks[1], GpsBlock::IIRM);
  EXPECT_EQ(kModelledGpsBlocks[2], GpsBlock::IIF);
  EXPECT_EQ(kModelledGpsBlocks[3], GpsBlock::III);
  EXPECT_FALSE(isModelled(GpsBlock::IIA));
  EXPECT_FALSE(isModelled(GpsBlock::Unknown));
  // The SEM configuration codes map onto the same enum.
  EXPECT_EQ(blockFromSemConfig(10), GpsBlock::IIRM);
}
