# VM tests: they run inside a qemu VM that has a real SocketCAN vcan0 (tools/vm/run-in-vm.sh), because the
# kernel of the build machines and of CI has no CAN. Label "vm": `ctest -L vm` runs only them, `-LE vm` skips them.
# They need the packages of tools/vm/install-deps.sh. A VM keeps both cores of a 2-core machine busy, so each
# test claims 2 processors and ctest -j 2 runs it alone.
get_filename_component(ARM_RUN_IN_VM ${CMAKE_CURRENT_LIST_DIR}/../../tools/vm/run-in-vm.sh ABSOLUTE)
set(ARM_RUN_IN_VM ${ARM_RUN_IN_VM} CACHE INTERNAL "tools/vm/run-in-vm.sh")
# the base initramfs and the unpacked kernel, built on the first run and reused
set(ARM_VM_CACHE_DIR ${CMAKE_BINARY_DIR}/vm-cache CACHE INTERNAL "cache of tools/vm/run-in-vm.sh")

# What every VM test is: label vm, both processors, the shared cache of run-in-vm.sh.
function(arm_vm_test_properties name timeout)
  set_tests_properties(${name} PROPERTIES LABELS vm TIMEOUT ${timeout} PROCESSORS 2
    ENVIRONMENT "ARM_VM_CACHE_DIR=${ARM_VM_CACHE_DIR}")
endfunction()

# arm_add_vm_test(<name> SCRIPT <guest script> [BINS <target>...] [FILES <host>:<guest>...] [TIMEOUT <s>])
# A test whose verdict is the exit status of <guest script> run in the VM, with the binaries of the given
# targets in /usr/local/bin. What the guest writes to /out, and its console.log, land in <name>.out in the
# build directory of the CMakeLists.txt that calls it. Tests that assert on the host side call run-in-vm.sh
# (${ARM_RUN_IN_VM}) from their own script instead, like vcan_smoke.sh.
function(arm_add_vm_test name)
  cmake_parse_arguments(ARG "" "SCRIPT;TIMEOUT" "BINS;FILES" ${ARGN})
  if(NOT ARG_SCRIPT)
    message(FATAL_ERROR "arm_add_vm_test(${name}): SCRIPT is required")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  math(EXPR vm_timeout "${ARG_TIMEOUT} - 20")  # so run-in-vm.sh reports the timeout before ctest kills it
  set(args --timeout ${vm_timeout} --out ${CMAKE_CURRENT_BINARY_DIR}/${name}.out)
  foreach(target IN LISTS ARG_BINS)
    list(APPEND args --bin $<TARGET_FILE:${target}>)
  endforeach()
  foreach(file IN LISTS ARG_FILES)
    list(APPEND args --file ${file})
  endforeach()
  get_filename_component(script ${ARG_SCRIPT} ABSOLUTE)
  add_test(NAME ${name} COMMAND ${ARM_RUN_IN_VM} ${args} ${script})
  arm_vm_test_properties(${name} ${ARG_TIMEOUT})
endfunction()

# arm_add_vm_host_test(<name> <script> <timeout s> [<arg>...]): a test whose script of this folder boots the VM
# itself and checks the guest's evidence on the host.
function(arm_add_vm_host_test name script timeout)
  add_test(NAME ${name} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  arm_vm_test_properties(${name} ${timeout})
endfunction()

arm_add_vm_host_test(vm.vcan_smoke vcan_smoke.sh 300)

# The real-SocketCAN test of issue 3: controller, bridge and the plant's emulated ODrive axes over vcan0,
# checked on the host (can_chain_test.sh). About 2 to 3 minutes under software emulation.
arm_add_vm_host_test(vm.can_chain can_chain_test.sh 900 ${CMAKE_BINARY_DIR})

# Issue 5's CAN faults over a real vcan0: error frames, a rogue node's malformed frames, bus-off, and vcan0
# down (for 10 of the bridge's statuses) and up again, each injected into the running chain; checked on the
# host (can_faults_test.sh).
arm_add_vm_host_test(vm.can_faults can_faults_test.sh 900 ${CMAKE_BINARY_DIR})

# The physical arm (config/physical-arm.toml: rigid-body model, computed torque, one tick of actuation delay)
# over a real vcan0 with the emulated drives free-running, not in lockstep: two moves reach and hold, and the
# loop rate the emulator held is printed (physical_arm_chain_test.sh); or a reflex stops it (moving or holding), named, and it comes to
# rest. No joint ever passes 1.5 times its velocity limit (check_joint_speeds.py).
arm_add_vm_host_test(vm.physical_arm_chain physical_arm_chain_test.sh 900 ${CMAKE_BINARY_DIR})
# The same chain with two busy loops inside the VM, starving the loops of CPU: either the targets are reached, or a
# reflex is named and the arm comes to rest; in no case does a joint pass 1.5 times its velocity limit.
arm_add_vm_host_test(vm.physical_arm_chain_loaded physical_arm_chain_test.sh 900 ${CMAKE_BINARY_DIR})
set_property(TEST vm.physical_arm_chain_loaded APPEND PROPERTY ENVIRONMENT "ARM_CPU_HOGS=2")

# Issue 15's MIT-mode chain over a real vcan0 (mit_chain_test.sh): the physical arm with can.protocol = "mit" and
# the plant emulating MIT drives; the capture is decoded by an independent decoder (check_mit_candump.py), and a
# silent motor must fault the bridge by name. About 3 minutes under emulation.
arm_add_vm_host_test(vm.mit_chain mit_chain_test.sh 900 ${CMAKE_BINARY_DIR})
# MIT mode with the default config (config/arm.toml, can.protocol = "mit" only; mit_default_test.sh), the drives
# free-running: both moves reached and held, or a reflex stops the arm, named, and it comes to rest; no joint ever
# passes 1.5 times its velocity limit.
arm_add_vm_host_test(vm.mit_default_config mit_default_test.sh 900 ${CMAKE_BINARY_DIR})

# The kernel's receive stamps on a real vcan0 (SO_TIMESTAMPNS, carried over to CLOCK_MONOTONIC), which arm-bridge
# stamps each ARM_STATE with: frames read late keep their own, rising times of arrival. A few seconds.
add_executable(can_stamp_probe can_stamp_probe.cpp)
target_link_libraries(can_stamp_probe PRIVATE arm::can arm_warnings)
arm_add_vm_test(vm.can_receive_stamps SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/can_stamps_guest.sh BINS can_stamp_probe
  TIMEOUT 200)

# armctl identify through the bridge and the emulated ODrive drives over a real vcan0 (identify_chain_test.sh): a
# short identification runs to its end and writes a config that loads. About 3 minutes under emulation.
arm_add_vm_host_test(vm.identify_chain identify_chain_test.sh 900 ${CMAKE_BINARY_DIR})
# The VM tests' own checker of the drives' torque reports (check_drive_torques.py), on this machine, with a capture
# and a log it writes: it must pass what the drives sent and fail what they did not.
add_test(NAME ops.check_drive_torques COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_drive_torques_test.py
  ${CMAKE_BINARY_DIR}/lcmtypes/arm_lcmtypes/python)
set_tests_properties(ops.check_drive_torques PROPERTIES LABELS ops TIMEOUT 120)
