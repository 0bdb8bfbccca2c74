# arm-controller. The motion controller (targets, trajectory, IK, the control law) is pure: it links the arm's
# maths only, not the runtime. The node around it does the LCM, the clock and the statuses.

# [controller], its section of the config, and the section's reader: below the node, as arm_config's SystemConfig holds
# it (config.hpp includes controller_config.hpp). It includes arm_math/ and arm_config/table_reader.hpp only.
add_library(arm_controller_config controller_config.cpp)
add_library(arm::controller_config ALIAS arm_controller_config)
target_include_directories(arm_controller_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_controller_config PUBLIC arm::math arm::safety PRIVATE arm::config_reader arm_warnings)

add_library(arm_motion_controller motion_controller.cpp motion_controller_excitation.cpp excitation_player.cpp
  program_planner.cpp joint_law.cpp)
target_include_directories(arm_motion_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_motion_controller PUBLIC arm::math PRIVATE arm_warnings)

# The reflexes: supervision every tick (named faults with their joint, value and threshold), pure like the above.
# The reactions and the guard that ties them to the state stream and the operator's recovery.
add_library(arm_reflexes reflexes.cpp oscillation_detector.cpp loop_delay_meter.cpp
  reflex_reaction.cpp reflex_guard.cpp)
target_include_directories(arm_reflexes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_reflexes PUBLIC arm::math arm::safety arm_motion_controller PRIVATE fmt::fmt arm_warnings)

# The start-up checks of the controller's loops: the delay its velocity loops bear, and the fallback's. The plant and
# the bridge judge the loop by the same delay (peerLoopWatch), so they link them too.
add_library(arm_controller_checks velocity_loop_check.cpp fallback_check.cpp)
target_include_directories(arm_controller_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_controller_checks PUBLIC arm::config arm::math arm::safety PRIVATE arm_warnings)

add_library(arm_controller_core controller_node.cpp controller_status.cpp target_intake.cpp
  motion_commands.cpp program_message.cpp excitation_from_message.cpp)
target_include_directories(arm_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_controller_core PUBLIC arm_controller_checks arm_motion_controller arm_reflexes arm::lcm arm::signing
  arm::config PRIVATE arm_warnings)

add_executable(arm-controller main.cpp)
target_link_libraries(arm-controller PRIVATE arm_controller_core arm_warnings)
install(TARGETS arm-controller RUNTIME DESTINATION bin)
