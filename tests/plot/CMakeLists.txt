# trellis_plot tests. Suite names start with "plot" so that `ctest -R plot` selects them; they also carry the
# label "plot". libpng is used only here, as an independent decoder for the PNG encoder's output.
find_package(PNG REQUIRED)

add_library(trellis_plot_png_reader STATIC png_reader.cpp)
target_link_libraries(trellis_plot_png_reader PUBLIC trellis_headers ZLIB::ZLIB PRIVATE trellis_warnings)

trellis_test(plot_png_encoder_test SOURCES png_encoder_test.cpp
             LIBS trellis_plot trellis_plot_png_reader PNG::PNG LABELS plot)
trellis_test(plot_ticks_test SOURCES ticks_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_axis_range_test SOURCES axis_range_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_decimate_test SOURCES decimate_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_clip_test SOURCES clip_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_render_test SOURCES render_test.cpp LIBS trellis_plot trellis_plot_png_reader LABELS plot)
# The CLI's figure model, from a short run of a shipped graph (runs from the repository root).
trellis_test(plot_figures_test SOURCES figures_test.cpp ${PROJECT_SOURCE_DIR}/apps/trellis/plots.cpp
             LIBS trellis_runtime trellis_blocks trellis_plot LABELS plot)
