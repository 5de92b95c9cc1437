// libFuzzer target: parseGpsTransmitters (the lnss-gps-antennas/1 TOML block model) must return
// four transmitters or throw lnss::InputError; their gains must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/link/link_budget.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const lnss::link::GpsTransmitters tx = lnss::link::parseGpsTransmitters(text, "fuzz.toml");
    for (const auto& b : tx.blocks)
      for (double t = 0.0; t <= 3.2; t += 0.2)
        if (!b.pattern || !std::isfinite(b.pattern->gain_dbi(t, 0.0)) || !std::isfinite(b.tx_power_dbw)) std::abort();
  } catch (const lnss::InputError&) {
  }
  return 0;
}
