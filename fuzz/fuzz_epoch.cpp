// libFuzzer: Epoch::parse must accept or throw InputError, never crash; accepted epochs
// must round-trip through their own ISO 8601 text to within the printed precision.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/time/epoch.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const lnss::Epoch e = lnss::Epoch::parse(text, lnss::TimeScale::UTC);
    for (lnss::TimeScale s : {lnss::TimeScale::UTC, lnss::TimeScale::TDB, lnss::TimeScale::GPST}) {
      const std::string iso = e.toIso8601(s, 9);
      const lnss::Epoch back = lnss::Epoch::parse(iso, s);
      if (std::abs((back - e).toSeconds()) > 1e-6) std::abort();
    }
  } catch (const lnss::InputError&) {
  }
  return 0;
}
