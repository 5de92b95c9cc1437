// libFuzzer target for the TLE reader and SGP4/SDP4.
//
// Input byte 0 selects the mode:
//   even: the remaining bytes are a whole TLE text (parseTleText);
//   odd:  the remaining bytes overwrite columns of a valid 3-line set (Vanguard 1) as
//         (column, character) pairs, and the checksums are then fixed, so that mutations get
//         past the checksum and reach the field parsers and the propagator.
// Every set that parses is propagated at a few times. The only acceptable failures are
// lnss::InputError from the reader and lnss::NumericalError from SGP4; anything else
// (another exception, a crash, UB, a hang) is a bug.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/gnss/sgp4.hpp"
#include "lnss/gnss/tle.hpp"

namespace {

void propagateAll(const std::vector<lnss::gnss::TleElements>& sets, double extra_min) {
  for (const lnss::gnss::TleElements& e : sets) {
    try {
      const lnss::gnss::Sgp4Propagator p(e);
      const double times[] = {0.0, -1440.0, 720.0, 10080.0, extra_min};
      for (double t : times) {
        try {
          const lnss::PosVel pv = p.propagateTeme(t);
          if (!pv.position_m.allFinite()) __builtin_trap();  // the propagator promises finite output
        } catch (const lnss::NumericalError&) {
        }
      }
    } catch (const lnss::NumericalError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  ++data;
  --size;
  // A bounded extra time from the input: |t| <= 1e6 min (resonance integration ~1400 steps).
  double extra_min = 0.0;
  if (size >= 4) {
    std::int32_t k = 0;
    std::memcpy(&k, data, 4);
    extra_min = static_cast<double>(k % 1000000);
  }
  std::vector<lnss::gnss::TleElements> sets;
  try {
    if ((mode & 1) == 0) {
      sets = lnss::gnss::parseTleText(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    } else {
      std::string l1 = "1     5U 58002B   20335.63240427 -.00000035  00000-0 -25591-4 0  9997";
      std::string l2 = "2     5  34.2471  76.3221 1846276  20.1893 346.2957 10.84867605223408";
      for (std::size_t i = 0; i + 1 < size; i += 2) {
        const std::size_t col = data[i] % 138;  // 0..68 line 1, 69..137 line 2
        const char c = static_cast<char>(data[i + 1]);
        (col < 69 ? l1[col] : l2[col - 69]) = c;
      }
      l1[68] = static_cast<char>('0' + lnss::gnss::tleChecksum(l1));
      l2[68] = static_cast<char>('0' + lnss::gnss::tleChecksum(l2));
      sets.push_back(lnss::gnss::parseTle(l1, l2, "0 FUZZ", "fuzz", 1));
    }
  } catch (const lnss::InputError&) {
    return 0;
  }
  propagateAll(sets, extra_min);
  return 0;
}
