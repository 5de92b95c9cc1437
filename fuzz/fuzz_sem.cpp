// libFuzzer target: parseSem must either return records or throw lnss::InputError; the records
// it returns must evaluate to finite states. Anything else (crash, UB, other exception) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/gnss/almanac.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const lnss::gnss::AlmanacReadOptions options{
      .week_reference = lnss::Epoch::fromGpsWeekSeconds(2326, 0.0)};
  try {
    const auto records = lnss::gnss::parseSem(text, "fuzz.sem", options);
    for (const auto& r : records) {
      const auto s = lnss::gnss::almanacStateEcef(r, r.toa() + lnss::Duration::days(1.0));
      if (!std::isfinite(s.position_m.norm()) || !std::isfinite(s.velocity_mps.norm())) __builtin_trap();
    }
  } catch (const lnss::InputError&) {
  }
  return 0;
}
