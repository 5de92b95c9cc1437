#include "lnss/render/font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <cstdlib>
#include <vector>

#include "lnss/core/error.hpp"

namespace lnss::render {

namespace fs = std::filesystem;

fs::path findFont() {
  if (const char* env = std::getenv("LNSS_FONT"); env && *env) {
    if (!fs::is_regular_file(env))
      throw InputError(env, 0, "font", "a TrueType/OpenType font file (LNSS_FONT)", "no such file");
    return env;
  }
  std::vector<fs::path> candidates = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                      "/usr/local/share/fonts/DejaVuSans.ttf",
                                      "/usr/local/share/fonts/truetype/dejavu/DejaVuSans.ttf"};
  if (const char* home = std::getenv("HOME"))
    candidates.push_back(fs::path(home) / ".local/share/fonts/DejaVuSans.ttf");
  for (const auto& p : candidates)
    if (fs::is_regular_file(p)) return p;
  throw InputError("DejaVuSans.ttf", 0, "font",
                   "DejaVu Sans (Debian package fonts-dejavu-core) or a font file in LNSS_FONT",
                   "searched /usr/share/fonts/truetype/dejavu, /usr/local/share/fonts, ~/.local/share/fonts");
}

struct Font::Impl {
  FT_Library lib = nullptr;
  FT_Face face = nullptr;
  int size_px = 0;
  void setSize(int px) {
    if (px != size_px) {
      FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
      size_px = px;
    }
  }
};

namespace {
// Minimal UTF-8 decoder (1-4 byte sequences; a bad byte becomes U+FFFD).
std::vector<char32_t> decodeUtf8(std::string_view s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) {
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t cp = n == 1 ? c : c & (0x7F >> n);
    for (int k = 1; k < n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += n;
  }
  return out;
}
}  // namespace

Font::Font(const fs::path& file) : impl_(std::make_unique<Impl>()) {
  if (FT_Init_FreeType(&impl_->lib)) throw Error("FreeType: initialisation failed");
  if (FT_New_Face(impl_->lib, file.c_str(), 0, &impl_->face)) {
    FT_Done_FreeType(impl_->lib);
    impl_->lib = nullptr;
    throw InputError(file.string(), 0, "font", "a font FreeType can read");
  }
}

Font::~Font() {
  if (impl_->face) FT_Done_Face(impl_->face);
  if (impl_->lib) FT_Done_FreeType(impl_->lib);
}

namespace {
// Lays out `text` glyph by glyph (kerning from the font's kern table) and calls
// each(glyph slot, pen x in 26.6 pixels) after loading every glyph; returns the final pen.
template <class Each>
long layout(FT_Face f, std::string_view text, long pen, FT_Int32 load_flags, Each each) {
  FT_UInt prev = 0;
  for (char32_t cp : decodeUtf8(text)) {
    const FT_UInt gi = FT_Get_Char_Index(f, cp);
    if (prev && gi && FT_HAS_KERNING(f)) {
      FT_Vector k;
      FT_Get_Kerning(f, prev, gi, FT_KERNING_DEFAULT, &k);
      pen += k.x;
    }
    prev = gi;
    if (FT_Load_Glyph(f, gi, load_flags) != 0) continue;
    each(f->glyph, pen);
    pen += f->glyph->advance.x;
  }
  return pen;
}
}  // namespace

int Font::width(std::string_view text, int size_px) const {
  impl_->setSize(size_px);
  return static_cast<int>(layout(impl_->face, text, 0, FT_LOAD_DEFAULT, [](FT_GlyphSlot, long) {}) >> 6);
}

int Font::draw(Image& img, int x, int y, std::string_view text, int size_px, Rgba colour) const {
  impl_->setSize(size_px);
  const long end = layout(impl_->face, text, static_cast<long>(x) << 6, FT_LOAD_RENDER, [&](FT_GlyphSlot g, long pen) {
    const FT_Bitmap& bm = g->bitmap;
    const int ox = static_cast<int>(pen >> 6) + g->bitmap_left;
    const int oy = y - g->bitmap_top;
    for (unsigned r = 0; r < bm.rows; ++r)
      for (unsigned c = 0; c < bm.width; ++c) {
        const std::uint8_t cov = bm.buffer[r * static_cast<unsigned>(bm.pitch) + c];
        if (cov) img.blend(ox + static_cast<int>(c), oy + static_cast<int>(r), colour, cov / 255.0f);
      }
  });
  return static_cast<int>(end >> 6);
}

int Font::drawOutlined(Image& img, int x, int y, std::string_view text, int size_px, Rgba colour) const {
  const Rgba halo{0.0f, 0.0f, 0.0f, 0.55f * colour.a};
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if (dx || dy) draw(img, x + dx, y + dy, text, size_px, halo);
  return draw(img, x, y, text, size_px, colour);
}

}  // namespace lnss::render
