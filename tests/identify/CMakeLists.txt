# Unit tests of arm_identify: the excitation, the filtering, the estimation and the validation, in-process.
arm_add_gtest(arm_identify_tests
  SOURCES
    recording_test.cpp
    reported_torque_test.cpp
    # the estimation
    simulated_runs.cpp
    signal_filter_test.cpp
    base_fit_test.cpp
    consistent_fit_test.cpp
    torque_validation_test.cpp

    # the excitation
    excitation_plan_test.cpp
    excitation_limits_test.cpp

  LIBRARIES arm::identify)

# The excitation's tests plan for the shipped configs' arms, config/arm.toml and config/physical-arm.toml.
target_link_libraries(arm_identify_tests PRIVATE arm::config)
target_compile_definitions(arm_identify_tests PRIVATE ARM_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.toml"
  ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
