# arm_safety: the command gate, the last check before the motors, and the watch on the loop's delay, shared by the
# plant, the bridge and the controller's reflexes, and the plant's and bridge's own watch on it.
add_library(arm_safety src/command_gate.cpp src/loop_delay_monitor.cpp src/loop_watch.cpp)
add_library(arm::safety ALIAS arm_safety)
target_include_directories(arm_safety PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_safety PUBLIC arm::math arm::loop PRIVATE arm_warnings)
