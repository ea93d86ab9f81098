#pragma once
// Text with Cairo's toy font API: one font family (DejaVu Sans by default, found through fontconfig), UTF-8
// strings (so labels such as "λ(t)" or "e^(−V_h)" work). Metrics are unhinted, so that a figure lays out the same
// in PNG, SVG and PDF.

#include <cairo.h>

#include <string>
#include <string_view>

#include "io/plot/color.h"

namespace trellis::plot {

enum class Align { Left, Center, Right };

// Malformed UTF-8 bytes become U+FFFD: Cairo refuses a whole context over one bad label otherwise.
std::string valid_utf8(std::string_view text);

// Measures and draws on `cr` (not owned), in pixel units.
class Text {
 public:
  Text(cairo_t* cr, const std::string& family);

  int advance(std::string_view utf8, int size_px);  // pen travel, rounded: the width used for alignment
  int ascent(int size_px);                          // of the font's line box, above the baseline
  int descent(int size_px);                         // below the baseline, positive
  int line_height(int size_px) { return ascent(size_px) + descent(size_px); }

  // One line whose pen start, middle or end (by `align`) is at x, on the given baseline.
  void draw(std::string_view utf8, int size_px, double x, double baseline, Align align, Color color);
  // One line reading bottom to top (a y-axis label), centred on row centre_y, its line box's top on column left.
  void draw_turned(std::string_view utf8, int size_px, double left, double centre_y, Color color);

 private:
  void use_size(int size_px);

  cairo_t* cr_;
  std::string family_;
};

// The font options every plot context uses: unhinted metrics, greyscale antialiasing.
void set_plot_font_options(cairo_t* cr);

}  // namespace trellis::plot
