# Tests of the controller's logic without I/O (motion_controller), closed in-process over the plant's
# simulated arm: the lecture's model and the physical one.
arm_add_gtest(arm_controller_tests
  SOURCES motion_controller_idle_test.cpp motion_controller_pose_targets_test.cpp
          motion_controller_joint_targets_test.cpp motion_controller_elbow_test.cpp motion_controller_torques_test.cpp
          motion_controller_operator_test.cpp motion_controller_program_test.cpp
          bumpless_test.cpp physical_arm_test.cpp drive_impedance_delay_test.cpp target_intake_test.cpp
          motion_controller_excitation_test.cpp excitation_refusals_test.cpp
  LIBRARIES arm_controller_core arm_plant_core arm_sim_core armctl_excitation)
target_compile_definitions(arm_controller_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
# The reflexes: each trips at its threshold and not below, latches, and allocates nothing on the tick.
arm_add_gtest(arm_reflex_tests
  SOURCES reflexes_test.cpp reflexes_collision_test.cpp reflexes_allocation_test.cpp loop_delay_meter_test.cpp
          reflex_guard_test.cpp
  LIBRARIES arm_reflexes arm_allocation_counter)
# The reflexes on closed-loop runs of both models: nothing trips on the demo, unstable gains trip the oscillation.
arm_add_gtest(arm_reflex_closed_loop_tests
  SOURCES reflexes_closed_loop_test.cpp
  LIBRARIES arm_reflexes arm_controller_core arm_plant_core)
target_compile_definitions(arm_reflex_closed_loop_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
# The reactions, in-process over the simulated arm: a wall, ten ticks of delay, a controller answering late.
arm_add_gtest(arm_reflex_reaction_tests
  SOURCES reflex_reactions_test.cpp
  LIBRARIES arm_reflexes arm_controller_core arm_plant_core)
target_compile_definitions(arm_reflex_reaction_tests PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
