# The campaign runner (trellis sweep): a library so that its tests can reach its parts. Under MPI (optional,
# Open MPI from scripts/setup-deps.sh) rank 0 gathers the ranks' rows; without it the cluster is one process.
add_library(trellis_sweep STATIC
  sweep/campaign_loader.cpp sweep/campaign_probe.cpp sweep/sampling.cpp sweep/run_table.cpp sweep/run_one.cpp
  sweep/process_pool.cpp sweep/summary.cpp sweep/campaign_plots.cpp
  $<IF:$<BOOL:${MPI_C_FOUND}>,sweep/cluster_mpi.cpp,sweep/cluster_single.cpp>)
target_link_libraries(trellis_sweep PUBLIC trellis_runtime trellis_plot PRIVATE trellis_warnings)
if(MPI_C_FOUND)
  target_link_libraries(trellis_sweep PUBLIC MPI::MPI_C)
  target_compile_definitions(trellis_sweep PUBLIC TRELLIS_HAVE_MPI)
  message(STATUS "trellis sweep: MPI found (${MPI_C_LIB_NAMES}); mpirun -np N trellis sweep shares a campaign")
else()
  message(STATUS "trellis sweep: MPI not found; campaigns split across machines with --shard and sweep merge")
endif()

# The command line is parsed with CLI11 (header-only, Debian libcli11-dev); `trellis --version` prints the project's.
find_package(CLI11 CONFIG REQUIRED)
add_executable(trellis main.cpp commands.cpp params_command.cpp plots.cpp launch.cpp sweep_command.cpp)
target_link_libraries(trellis PRIVATE trellis_sweep trellis_runtime trellis_blocks trellis_plot trellis_warnings
                      CLI11::CLI11)
target_compile_definitions(trellis PRIVATE TRELLIS_VERSION="${PROJECT_VERSION}")
# Plugins (runtime/plugin_loader.h) link against the runtime inside the program: it exports its symbols
# (-rdynamic) and holds the whole runtime, parameter and law libraries, not only the parts the built-in blocks
# use, so that a plugin finds every function their headers declare.
# Their object files join the program's own (the archives that follow on the link line then add nothing; a
# --whole-archive link would repeat them, since CMake 3.25 lists a static library more than once).
set_target_properties(trellis PROPERTIES ENABLE_EXPORTS ON)
foreach(lib trellis_runtime trellis_params trellis_input trellis_laws)
  target_sources(trellis PRIVATE $<TARGET_OBJECTS:${lib}>)
endforeach()
# I/O block libraries (OBJECT libraries, so that their registrations are linked) join when they are built.
foreach(io_blocks trellis_dds_blocks trellis_driver_blocks)
  if(TARGET ${io_blocks})
    target_link_libraries(trellis PRIVATE ${io_blocks})
  endif()
endforeach()
