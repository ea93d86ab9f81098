# Block-level unit tests of the basic library, through BlockHarness.
trellis_test(block_tests SOURCES test_rate_limiter.cpp LIBS trellis_runtime trellis_blocks)
