// libFuzzer target: parseOem must return a file or throw lnss::InputError. What parses must
// (a) turn into a Trajectory or throw InputError, (b) interpolate inside its span or throw
// CoverageError, and (c) format back into text that parses to the same data (or be refused with
// InputError by the writer's self-check, e.g. epochs closer than the written resolution).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/orbit/oem.hpp"
#include "oem_round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lnss::orbit::OemFile file;
  try {
    file = lnss::orbit::parseOem(text, "fuzz.oem");
  } catch (const lnss::InputError&) {
    return 0;
  }
  for (const auto& seg : file.segments) {
    try {
      const lnss::orbit::Trajectory traj = seg.trajectory();
      const auto [first, last] = traj.span();
      for (double f : {0.0, 0.37, 1.0}) {
        try {
          (void)traj.state(first + (last - first) * f);
          (void)traj.acceleration(first + (last - first) * f);
        } catch (const lnss::CoverageError&) {
        }
      }
    } catch (const lnss::InputError&) {
    }
  }
  try {
    const lnss::orbit::OemFile back = lnss::orbit::parseOem(lnss::orbit::formatOem(file), "again");
    abortUnlessSameStates(file, back);
  } catch (const lnss::InputError&) {
  }
  return 0;
}
