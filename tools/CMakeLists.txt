# Operator tools: armctl (the scripts beside this file need no build).
# ArmListener, the view of a running arm that armctl and the tests read (arm_listener/arm_listener.hpp).
add_library(arm_listener STATIC arm_listener/arm_listener.cpp)
add_library(arm::listener ALIAS arm_listener)
target_include_directories(arm_listener PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_listener PUBLIC arm::lcm PRIVATE arm_warnings)

# armctl doctor's checks are a library of their own so that tests can feed them fake readings.
add_library(armctl_doctor STATIC armctl/doctor_checks.cpp armctl/doctor_parsing.cpp armctl/doctor_threads.cpp
  armctl/doctor_process_config.cpp armctl/proc_files.cpp)
target_include_directories(armctl_doctor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_doctor PUBLIC fmt::fmt arm::loop PRIVATE arm::config nlohmann_json::nlohmann_json arm_warnings)

# armctl bridge jog's law, a library of its own so that a test drives it against the simulated arm.
add_library(armctl_jog STATIC armctl/jog_law.cpp)
target_include_directories(armctl_jog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_jog PUBLIC arm::config PRIVATE arm_warnings)

# armctl run's program files, a library of its own so that a test reads them.
add_library(armctl_program STATIC armctl/program_file.cpp)
target_include_directories(armctl_program PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_program PUBLIC arm::lcmtypes PRIVATE tomlplusplus::tomlplusplus arm_warnings)

# An excitation as the ARM_EXCITATION message, and its sending (armctl identify), a library so that tests send one.
add_library(armctl_excitation STATIC armctl/excitation_message.cpp)
target_include_directories(armctl_excitation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_excitation PUBLIC arm::lcm arm::math PRIVATE arm_warnings)

# armctl --arm's reading of a deployment file, a library of its own so that a test reads them.
add_library(armctl_deployment STATIC armctl/deployment_arm.cpp)
target_include_directories(armctl_deployment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_deployment PUBLIC arm::config PRIVATE tomlplusplus::tomlplusplus arm_warnings)

# armctl bench --load's busy processes, a library of its own so that a test starts and stops them.
add_library(armctl_bench_load STATIC armctl/bench_load.cpp)
target_include_directories(armctl_bench_load PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_bench_load PRIVATE arm_warnings)

# armctl identify: its log, recordings, estimation, report and config output, a library of its own for the tests
# (and the LCM log reader, which plot and log2csv use too).
add_library(armctl_identify STATIC armctl/identified_config.cpp armctl/lcm_log_writer.cpp armctl/log_reader.cpp
  armctl/identify_recordings.cpp
  armctl/identify_estimate.cpp armctl/identify_report.cpp)
target_include_directories(armctl_identify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/armctl)
target_link_libraries(armctl_identify PUBLIC arm::math arm::identify arm::lcm armctl_excitation nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt PkgConfig::LCM arm_warnings)

add_executable(armctl
  armctl/main.cpp
  armctl/kinematics_commands.cpp
  armctl/dynamics_command.cpp
  armctl/motion_commands.cpp
  armctl/arm_session.cpp
  armctl/follow_target.cpp
  armctl/operator_commands.cpp
  armctl/program_command.cpp
  armctl/watch_command.cpp
  armctl/bridge_commands.cpp
  armctl/jog_command.cpp
  armctl/run_log.cpp
  armctl/log2csv_command.cpp
  armctl/plot_command.cpp
  armctl/gnuplot_png.cpp
  armctl/identify_plot.cpp
  armctl/identify_run.cpp
  armctl/identify_command.cpp
  armctl/bench_command.cpp
  armctl/bench_stage_result.cpp
  armctl/bench_processes.cpp
  armctl/bench_baseline.cpp
  armctl/bench_turnaround.cpp
  armctl/bench_lockstep.cpp
  armctl/bench_loop.cpp
  armctl/bench_arms.cpp
  armctl/bench_vm.cpp
  armctl/bench_report.cpp
  armctl/lcm_echo.cpp
  armctl/keygen_command.cpp
  armctl/bench_batch.cpp)
target_link_libraries(armctl PRIVATE arm::lcm arm::signing arm::config arm::listener arm::subprocess nlohmann_json::nlohmann_json arm_warnings)
# armctl bench --vm runs stage 3 in the VM harness of this source tree (ARM_RUN_IN_VM overrides it).
target_compile_definitions(armctl PRIVATE ARM_RUN_IN_VM_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/vm/run-in-vm.sh")
target_sources(armctl PRIVATE armctl/doctor_command.cpp armctl/doctor_readings.cpp)
target_link_libraries(armctl PRIVATE armctl_doctor armctl_jog armctl_program armctl_deployment armctl_bench_load
  armctl_excitation armctl_identify)
install(TARGETS armctl RUNTIME DESTINATION bin)
install(PROGRAMS lcm-spy.sh DESTINATION bin RENAME arm-lcm-spy)
