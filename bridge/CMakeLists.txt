# arm-bridge: the CAN motor-driver bridge's node.
add_library(arm_bridge_core bridge_node.cpp bridge_status.cpp bridge_operator.cpp bring_up.cpp
            arming_supervisor.cpp bridge_fault.cpp can_link.cpp axis_supervisor.cpp)
target_include_directories(arm_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_bridge_core PUBLIC arm::lcm arm::signing arm::safety arm::config arm::can PRIVATE arm_warnings)

add_executable(arm-bridge main.cpp)
target_link_libraries(arm-bridge PRIVATE arm_bridge_core arm_warnings)
install(TARGETS arm-bridge RUNTIME DESTINATION bin)
