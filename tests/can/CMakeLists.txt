# Unit tests of arm_can: golden CAN frames worked out by hand from ODrive's CAN Simple documentation and from the
# MIT-mode firmware's formulas, the joint <-> motor mapping, bus load, candump logs and error frames; the ODrive
# emulator of arm-plant --can and arm-bridge's watchdogs and fault paths, in-process over a fake CAN bus
# (fake_can_bus.hpp) and LCM memq://.
arm_add_gtest(arm_can_tests
  SOURCES odrive_cansimple_encode_test.cpp odrive_cansimple_decode_test.cpp odrive_cansimple_reject_test.cpp
          odrive_cansimple_words_test.cpp joint_mapping_test.cpp bus_load_test.cpp candump_log_test.cpp
          odrive_emulator_test.cpp bridge_arming_test.cpp bridge_commands_test.cpp bridge_watchdogs_test.cpp
          bridge_faults_test.cpp bridge_interface_test.cpp bridge_safety_test.cpp bridge_clock_test.cpp
          can_plant_node_test.cpp mit_mode_test.cpp mit_bridge_test.cpp mit_emulator_test.cpp bridge_impedance_test.cpp impedance_chain_test.cpp own_hold_chain_test.cpp bridge_bring_up_test.cpp bus_load_protocols_test.cpp
          bridge_auth_test.cpp receive_time_test.cpp can_link_test.cpp arming_supervisor_test.cpp
          odrive_torques_test.cpp drive_torque_chain_test.cpp
  LIBRARIES arm::can arm_bridge_core arm_plant_core)
