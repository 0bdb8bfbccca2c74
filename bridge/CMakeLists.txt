# arm-bridge: the CAN motor-driver bridge's node.

# [bridge], its section of the config, and the section's reader: below the node, as arm_config's SystemConfig holds
# it (config.hpp includes bridge_config.hpp). It includes arm_math/ and arm_config/table_reader.hpp only.
add_library(arm_bridge_config bridge_config.cpp)
add_library(arm::bridge_config ALIAS arm_bridge_config)
target_include_directories(arm_bridge_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_bridge_config PRIVATE arm::config_reader arm_warnings)

add_library(arm_bridge_core bridge_node.cpp bridge_status.cpp bridge_operator.cpp bring_up.cpp
            arming_supervisor.cpp bridge_fault.cpp can_link.cpp axis_supervisor.cpp own_hold.cpp
            bridge_own_hold.cpp drive_torque_sender.cpp)
target_include_directories(arm_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_bridge_core PUBLIC arm::lcm arm::signing arm::safety arm::config arm::can arm_controller_checks
  PRIVATE arm_warnings)

add_executable(arm-bridge main.cpp)
target_link_libraries(arm-bridge PRIVATE arm_bridge_core arm_warnings)
install(TARGETS arm-bridge RUNTIME DESTINATION bin)
