# The nodes' safety logic in-process: the plant and controllers on in-memory LCM, on a test clock (no sockets,
# no sleeps, the same run however busy the machine is).
arm_add_gtest(arm_node_tests
  SOURCES node_network.cpp in_process_arm.cpp node_faults_test.cpp node_flood_and_loss_test.cpp
    wall_clock_step_test.cpp controller_status_schedule_test.cpp controller_status_path_test.cpp controller_motion_command_test.cpp controller_program_test.cpp
    controller_excitation_test.cpp controller_status_test.cpp
    ../integration/hostile_messages.cpp
  LIBRARIES arm_plant_core arm_controller_core armctl_excitation
  LABELS unit TIMEOUT 300)
target_include_directories(arm_node_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
