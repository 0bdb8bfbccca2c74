# Tests of the controller's logic without I/O (motion_controller), closed in-process over the plant's
# simulated arm: the lecture's model and the physical one.
arm_add_gtest(arm_controller_tests
  SOURCES motion_controller_idle_test.cpp motion_controller_pose_targets_test.cpp
          motion_controller_joint_targets_test.cpp motion_controller_elbow_test.cpp motion_controller_torques_test.cpp
          motion_controller_operator_test.cpp motion_controller_program_test.cpp
          bumpless_test.cpp physical_arm_test.cpp drive_impedance_delay_test.cpp target_intake_test.cpp
  LIBRARIES arm_controller_core arm_plant_core arm_sim_core)
target_compile_definitions(arm_controller_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
