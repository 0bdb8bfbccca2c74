# Integration tests: the real processes over real LCM on private URLs (ttl=0, one port per test).
add_library(arm_integration_support STATIC test_directory.cpp arm_system.cpp file_wait.cpp)
target_include_directories(arm_integration_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_integration_support PUBLIC arm::lcm arm::signing arm::config arm::listener arm::subprocess GTest::gtest)
target_compile_definitions(arm_integration_support PUBLIC
  ARM_PLANT_BIN="$<TARGET_FILE:arm-plant>"
  ARM_CONTROLLER_BIN="$<TARGET_FILE:arm-controller>"
  ARM_ARMCTL_BIN="$<TARGET_FILE:armctl>"
  ARM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.toml")

arm_add_gtest(arm_integration_tests
  SOURCES closed_loop_test.cpp robustness_test.cpp free_running_test.cpp cli_test.cpp operator_test.cpp
  LIBRARIES arm_integration_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
add_dependencies(arm_integration_tests arm-plant arm-controller armctl)
target_compile_definitions(arm_integration_tests PRIVATE
  ARM_DEMO_PROGRAM="${PROJECT_SOURCE_DIR}/config/programs/demo-program.toml"
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")

# The physical arm (config/physical-arm.toml) free-running in real time, and the controller's stability check.
arm_add_gtest(arm_physical_arm_integration_tests
  SOURCES physical_arm_test.cpp
  LIBRARIES arm_integration_support
  LABELS integration TIMEOUT 600)
target_compile_definitions(arm_physical_arm_integration_tests PRIVATE
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
add_dependencies(arm_physical_arm_integration_tests arm-plant arm-controller armctl)

# An excitation (identification) played by the controller on the physical arm's lockstep plant.
arm_add_gtest(arm_excitation_integration_tests
  SOURCES excitation_test.cpp
  LIBRARIES arm_integration_support armctl_excitation
  LABELS integration TIMEOUT 600)
target_compile_definitions(arm_excitation_integration_tests PRIVATE
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
add_dependencies(arm_excitation_integration_tests arm-plant arm-controller)

# Fault injection (docs/safety.md): kill, stop and resume, two controllers, garbage floods, a lossy link.
add_executable(lossy_lcm_proxy lossy_lcm_proxy.cpp)
target_link_libraries(lossy_lcm_proxy PRIVATE arm::lcm arm_warnings)
arm_add_gtest(arm_fault_injection_tests
  SOURCES fault_injection_test.cpp flood_and_loss_test.cpp hostile_messages.cpp
  LIBRARIES arm_integration_support
  LABELS integration TIMEOUT 300)
target_compile_definitions(arm_fault_injection_tests PRIVATE ARM_LOSSY_PROXY_BIN="$<TARGET_FILE:lossy_lcm_proxy>")
add_dependencies(arm_fault_injection_tests arm-plant arm-controller lossy_lcm_proxy)

# Who may move the arm (docs/safety.md): an attacker process on the bus, key rotation, four arms with their own keys.
add_executable(bus_attacker bus_attacker.cpp)
target_link_libraries(bus_attacker PRIVATE arm::lcm arm::signing arm_warnings)
arm_add_gtest(arm_authentication_tests
  SOURCES authentication_test.cpp
  LIBRARIES arm_integration_support
  LABELS integration TIMEOUT 300)
target_compile_definitions(arm_authentication_tests PRIVATE ARM_BUS_ATTACKER_BIN="$<TARGET_FILE:bus_attacker>")
add_dependencies(arm_authentication_tests arm-plant arm-controller bus_attacker)

# armctl identify on a lockstep arm unlike its config, and the identified config driving the demo's lines.
arm_add_gtest(arm_identify_integration_tests
  SOURCES identify_test.cpp
  LIBRARIES arm_integration_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 900)
target_compile_definitions(arm_identify_integration_tests PRIVATE
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
add_dependencies(arm_identify_integration_tests arm-plant arm-controller armctl)
