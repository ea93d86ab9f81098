# The command-line programs, above runtime/, blocks/ and io/.
add_subdirectory(trellis)
