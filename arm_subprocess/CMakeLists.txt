# arm_subprocess: child processes for the tools and the tests: start one with its output in a log, watch it,
# stop it (SIGTERM, then SIGKILL), or run a command to completion and keep what it printed.
add_library(arm_subprocess STATIC
  src/child_process.cpp
  src/run_command.cpp)
add_library(arm::subprocess ALIAS arm_subprocess)
target_include_directories(arm_subprocess PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_subprocess PRIVATE arm_warnings)
