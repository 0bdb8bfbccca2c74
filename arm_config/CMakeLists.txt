# arm_config: the config every process reads (its schema, the TOML reader with --set overrides, the checks across
# sections, the list of keys) and the command line every process shares. The sections of one process alone are
# libraries beside that process (arm_plant_config, arm_controller_config, arm_bridge_config), which SystemConfig
# holds; they read their tables with arm_config_reader.

# The reader's machinery (arm_config/table_reader.hpp), the one interface the section readers share.
add_library(arm_config_reader src/config/table_reader.cpp)
add_library(arm::config_reader ALIAS arm_config_reader)
target_include_directories(arm_config_reader PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(arm_config_reader PUBLIC arm::math tomlplusplus::tomlplusplus PRIVATE spdlog::spdlog arm_warnings)

add_library(arm_config
  src/config.cpp
  src/config/read_lcm.cpp
  src/config/read_loop.cpp
  src/config/read_arm.cpp
  src/config/read_dynamics.cpp
  src/config/read_can.cpp
  src/config/read_safety.cpp
  src/config/read_realtime.cpp
  src/config/read_security.cpp
  src/config/validate.cpp
  src/key_credentials.cpp
  src/process_cli.cpp)
add_library(arm::config ALIAS arm_config)
target_include_directories(arm_config PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(arm_config
  PUBLIC arm::math arm::loop CLI11::CLI11 arm::plant_config arm::controller_config arm::bridge_config
  PRIVATE arm::config_reader arm::can arm_warnings)
