#pragma once
// Up-front checks of a Figure, so that a bad figure fails with a message that names the panel and the item
// instead of drawing something wrong. Non-finite data values are not errors: the renderer skips them.

#include <cstddef>
#include <string>

#include "io/plot/figure.h"

namespace trellis::plot {

inline constexpr int kMaxImageSide = 16384;

// "panel 2 ('r and r_lambda')", counting from 1 as a reader of the figure would.
std::string panel_context(std::size_t index, const Panel& panel);

// Throws std::invalid_argument for sizes out of range, series whose x and y lengths differ and line widths that
// are not positive and finite.
void check_figure(const Figure& figure);

}  // namespace trellis::plot
