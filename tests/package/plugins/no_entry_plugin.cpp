// A shared library that is not a trellis plugin: it defines no TRELLIS_PLUGIN_BLOCKS entry points.
extern "C" __attribute__((visibility("default"))) int some_other_library_function() { return 42; }
