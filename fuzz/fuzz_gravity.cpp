// libFuzzer target for the gravity-field readers (GMAT .cof, ICGEM .gfc, headerless .grv).
//
// Input byte 0 selects the reader (mod 3: cof, gfc, grv); the rest is the file text. A field
// that parses is truncated to degree <= 4 and evaluated at one point, which must be finite
// (the readers promise finite coefficients and positive GM and radius). The only acceptable
// failure is lnss::InputError; anything else (another exception, a crash, UB, a hang or an
// allocation beyond the degree cap) is a bug.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/orbit/gravity_field.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    lnss::orbit::GravityField f;
    if (mode == 0) f = lnss::orbit::parseCof(text, "fuzz.cof");
    else if (mode == 1) f = lnss::orbit::parseGfc(text, "fuzz.gfc");
    else f = lnss::orbit::parseGrv(text, "fuzz.grv", 4.9e12, 1.738e6);
    const int n = f.degree < 4 ? f.degree : 4;
    const lnss::orbit::SphericalHarmonics sh(f.truncated(n, f.order < n ? f.order : n));
    const Eigen::Vector3d a = sh.acceleration(Eigen::Vector3d(1.9e6, -0.4e6, 0.7e6));
    if (!a.allFinite()) __builtin_trap();
  } catch (const lnss::InputError&) {
  }
  return 0;
}
