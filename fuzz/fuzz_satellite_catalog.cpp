// libFuzzer: the PRN/SVN/block catalogue parser must accept or throw InputError.
#include <cstdint>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/gnss/satellite_catalog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)lnss::gnss::parseSatelliteCatalog(text, "fuzz.txt");
  } catch (const lnss::InputError&) {
  }
  return 0;
}
