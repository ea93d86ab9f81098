# trellis_plot: figures (stacked time-series panels, equal-aspect XY maps) from plain data, drawn with Cairo as
# PNG, SVG or PDF; text with Cairo's toy font API (DejaVu Sans through fontconfig).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo cairo-png cairo-svg cairo-pdf)

add_library(trellis_plot STATIC
  axes_painter.cpp
  axis_range.cpp
  clip.cpp
  data_painter.cpp
  decimate.cpp
  figure_checks.cpp
  layout.cpp
  legend.cpp
  line_style.cpp
  render.cpp
  text.cpp
  ticks.cpp)
target_link_libraries(trellis_plot PUBLIC trellis_headers PkgConfig::CAIRO PRIVATE trellis_warnings)
