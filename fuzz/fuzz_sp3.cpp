// libFuzzer target: parseSp3 must return a file or throw lnss::InputError; a table built from
// that file answers inside its span or throws CoverageError, never anything else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/gnss/sp3.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lnss::gnss::Sp3File file = lnss::gnss::parseSp3(text, "fuzz.sp3");
    const lnss::gnss::Sp3Table table(file);
    for (const auto& sat : table.satellites()) {
      const auto [first, last] = table.span(sat);
      for (double f : {0.0, 0.37, 1.0}) {
        try {
          (void)table.stateEcef(sat, first + (last - first) * f);
        } catch (const lnss::CoverageError&) {
        }
      }
    }
  } catch (const lnss::InputError&) {
  }
  return 0;
}
