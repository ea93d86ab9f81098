#include "io/plot/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

namespace trellis::plot {
namespace {

constexpr char32_t kReplacementCharacter = 0xFFFD;

// Decodes UTF-8; malformed bytes become U+FFFD rather than failing a whole figure over one label.
std::vector<char32_t> decode_utf8(std::string_view text) {
  std::vector<char32_t> out;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    char32_t code = lead;
    bool valid = true;
    if ((lead & 0xE0) == 0xC0) {
      extra = 1;
      code = lead & 0x1F;
    } else if ((lead & 0xF0) == 0xE0) {
      extra = 2;
      code = lead & 0x0F;
    } else if ((lead & 0xF8) == 0xF0) {
      extra = 3;
      code = lead & 0x07;
    } else if (lead >= 0x80) {
      valid = false;  // a continuation byte without a lead, or a byte UTF-8 never uses
    }
    valid = valid && i + extra < text.size();
    for (std::size_t k = 1; valid && k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    if (valid) {
      out.push_back(code);
      i += extra + 1;
    } else {
      out.push_back(kReplacementCharacter);
      ++i;
    }
  }
  return out;
}

struct Glyph {
  GrayBitmap bitmap;
  int left = 0;        // bitmap offset from the pen position
  int top = 0;         // rows from the top of the bitmap up to the baseline
  FT_Pos advance = 0;  // 26.6 fixed point
};

}  // namespace

struct TextRenderer::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::string path;
  int current_size = 0;
  std::map<std::pair<int, FT_UInt>, Glyph> glyphs;

  void use_size(int size_px) {
    if (size_px == current_size) return;
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(size_px)) != 0) {
      throw std::runtime_error("font '" + path + "' cannot be scaled to " + std::to_string(size_px) + " px");
    }
    current_size = size_px;
  }

  const Glyph& glyph(FT_UInt index, int size_px) {
    const auto key = std::make_pair(size_px, index);
    if (auto found = glyphs.find(key); found != glyphs.end()) return found->second;
    use_size(size_px);
    if (FT_Load_Glyph(face, index, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) {
      throw std::runtime_error("font '" + path + "': FreeType cannot render glyph " + std::to_string(index));
    }
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& source = slot->bitmap;
    Glyph out;
    out.left = slot->bitmap_left;
    out.top = slot->bitmap_top;
    out.advance = slot->advance.x;
    out.bitmap.width = static_cast<int>(source.width);
    out.bitmap.height = static_cast<int>(source.rows);
    out.bitmap.coverage.resize(static_cast<std::size_t>(source.width) * source.rows);
    // A negative pitch means FreeType stored the rows bottom-up.
    const std::ptrdiff_t pitch = source.pitch;
    const unsigned char* first_row =
        pitch >= 0 ? source.buffer : source.buffer - pitch * static_cast<std::ptrdiff_t>(source.rows - 1);
    for (unsigned row = 0; row < source.rows; ++row) {
      const unsigned char* line = first_row + pitch * static_cast<std::ptrdiff_t>(row);
      std::copy(line, line + source.width,
                out.bitmap.coverage.begin() + static_cast<std::ptrdiff_t>(row * source.width));
    }
    return glyphs.emplace(key, std::move(out)).first->second;
  }

  // Pen positions (in pixels) of each glyph of the text, kerned, and the total advance.
  struct Placed {
    const Glyph* glyph;
    int pen_x;
  };
  std::pair<std::vector<Placed>, int> layout(std::string_view utf8, int size_px) {
    std::vector<Placed> placed;
    FT_Pos pen = 0;  // 26.6
    FT_UInt previous = 0;
    for (char32_t code : decode_utf8(utf8)) {
      const FT_UInt index = FT_Get_Char_Index(face, code);
      if (previous != 0 && FT_HAS_KERNING(face)) {
        use_size(size_px);
        FT_Vector kerning{};
        if (FT_Get_Kerning(face, previous, index, FT_KERNING_DEFAULT, &kerning) == 0) pen += kerning.x;
      }
      const Glyph& g = glyph(index, size_px);
      placed.push_back({&g, static_cast<int>((pen + 32) >> 6)});
      pen += g.advance;
      previous = index;
    }
    return {std::move(placed), static_cast<int>((pen + 32) >> 6)};
  }
};

