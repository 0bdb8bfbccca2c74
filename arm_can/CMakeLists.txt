# arm_can: the CAN bus and the motor-driver protocols, shared by arm-bridge and arm-plant --can:
# pure codecs (ODrive CAN Simple, MIT mode), the MotorProtocol interface, SocketCAN, candump logs, bus load.
add_library(arm_can STATIC
  src/odrive_cansimple.cpp
  src/odrive_protocol.cpp
  src/mit_mode.cpp
  src/mit_protocol.cpp
  src/socketcan_bus.cpp
  src/can_errors.cpp
  src/candump_log.cpp)
add_library(arm::can ALIAS arm_can)
target_include_directories(arm_can PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(Threads REQUIRED)
target_link_libraries(arm_can PUBLIC Threads::Threads PRIVATE arm::loop arm_warnings)
