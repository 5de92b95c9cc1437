// libFuzzer target: the XML form of the CCSDS OEM (CCSDS 505.0-B, libxml2 then the KVN grammar).
// parseOem must return a file or throw lnss::InputError; what parses must format back into XML
// that parses to the same states (or be refused by the writer's self-check with InputError).
// Inputs that do not start with '<' are the KVN target's (fuzz_oem) and are skipped here.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/orbit/oem.hpp"
#include "oem_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || text[first] != '<') return 0;
  lnss::orbit::OemFile file;
  try {
    file = lnss::orbit::parseOem(text, "fuzz.xml");
  } catch (const lnss::InputError&) {
    return 0;
  }
  try {
    lnss::orbit::OemWriteOptions xml;
    xml.format = lnss::orbit::OemFormat::Xml;
    const lnss::orbit::OemFile back = lnss::orbit::parseOem(lnss::orbit::formatOem(file, xml), "again.xml");
    abortUnlessSameStates(file, back);
  } catch (const lnss::InputError&) {
  }
  return 0;
}
