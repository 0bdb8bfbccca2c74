# arm-plant: the simulated arm's LCM node, and its emulation of ODrive drivers on CAN.

# [plant], its section of the config, and the section's reader: below the node, as arm_config's SystemConfig holds
# it (config.hpp includes plant_config.hpp). It includes arm_math/ and arm_config/table_reader.hpp only.
add_library(arm_plant_config plant_config.cpp)
add_library(arm::plant_config ALIAS arm_plant_config)
target_include_directories(arm_plant_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_plant_config PUBLIC arm::math PRIVATE arm::config_reader arm_warnings)

add_library(arm_plant_core simulated_arm.cpp wall_obstacle.cpp plant_node.cpp odrive_emulator.cpp mit_emulator.cpp can_plant_node.cpp)
target_include_directories(arm_plant_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_plant_core PUBLIC arm::lcm arm::signing arm::safety arm::config arm::can arm_controller_checks
  PRIVATE arm_warnings)

add_executable(arm-plant main.cpp)
target_link_libraries(arm-plant PRIVATE arm_plant_core arm_warnings)
install(TARGETS arm-plant RUNTIME DESTINATION bin)
