# arm_safety: the command gate, the last check before the motors, shared by the plant and the bridge.
add_library(arm_safety src/command_gate.cpp)
add_library(arm::safety ALIAS arm_safety)
target_include_directories(arm_safety PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_safety PUBLIC arm::math arm::loop PRIVATE arm_warnings)
