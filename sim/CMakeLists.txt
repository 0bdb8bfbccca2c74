# arm-sim: the plant's and the controller's nodes in one process on LCM memq://, for scenarios run in batch.
add_library(arm_sim_core scenario.cpp batch_run.cpp)
target_include_directories(arm_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_sim_core PUBLIC arm_plant_core arm_controller_core PRIVATE tomlplusplus::tomlplusplus arm_warnings)

add_executable(arm-sim main.cpp)
target_link_libraries(arm-sim PRIVATE arm_sim_core nlohmann_json::nlohmann_json arm_warnings)
install(TARGETS arm-sim RUNTIME DESTINATION bin)
