// Shared by the OEM fuzz targets: a written-back file must hold the same states, bit for bit.
#pragma once

#include <cstdlib>

#include "lnss/orbit/oem.hpp"

inline void abortUnlessSameStates(const lnss::orbit::OemFile& a, const lnss::orbit::OemFile& b) {
  if (a.segments.size() != b.segments.size()) std::abort();
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    const auto& x = a.segments[s].lines;
    const auto& y = b.segments[s].lines;
    if (x.size() != y.size()) std::abort();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].pv.position_m != y[i].pv.position_m || x[i].pv.velocity_mps != y[i].pv.velocity_mps) {
        std::abort();  // the bit-identical round trip is broken
      }
    }
  }
}
