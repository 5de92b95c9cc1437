// lnss/render/font.hpp — text through FreeType (anti-aliased glyph coverage blended into an Image).
//
// Font search (findFont): the LNSS_FONT environment variable if set (it must exist), else
// DejaVu Sans from fonts-dejavu-core (/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf), else the
// same file under /usr/local/share/fonts and ~/.local/share/fonts. Nothing found: InputError
// (field "font"), which the CLI turns into exit code 2. Text is UTF-8.
//
//   Font font(findFont());
//   font.draw(img, 20, 40, "ELFO  9750.5 km", 18, Rgba{1, 1, 1, 1});
#pragma once

#include <filesystem>
#include <memory>
#include <string_view>

#include "lnss/render/image.hpp"

namespace lnss::render {

std::filesystem::path findFont();

class Font {
 public:
  explicit Font(const std::filesystem::path& file);  //!< InputError if FreeType cannot load it
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  //! Advance width of `text` at `size_px` [pixels].
  int width(std::string_view text, int size_px) const;
  //! Draws `text` with its baseline at y, starting at x; returns the pen x after it.
  int draw(Image& img, int x, int y, std::string_view text, int size_px, Rgba colour) const;
  //! Same, with a dark halo so labels stay readable over bright textures and lines.
  int drawOutlined(Image& img, int x, int y, std::string_view text, int size_px, Rgba colour) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lnss::render
