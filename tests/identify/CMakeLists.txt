# Unit tests of arm_identify: the excitation, the filtering, the estimation and the validation, in-process.
arm_add_gtest(arm_identify_tests
  SOURCES
    recording_test.cpp
    # the estimation
    simulated_runs.cpp
    signal_filter_test.cpp
    base_fit_test.cpp
    consistent_fit_test.cpp
    torque_validation_test.cpp

    # the excitation

  LIBRARIES arm::identify)
