# arm_runtime: what every process shares around the maths: the config, LCM access and message checks,
# the fixed-rate timer, signals, logging and the common command line.
add_library(arm_runtime
  src/config.cpp
  src/config/table_reader.cpp
  src/config/read_lcm.cpp
  src/config/read_loop.cpp
  src/config/read_arm.cpp
  src/config/read_dynamics.cpp
  src/config/read_plant.cpp
  src/config/read_controller.cpp
  src/config/read_can.cpp
  src/config/read_bridge.cpp
  src/config/read_safety.cpp
  src/config/read_realtime.cpp
  src/config/read_security.cpp
  src/config/validate.cpp
  src/lcm_bus.cpp
  src/message_checks.cpp
  src/command_gate.cpp
  src/status_checks.cpp
  src/periodic_timer.cpp
  src/signals.cpp
  src/logging.cpp
  src/process_cli.cpp
  src/latency_report.cpp
  src/realtime.cpp
  src/loop_clock.cpp
  src/event_loop.cpp
  src/key_file.cpp
  src/key_ring.cpp
  src/message_auth.cpp)
add_library(arm::runtime ALIAS arm_runtime)
target_include_directories(arm_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(arm_runtime
  PUBLIC arm::math arm::lcmtypes CLI11::CLI11 spdlog::spdlog PkgConfig::LCM PkgConfig::SODIUM Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus arm::can arm_warnings)
