// write_figure(): lays the figure out, then paints each panel back to front on a Cairo surface of the chosen
// format, streamed into PATH.partial and renamed once whole.

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "io/plot/axes_painter.h"
#include "io/plot/cairo_handles.h"
#include "io/plot/data_painter.h"
#include "io/plot/figure.h"
#include "io/plot/figure_checks.h"
#include "io/plot/layout.h"
#include "io/plot/legend.h"
#include "io/plot/text.h"

namespace trellis::plot {
namespace {

constexpr Color kBackground{255, 255, 255};

// The layout is measured on a scratch raster context: the same unhinted metrics as every output surface.
struct Measured {
  SurfaceHandle surface;
  ContextHandle cr;
  FigureLayout layout;
};

Measured measure(const Figure& figure) {
  check_figure(figure);
  Measured m;
  m.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1));
  m.cr.reset(cairo_create(m.surface.get()));
  Text text(m.cr.get(), figure.font_family);
  m.layout = layout_figure(figure, text);
  return m;
}

void draw_panel(cairo_t* cr, Text& text, const FigureLayout& figure, const PanelLayout& layout, const Panel& panel) {
  const PanelGeometry& g = layout.geometry;
  const std::vector<Color> colors = series_colors(panel);
  draw_bands(cr, panel, g);
  draw_grid(cr, layout);
  draw_data(cr, panel, g, colors);
  draw_axes(cr, text, figure, layout, panel);
  if (panel.legend) {
    draw_legend(cr, text, legend_entries(panel, colors), g, data_occupancy(panel, g, colors), figure.sizes.legend);
  }
}

void draw_figure(cairo_t* cr, const Figure& figure, const FigureLayout& layout) {
  Text text(cr, figure.font_family);
  fill_rect(cr, 0, 0, layout.width, layout.height, kBackground);
  draw_figure_title(text, layout, figure.title);
  for (std::size_t i = 0; i < figure.panels.size(); ++i) draw_panel(cr, text, layout, layout.panels[i], figure.panels[i]);
}

// Where Cairo's output goes: a file, with the first write error kept.
struct FileSink {
  std::FILE* file = nullptr;
  int error = 0;
};

cairo_status_t write_to_sink(void* closure, const unsigned char* data, unsigned int length) {
  auto* sink = static_cast<FileSink*>(closure);
  if (sink->error != 0) return CAIRO_STATUS_WRITE_ERROR;
  errno = 0;
  if (std::fwrite(data, 1, length, sink->file) != length) {
    sink->error = errno != 0 ? errno : EIO;
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

SurfaceHandle vector_surface(Format format, FileSink& sink, int width, int height) {
  if (format == Format::Svg) {
    SurfaceHandle surface(cairo_svg_surface_create_for_stream(write_to_sink, &sink, width, height));
    cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
    return surface;
  }
  SurfaceHandle surface(cairo_pdf_surface_create_for_stream(write_to_sink, &sink, width, height));
  // A fixed creation date keeps the same figure the same bytes (Cairo would write the current time).
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "trellis");
  return surface;
}

// Draws and streams the figure; the Cairo status of the first failure, or success.
cairo_status_t draw_into(const Figure& figure, const FigureLayout& layout, Format format, FileSink& sink) {
  if (format == Format::Png) {
    const SurfaceHandle surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height));
    const ContextHandle cr(cairo_create(surface.get()));
    draw_figure(cr.get(), figure, layout);
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) return cairo_status(cr.get());
    return cairo_surface_write_to_png_stream(surface.get(), write_to_sink, &sink);
  }
  const SurfaceHandle surface = vector_surface(format, sink, layout.width, layout.height);
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  {
    const ContextHandle cr(cairo_create(surface.get()));
    draw_figure(cr.get(), figure, layout);
    status = cairo_status(cr.get());
  }
  cairo_surface_finish(surface.get());  // writes the rest of the document
  return status != CAIRO_STATUS_SUCCESS ? status : cairo_surface_status(surface.get());
}

[[noreturn]] void fail(const std::string& partial, const std::string& what) {
  std::remove(partial.c_str());
  throw std::runtime_error(what);
}

}  // namespace

std::optional<Format> format_named(const std::string& name) {
  if (name == "png") return Format::Png;
  if (name == "svg") return Format::Svg;
  if (name == "pdf") return Format::Pdf;
  return std::nullopt;
}

const char* format_name(Format format) {
  switch (format) {
    case Format::Png: return "png";
    case Format::Svg: return "svg";
    case Format::Pdf: return "pdf";
  }
  return "png";
}

FigureGeometry figure_geometry(const Figure& figure) {
  const Measured m = measure(figure);
  FigureGeometry geometry{m.layout.width, m.layout.height, {}};
  for (const PanelLayout& panel : m.layout.panels) geometry.panels.push_back(panel.geometry);
  return geometry;
}

void write_figure(const Figure& figure, const std::string& path, Format format) {
  const Measured m = measure(figure);
  const std::string partial = path + ".partial";
  const std::string kind = format == Format::Pdf ? "PDF" : format == Format::Svg ? "SVG" : "PNG";
  const std::string prefix = "cannot write the " + kind + " figure '";
  FileSink sink;
  sink.file = std::fopen(partial.c_str(), "wb");
  if (sink.file == nullptr) fail(partial, prefix + partial + "': " + std::strerror(errno));
  const cairo_status_t status = draw_into(figure, m.layout, format, sink);
  errno = 0;
  const bool flushed = std::fflush(sink.file) == 0;
  const int flush_error = errno;
  const bool closed = std::fclose(sink.file) == 0;  // a delayed error (ENOSPC, EIO) shows only here
  const int close_error = errno;
  if (sink.error != 0) fail(partial, prefix + partial + "': " + std::strerror(sink.error));
  if (status != CAIRO_STATUS_SUCCESS) fail(partial, prefix + path + "': Cairo: " + cairo_status_to_string(status));
  if (!flushed) fail(partial, prefix + partial + "': " + std::strerror(flush_error != 0 ? flush_error : EIO));
  if (!closed) fail(partial, prefix + partial + "': " + std::strerror(close_error != 0 ? close_error : EIO));
  if (std::rename(partial.c_str(), path.c_str()) != 0) fail(partial, prefix + path + "': " + std::strerror(errno));
}

}  // namespace trellis::plot
