#pragma once
// Owning handles for Cairo objects, and the one way a plot colour becomes a Cairo source.

#include <cairo.h>

#include <memory>

#include "io/plot/color.h"

namespace trellis::plot {

struct SurfaceRelease {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextRelease {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfaceHandle = std::unique_ptr<cairo_surface_t, SurfaceRelease>;
using ContextHandle = std::unique_ptr<cairo_t, ContextRelease>;

// Straight-alpha sRGB, as Color stores it; Cairo premultiplies internally.
inline void set_source(cairo_t* cr, Color color) {
  cairo_set_source_rgba(cr, color.r / 255.0, color.g / 255.0, color.b / 255.0, color.a / 255.0);
}

// Pixels [x0, x1) x [y0, y1): on integer edges, crisp on a raster and exact in a vector file.
inline void fill_rect(cairo_t* cr, double x0, double y0, double x1, double y1, Color color) {
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  set_source(cr, color);
  cairo_fill(cr);
}

}  // namespace trellis::plot
