// libFuzzer: PDS3 label text -> parsePds3Label -> demLayout; a small valid layout is filled with
// DN derived from the input and meshed (bilinear sampling, pole caps, seam). Only lnss::Error
// may escape the library, and it is caught here.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/shapes/dem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const lnss::shapes::Pds3Label label = lnss::shapes::parsePds3Label(text, "fuzz.lbl");
    (void)label.find("LINES", "IMAGE");
    const lnss::shapes::DemLayout l = lnss::shapes::demLayout(label, "fuzz.lbl");
    if (l.lines <= 64 && l.samples <= 64) {
      lnss::shapes::Dem dem;
      dem.name = "fuzz.img";
      dem.lines = l.lines;
      dem.samples = l.samples;
      dem.scale_m = l.scale_m;
      dem.offset_m = l.offset_m;
      dem.dn.resize(static_cast<std::size_t>(l.lines) * l.samples);
      for (std::size_t i = 0; i < dem.dn.size(); ++i) {
        dem.dn[i] = static_cast<std::int16_t>(size > 0 ? data[i % size] * 37 : 0);
      }
      (void)dem.radiusAt_m(0.3, -7.0);
      (void)lnss::shapes::demToMesh(dem, 1);
    }
  } catch (const lnss::Error&) {
  }
  return 0;
}
