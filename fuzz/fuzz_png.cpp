// libFuzzer: arbitrary bytes through the picture decoders of lnss::render: decodePng (libpng,
// tests' reference pictures) and decodeTexture (stb_image, the JPEG/PNG body maps). Only
// lnss::Error may escape, and it is caught here.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lnss/core/error.hpp"
#include "lnss/render/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const lnss::render::Image img = lnss::render::decodePng(bytes, "fuzz.png");
    (void)lnss::render::encodePng(img);
  } catch (const lnss::Error&) {
  }
  try {
    (void)lnss::render::decodeTexture(bytes, "fuzz.jpg");
  } catch (const lnss::Error&) {
  }
  return 0;
}
