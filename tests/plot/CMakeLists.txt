# trellis_plot tests. Suite names start with "plot" so that `ctest -R plot` selects them; they also carry the
# label "plot". Rendered figures are read back with Cairo (PNG) or as text (SVG, PDF) and compared with
# tolerances, never byte for byte against a stored file.
trellis_test(plot_ticks_test SOURCES ticks_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_axis_range_test SOURCES axis_range_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_decimate_test SOURCES decimate_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_clip_test SOURCES clip_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_text_test SOURCES text_test.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_render_test SOURCES render_test.cpp rendered_png.cpp LIBS trellis_plot LABELS plot)
trellis_test(plot_formats_test SOURCES formats_test.cpp rendered_png.cpp LIBS trellis_plot LABELS plot)
# The CLI's figure model, from a short run of a shipped graph (runs from the repository root).
trellis_test(plot_figures_test SOURCES figures_test.cpp ${PROJECT_SOURCE_DIR}/apps/trellis/plots.cpp
             LIBS trellis_runtime trellis_blocks trellis_plot LABELS plot)