TextRenderer::TextRenderer(const std::string& font_path) : impl_(std::make_unique<Impl>()) {
  impl_->path = font_path;
  std::error_code error;
  if (!std::filesystem::is_regular_file(font_path, error)) {
    throw std::runtime_error("plot font '" + font_path +
                             "' not found: figures are labelled with DejaVu Sans, which Debian and Ubuntu ship in "
                             "the package fonts-dejavu-core (apt-get install fonts-dejavu-core)");
  }
  if (FT_Init_FreeType(&impl_->library) != 0) throw std::runtime_error("FreeType cannot be initialised");
  if (const FT_Error status = FT_New_Face(impl_->library, font_path.c_str(), 0, &impl_->face); status != 0) {
    FT_Done_FreeType(impl_->library);
    throw std::runtime_error("plot font '" + font_path + "' cannot be read by FreeType (error " +
                             std::to_string(status) + "); expected a TrueType font such as DejaVu Sans " +
                             "(Debian package fonts-dejavu-core)");
  }
}

TextRenderer::~TextRenderer() {
  FT_Done_Face(impl_->face);
  FT_Done_FreeType(impl_->library);
}

int TextRenderer::ascent(int size_px) {
  impl_->use_size(size_px);
  return static_cast<int>((impl_->face->size->metrics.ascender + 32) >> 6);
}

int TextRenderer::descent(int size_px) {
  impl_->use_size(size_px);
  return static_cast<int>((-impl_->face->size->metrics.descender + 32) >> 6);
}

int TextRenderer::advance(std::string_view utf8, int size_px) { return impl_->layout(utf8, size_px).second; }

TextLine TextRenderer::rasterize(std::string_view utf8, int size_px) {
  const auto [placed, total_advance] = impl_->layout(utf8, size_px);
  // The bitmap spans the line box and the pen travel, widened wherever ink reaches beyond them.
  int ink_left = 0;
  int ink_right = total_advance;
  int ink_top = -ascent(size_px);
  int ink_bottom = descent(size_px);
  for (const auto& [glyph, pen_x] : placed) {
    ink_left = std::min(ink_left, pen_x + glyph->left);
    ink_right = std::max(ink_right, pen_x + glyph->left + glyph->bitmap.width);
    ink_top = std::min(ink_top, -glyph->top);
    ink_bottom = std::max(ink_bottom, glyph->bitmap.height - glyph->top);
  }
  TextLine line;
  line.origin_x = -ink_left;
  line.baseline = -ink_top;
  line.advance = total_advance;
  line.bitmap.width = ink_right - ink_left;
  line.bitmap.height = ink_bottom - ink_top;
  line.bitmap.coverage.assign(static_cast<std::size_t>(line.bitmap.width) * line.bitmap.height, 0);
  for (const auto& [glyph, pen_x] : placed) {
    const int x0 = line.origin_x + pen_x + glyph->left;
    const int y0 = line.baseline - glyph->top;
    for (int row = 0; row < glyph->bitmap.height; ++row) {
      for (int column = 0; column < glyph->bitmap.width; ++column) {
        const std::size_t target = static_cast<std::size_t>(y0 + row) * line.bitmap.width + (x0 + column);
        const std::size_t source = static_cast<std::size_t>(row) * glyph->bitmap.width + column;
        line.bitmap.coverage[target] = std::max(line.bitmap.coverage[target], glyph->bitmap.coverage[source]);
      }
    }
  }
  return line;
}

void draw_text(Image& image, TextRenderer& text, std::string_view utf8, int size_px, double x, int baseline,
               Align align, Color color) {
  if (utf8.empty()) return;
  const TextLine line = text.rasterize(utf8, size_px);
  const double shift = align == Align::Left ? 0.0 : align == Align::Center ? line.advance / 2.0 : line.advance;
  const int pen_x = static_cast<int>(std::lround(x - shift));
  draw_bitmap(image, line.bitmap, pen_x - line.origin_x, baseline - line.baseline, color);
}

void draw_text_turned(Image& image, TextRenderer& text, std::string_view utf8, int size_px, int left,
                      double centre_y, Color color) {
  if (utf8.empty()) return;
  const TextLine line = text.rasterize(utf8, size_px);
  // Turned counter-clockwise, bitmap column c lands on row top + width - 1 - c, and bitmap row r on column
  // left + r: the pen's middle (column origin_x + advance / 2) goes to centre_y, the line box top to `left`.
  const double middle_column = line.origin_x + line.advance / 2.0;
  const int top = static_cast<int>(std::lround(centre_y - (line.bitmap.width - 1 - middle_column)));
  const int box_top_row = line.baseline - text.ascent(size_px);
  draw_bitmap(image, line.bitmap, left - box_top_row, top, color, true);
}

}  // namespace trellis::plot
