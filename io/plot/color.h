#pragma once
// Colours for plots: 8-bit sRGB with straight (not premultiplied) alpha, and the default colour cycle.

#include <array>
#include <cstddef>
#include <cstdint>

namespace trellis::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;

  friend bool operator==(const Color&, const Color&) = default;
};

// matplotlib's tab10 cycle: the colours readers of engineering plots already know, and they print well.
inline constexpr std::array<Color, 10> kTab10{{{31, 119, 180},
                                               {255, 127, 14},
                                               {44, 160, 44},
                                               {214, 39, 40},
                                               {148, 103, 189},
                                               {140, 86, 75},
                                               {227, 119, 194},
                                               {127, 127, 127},
                                               {188, 189, 34},
                                               {23, 190, 207}}};

constexpr Color cycle_color(std::size_t index) { return kTab10[index % kTab10.size()]; }

constexpr Color with_alpha(Color color, std::uint8_t alpha) {
  color.a = alpha;
  return color;
}

}  // namespace trellis::plot
