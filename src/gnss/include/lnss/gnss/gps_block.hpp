// lnss/gnss/gps_block.hpp — the GPS satellite block, the one type from the satellite catalogue
// to the measurement schedule.
//
// Concept: a GPS satellite's block (IIA, IIR, IIR-M, IIF, III) sets its transmit antenna and
// power in the link budget. The catalogue (satellite_catalog.hpp) and the almanacs name it,
// the link budget indexes its transmitters by it, visibility writes it and the schedule reader
// reads it back: always this enum, written and read with the one toString / parseGpsBlock pair.
//
//   GpsBlock b = parseGpsBlock("IIR-M").value();    // GpsBlock::IIRM
//   std::string_view name = toString(b);            // "IIR-M"
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace lnss::gnss {

enum class GpsBlock : std::uint8_t { IIA, IIR, IIRM, IIF, III, Unknown };

//! "IIA", "IIR", "IIR-M", "IIF", "III", "unknown".
constexpr std::string_view toString(GpsBlock block) {
  switch (block) {
    case GpsBlock::IIA: return "IIA";
    case GpsBlock::IIR: return "IIR";
    case GpsBlock::IIRM: return "IIR-M";
    case GpsBlock::IIF: return "IIF";
    case GpsBlock::III: return "III";
    case GpsBlock::Unknown: return "unknown";
  }
  return "unknown";
}

//! The block named exactly as toString() names it ("IIA" .. "III", case-sensitive); nullopt
//! for anything else, "unknown" included.
constexpr std::optional<GpsBlock> parseGpsBlock(std::string_view name) {
  for (GpsBlock b : {GpsBlock::IIA, GpsBlock::IIR, GpsBlock::IIRM, GpsBlock::IIF, GpsBlock::III})
    if (name == toString(b)) return b;
  return std::nullopt;
}

//! The blocks of the constellation the toolkit models, in launch order: the link budget has a
//! transmit model for each (link::GpsTransmitters, in this order) and lnss-schedule/1 lists
//! exactly these.
inline constexpr std::array<GpsBlock, 4> kModelledGpsBlocks{GpsBlock::IIR, GpsBlock::IIRM, GpsBlock::IIF,
                                                           GpsBlock::III};

//! True for the blocks of kModelledGpsBlocks.
constexpr bool isModelled(GpsBlock block) {
  for (GpsBlock b : kModelledGpsBlocks)
    if (b == block) return true;
  return false;
}

}  // namespace lnss::gnss
