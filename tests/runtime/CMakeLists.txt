# Tests of arm_runtime: the config file, the message checks against lcm-gen's wire format, and the
# LCM bus over the in-process "memq://" provider (no network).
arm_add_gtest(arm_runtime_tests
  SOURCES config_test.cpp message_checks_test.cpp lcm_bus_test.cpp command_session_test.cpp latency_test.cpp
  LIBRARIES arm::runtime arm_allocation_counter)
target_compile_definitions(arm_runtime_tests PRIVATE ARM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.toml"
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")

# The status and operator messages' checked decode.
arm_add_gtest(arm_status_checks_tests SOURCES status_checks_test.cpp LIBRARIES arm::runtime arm_allocation_counter)
