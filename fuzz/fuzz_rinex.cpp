// libFuzzer target: parseRinexNav must return records or throw lnss::InputError; the selected
// records evaluate without any other exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/gnss/rinex_nav.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto nav = lnss::gnss::parseRinexNav(text, "fuzz.rnx");
    const lnss::gnss::BroadcastConstellation gps(nav.ephemerides, {.healthy_only = false});
    for (const auto& e : nav.ephemerides) {
      (void)gps.stateEcef(e.prn, e.orbit.toe() + lnss::Duration::hours(1.0));
      (void)lnss::gnss::svClockOffset_s(e, e.toc, true);
    }
  } catch (const lnss::InputError&) {
  }
  return 0;
}
