#pragma once
// Text rendering with FreeType: UTF-8 strings become antialiased greyscale bitmaps (so labels such as "λ(t)" or
// "e^(−V_h)" work), with kerning, from one TrueType font. Glyphs are cached per pixel size.

#include <memory>
#include <string>
#include <string_view>

#include "io/plot/canvas.h"
#include "io/plot/color.h"
#include "io/plot/image.h"

namespace trellis::plot {

struct TextLine {
  GrayBitmap bitmap;
  int origin_x = 0;  // column of the pen start in the bitmap (glyphs may reach left of it)
  int baseline = 0;  // row of the baseline in the bitmap
  int advance = 0;   // pen travel in pixels: the width used for alignment
};

class TextRenderer {
 public:
  // Throws std::runtime_error naming the path (and the Debian package, for the default font) when the font is
  // missing or FreeType cannot read it.
  explicit TextRenderer(const std::string& font_path);
  ~TextRenderer();
  TextRenderer(const TextRenderer&) = delete;
  TextRenderer& operator=(const TextRenderer&) = delete;

  TextLine rasterize(std::string_view utf8, int size_px);
  int advance(std::string_view utf8, int size_px);
  int ascent(int size_px);   // of the font's line box, above the baseline
  int descent(int size_px);  // below the baseline, positive
  int line_height(int size_px) { return ascent(size_px) + descent(size_px); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class Align { Left, Center, Right };

// One line of text whose pen start, middle or end (by `align`) is at x, on the given baseline row.
void draw_text(Image& image, TextRenderer& text, std::string_view utf8, int size_px, double x, int baseline,
               Align align, Color color);

// One line reading bottom to top (a y-axis label), centred on row centre_y, the top of its line box on column
// `left`.
void draw_text_turned(Image& image, TextRenderer& text, std::string_view utf8, int size_px, int left,
                      double centre_y, Color color);

}  // namespace trellis::plot
