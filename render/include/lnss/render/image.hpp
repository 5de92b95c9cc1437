// lnss/render/image.hpp — an RGBA8 picture, colours, PNG encode/decode and texture maps.
//
// Conventions: rows top to bottom, 4 bytes per pixel, straight (not premultiplied) alpha.
// PNG through libpng (encodePng returns the bytes so the caller can write them atomically);
// texture maps (JPEG or PNG) through stb_image, as equirectangular maps: longitude -180..+180
// deg from left to right (0 deg in the middle), latitude +90 deg on the top row.
//
//   Image img(160, 120, Rgba{0, 0, 0, 1});
//   std::string png = encodePng(img);
//   Texture earth = loadTexture("/usr/share/xplanet/images/earth.jpg");  // InputError if absent
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lnss::render {

//! A colour, components in [0, 1].
struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  //!< width * height * 4, rows top to bottom

  Image() = default;
  Image(int w, int h, Rgba fill = {0, 0, 0, 1});
  std::uint8_t* at(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
  }
  //! Blends `c` over the pixel with coverage `alpha` (times c.a); outside pixels are ignored.
  void blend(int x, int y, Rgba c, float alpha = 1.0f);
  //! Fills [x0, x1) x [y0, y1), blended.
  void fillRect(int x0, int y0, int x1, int y1, Rgba c);
};

//! PNG bytes (8-bit RGBA, no interlace).
std::string encodePng(const Image& img);
//! Decodes PNG bytes (any colour type, converted to RGBA8); InputError (`name`) if invalid.
Image decodePng(std::string_view bytes, const std::string& name = "png");
//! Reads a PNG file; InputError naming the file if it is missing or invalid.
Image readPng(const std::filesystem::path& path);

//! An equirectangular body map, RGB8 (grey maps are expanded).
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  std::string source;  //!< the file it came from
};
//! Loads a JPEG/PNG map; InputError (file, field "texture") if missing or undecodable.
Texture loadTexture(const std::filesystem::path& path);
//! Decodes JPEG/PNG bytes into a map; InputError (`name`, field "texture") if undecodable.
Texture decodeTexture(std::string_view bytes, const std::string& name);

}  // namespace lnss::render
