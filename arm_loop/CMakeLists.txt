# arm_loop: how a process runs: the one poll() loop, its fixed-rate timer and clocks, signals, real-time set-up,
# the asynchronous log and the latency histograms. Knows nothing of LCM or the config.
add_library(arm_loop
  src/loop_clock.cpp
  src/event_loop.cpp
  src/periodic_timer.cpp
  src/signals.cpp
  src/realtime.cpp
  src/thread_roles.cpp
  src/logging.cpp
  src/latency_report.cpp)
add_library(arm::loop ALIAS arm_loop)
target_include_directories(arm_loop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_loop PUBLIC spdlog::spdlog PRIVATE arm_warnings)
