# Unit tests of arm_identify: the excitation, the filtering, the estimation and the validation, in-process.
arm_add_gtest(arm_identify_tests
  SOURCES
    recording_test.cpp
    # the estimation

    # the excitation

  LIBRARIES arm::identify)
