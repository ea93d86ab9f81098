# MCAP logs: the writer's own checks, and a run read back by the official MCAP library (@mcap/core under Node.js,
# installed by scripts/setup-deps.sh into tests/mcap_reader/node_modules) and compared with signals.csv.
trellis_test(mcap_writer_test SOURCES mcap_writer_test.cpp LIBS trellis_runtime trellis_blocks LABELS mcap)
trellis_test(mcap_format_keys_test SOURCES format_keys_test.cpp LIBS trellis_runtime trellis_blocks LABELS mcap)

add_test(NAME mcap_reader.RunReadBackByMcapCoreEqualsCsv
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/read_back.sh $<TARGET_FILE:trellis>
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(mcap_reader.RunReadBackByMcapCoreEqualsCsv PROPERTIES LABELS mcap TIMEOUT 300)
trellis_test(mcap_allocations_test SOURCES mcap_allocations_test.cpp
             LIBS trellis_runtime trellis_blocks trellis_allocation_counter LABELS mcap)
