# trellis_plot: PNG figures (stacked time-series panels, equal-aspect XY maps) from plain data.
# zlib does deflate and CRC-32 for the PNG encoder; FreeType renders the DejaVu Sans labels.
add_library(trellis_plot STATIC
  axes_painter.cpp
  axis_range.cpp
  canvas.cpp
  clip.cpp
  coverage_mask.cpp
  data_painter.cpp
  decimate.cpp
  figure_checks.cpp
  layout.cpp
  legend.cpp
  png_encoder.cpp
  render.cpp
  stroke.cpp
  text.cpp
  ticks.cpp)
target_link_libraries(trellis_plot PUBLIC trellis_headers PRIVATE ZLIB::ZLIB Freetype::Freetype trellis_warnings)
