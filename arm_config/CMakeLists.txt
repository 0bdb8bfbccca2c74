# arm_config: the config every process reads (its schema, the TOML reader with --set overrides, the checks across
# sections, the list of keys) and the command line every process shares.
add_library(arm_config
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
  src/process_cli.cpp)
add_library(arm::config ALIAS arm_config)
target_include_directories(arm_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(arm_config
  PUBLIC arm::math arm::loop CLI11::CLI11
  PRIVATE tomlplusplus::tomlplusplus arm::can arm_warnings)
