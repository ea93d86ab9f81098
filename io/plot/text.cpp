#include "io/plot/text.h"

#include <cmath>

#include "io/plot/cairo_handles.h"

namespace trellis::plot {
namespace {

constexpr std::string_view kReplacementCharacter = "\xEF\xBF\xBD";  // U+FFFD

// The length of the well-formed UTF-8 sequence at the start of `text`, or 0 when it is malformed (a stray
// continuation byte, a truncated sequence, an overlong form, a surrogate or a value beyond U+10FFFF).
std::size_t sequence_length(std::string_view text) {
  const auto lead = static_cast<unsigned char>(text[0]);
  std::size_t extra = 0;
  char32_t code = lead;
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) {
    extra = 1;
    code = lead & 0x1F;
  } else if ((lead & 0xF0) == 0xE0) {
    extra = 2;
    code = lead & 0x0F;
  } else if ((lead & 0xF8) == 0xF0) {
    extra = 3;
    code = lead & 0x07;
  } else {
    return 0;
  }
  if (extra >= text.size()) return 0;
  for (std::size_t k = 1; k <= extra; ++k) {
    const auto next = static_cast<unsigned char>(text[k]);
    if ((next & 0xC0) != 0x80) return 0;
    code = (code << 6) | (next & 0x3F);
  }
  constexpr char32_t kSmallest[] = {0, 0x80, 0x800, 0x10000};
  if (code < kSmallest[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return extra + 1;
}

}  // namespace

std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  while (!text.empty()) {
    const std::size_t length = sequence_length(text);
    if (length == 0) {
      out += kReplacementCharacter;
      text.remove_prefix(1);
    } else {
      out.append(text.substr(0, length));
      text.remove_prefix(length);
    }
  }
  return out;
}

void set_plot_font_options(cairo_t* cr) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

Text::Text(cairo_t* cr, const std::string& family) : cr_(cr), family_(family) {
  set_plot_font_options(cr_);
  cairo_select_font_face(cr_, family_.c_str(), CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

void Text::use_size(int size_px) { cairo_set_font_size(cr_, size_px); }

int Text::advance(std::string_view utf8, int size_px) {
  use_size(size_px);
  cairo_text_extents_t extents;
  cairo_text_extents(cr_, valid_utf8(utf8).c_str(), &extents);
  return static_cast<int>(std::lround(extents.x_advance));
}

int Text::ascent(int size_px) {
  use_size(size_px);
  cairo_font_extents_t extents;
  cairo_font_extents(cr_, &extents);
  return static_cast<int>(std::lround(extents.ascent));
}

int Text::descent(int size_px) {
  use_size(size_px);
  cairo_font_extents_t extents;
  cairo_font_extents(cr_, &extents);
  return static_cast<int>(std::lround(extents.descent));
}

void Text::draw(std::string_view utf8, int size_px, double x, double baseline, Align align, Color color) {
  if (utf8.empty()) return;
  const std::string text = valid_utf8(utf8);
  const int width = advance(text, size_px);
  const double shift = align == Align::Left ? 0.0 : align == Align::Center ? width / 2.0 : width;
  set_source(cr_, color);
  cairo_move_to(cr_, std::round(x - shift), baseline);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
}

void Text::draw_turned(std::string_view utf8, int size_px, double left, double centre_y, Color color) {
  if (utf8.empty()) return;
  const std::string text = valid_utf8(utf8);
  const int width = advance(text, size_px);
  // Turned a quarter counter-clockwise about the pen start: the line box's top (ascent above the baseline)
  // lands on column `left`, and the middle of the pen travel on row centre_y.
  cairo_save(cr_);
  cairo_translate(cr_, left + ascent(size_px), centre_y + width / 2.0);
  cairo_rotate(cr_, -M_PI / 2);
  set_source(cr_, color);
  cairo_move_to(cr_, 0, 0);
  cairo_show_text(cr_, text.c_str());
  cairo_new_path(cr_);
  cairo_restore(cr_);
}

}  // namespace trellis::plot
