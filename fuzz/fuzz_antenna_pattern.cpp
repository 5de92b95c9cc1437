// libFuzzer target: parsePattern (1-D tables and 2-D grids) must return a pattern or throw
// lnss::InputError; a returned pattern must give finite gains everywhere on the sphere.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/link/antenna.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::unique_ptr<lnss::link::AntennaPattern> p;
  try {
    p = lnss::link::parsePattern(text, "fuzz.csv");
  } catch (const lnss::InputError&) {
    return 0;
  }
  for (double t = 0.0; t <= 3.2; t += 0.1)
    for (double a = -7.0; a <= 7.0; a += 0.7)
      if (!std::isfinite(p->gain_dbi(t, a))) std::abort();
  return 0;
}
