# Block-level unit tests of the basic library, through BlockHarness.
trellis_test(block_tests SOURCES rate_limiter_test.cpp LIBS trellis_runtime trellis_blocks)
