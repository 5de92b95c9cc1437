// libFuzzer: PDS3 label text -> parsePds3Label -> demLayout; a small valid layout is filled with
// heights derived from the input and meshed (bilinear sampling, pole caps, seam; for a polar
// stereographic cap, over the reference sphere through surfaceToMesh). Only lnss::Error may
// escape the library, and it is caught here.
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
      dem.offset_m = l.offset_m;
      dem.projection = l.projection;
      dem.polar = l.polar;
      dem.heights_m.resize(static_cast<std::size_t>(l.lines) * l.samples);
      for (std::size_t i = 0; i < dem.heights_m.size(); ++i) {
        dem.heights_m[i] = static_cast<float>(l.scale_m * (size > 0 ? data[i % size] * 37 : 0));
      }
      (void)dem.radiusAt_m(0.3, -7.0);
      (void)dem.covers(-1.5, 2.0);
      if (l.projection == lnss::shapes::DemProjection::SimpleCylindrical) {
        (void)lnss::shapes::demToMesh(dem, 1);
      } else if (l.polar.map_scale_m >= 1000.0 && l.polar.map_scale_m < 1e5 && l.offset_m > 1e5 &&
                 l.polar.sphere_radius_m > 1e5 && l.polar.sphere_radius_m < 1e7) {
        // Bounded so that the mesh stays small: at most ~64 px of >= 1 km on a Moon-sized sphere.
        (void)lnss::shapes::surfaceToMesh(lnss::shapes::DemSurface::of({dem}), 1);
      }
    }
  } catch (const lnss::Error&) {
  }
  return 0;
}
