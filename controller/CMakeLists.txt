# arm-controller: the controller's own logic (motion_controller, pure) and its LCM node.
add_library(arm_controller_core motion_controller.cpp joint_law.cpp velocity_loop_check.cpp controller_node.cpp)
target_include_directories(arm_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_controller_core PUBLIC arm::runtime PRIVATE arm_warnings)

add_executable(arm-controller main.cpp)
target_link_libraries(arm-controller PRIVATE arm_controller_core arm_warnings)
install(TARGETS arm-controller RUNTIME DESTINATION bin)
