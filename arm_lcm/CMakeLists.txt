# arm_lcm: LCM behind the bus the processes poll, the channel names, and the checks every message passes before it
# is used (with the conversions from checked messages). Signing is a layer the bus is given (bus_signing.hpp);
# arm_signing implements it.
add_library(arm_lcm
  src/lcm_bus.cpp
  src/message_checks.cpp
  src/status_checks.cpp)
add_library(arm::lcm ALIAS arm_lcm)
target_include_directories(arm_lcm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_lcm PUBLIC arm::loop arm::math arm::lcmtypes PkgConfig::LCM PRIVATE arm_warnings)
