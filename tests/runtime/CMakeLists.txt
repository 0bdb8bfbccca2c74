# Tests of arm_config, arm_lcm, arm_loop, arm_signing and arm_safety: the config file, the message checks against lcm-gen's wire format, and the
# LCM bus over the in-process "memq://" provider (no network).
arm_add_gtest(arm_runtime_tests
  SOURCES config_defaults_test.cpp config_every_key_test.cpp config_text_test.cpp config_overrides_test.cpp
          config_errors_test.cpp config_renamed_keys_test.cpp config_reference_test.cpp
          message_wire_layout_test.cpp message_hostile_bytes_test.cpp message_fuzz_test.cpp
          message_content_checks_test.cpp message_drops_and_order_test.cpp
          lcm_bus_test.cpp command_gate_test.cpp loop_clock_test.cpp deadline_test.cpp latency_test.cpp message_auth_test.cpp
          loop_watch_test.cpp
  LIBRARIES arm::loop arm::lcm arm::signing arm::safety arm::config arm_allocation_counter)
target_compile_definitions(arm_runtime_tests PRIVATE ARM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.toml"
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml"
  ARM_CONFIG_REFERENCE="${PROJECT_SOURCE_DIR}/docs/configuration.md")
# The config reader's own list of keys (arm_config/src/config/key_catalog.hpp), which the tests check against.
target_include_directories(arm_runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/arm_config/src)

# The status and operator messages' checked decode.
arm_add_gtest(arm_status_checks_tests SOURCES status_checks_test.cpp LIBRARIES arm::lcm arm_allocation_counter)
