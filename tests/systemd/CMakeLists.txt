# The test under a real systemd (issue 32): the Debian package installed and its units run in a VM whose PID 1 is
# systemd (tools/vm/run-in-systemd-vm.sh). 5 to 14 minutes under software emulation, more than CI's 25 minutes
# leave, so it is in a ctest configuration of its own: `ctest -C systemd -L systemd` runs it, and a ctest without
# -C systemd (tools/test.sh, .ci/run) does not see it. tests/systemd/run.sh BUILD_DIR runs it directly.
add_test(NAME systemd.package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${CMAKE_BINARY_DIR} CONFIGURATIONS systemd)
set_tests_properties(systemd.package PROPERTIES LABELS systemd TIMEOUT 1800 PROCESSORS 2
  ENVIRONMENT "ARM_VM_CACHE_DIR=${ARM_VM_CACHE_DIR}")
