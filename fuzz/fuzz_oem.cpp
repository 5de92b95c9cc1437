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
    if (back.segments.size() != file.segments.size()) std::abort();
    for (std::size_t s = 0; s < back.segments.size(); ++s) {
      const auto& a = file.segments[s].lines;
      const auto& b = back.segments[s].lines;
      if (a.size() != b.size()) std::abort();
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].pv.position_m != b[i].pv.position_m || a[i].pv.velocity_mps != b[i].pv.velocity_mps) {
          std::abort();  // the bit-identical round trip is broken
        }
      }
    }
  } catch (const lnss::InputError&) {
  }
  return 0;
}
