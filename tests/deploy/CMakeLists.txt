# Deploying it (label "ops"): armctl doctor, tools/launch.sh, the deploy/ files, and the multi-host
# run in network namespaces. The namespace tests need root and iproute2's ip; without
# them they print why and report "skipped" (exit 77).
arm_add_gtest(doctor_checks_test SOURCES doctor_checks_test.cpp doctor_threads_test.cpp LIBRARIES armctl_doctor LABELS ops)

arm_add_gtest(launch_tests SOURCES launch_test.cpp LIBRARIES arm_integration_support LABELS ops TIMEOUT 300)
target_compile_definitions(launch_tests PRIVATE
  ARM_LAUNCH_SH="${PROJECT_SOURCE_DIR}/tools/launch.sh"
  ARM_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  ARM_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(launch_tests arm-plant arm-controller arm-bridge arm-view armctl)

add_test(NAME ops.doctor_netns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/doctor_netns_test.sh $<TARGET_FILE:armctl>)
set_tests_properties(ops.doctor_netns PROPERTIES LABELS ops TIMEOUT 120 SKIP_RETURN_CODE 77)

add_test(NAME ops.multihost COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ops.multihost PROPERTIES LABELS ops TIMEOUT 300 SKIP_RETURN_CODE 77)

add_test(NAME ops.systemd_units COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_test.sh
  ${ARM_UNITS_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(ops.systemd_units PROPERTIES LABELS ops TIMEOUT 120 SKIP_RETURN_CODE 77)

# The Debian package's files, control fields, units and lintian (tools/package.sh --check), on the newest
# build/lcm-arm_*.deb. Building one is a second, Release build of its own, which CI's 25 minutes have no room for:
# they run in a configuration of their own, after tools/package.sh: ctest -C package -L package.
add_test(NAME package.contents COMMAND ${PROJECT_SOURCE_DIR}/tools/package.sh --check CONFIGURATIONS package)
set_tests_properties(package.contents PROPERTIES LABELS package TIMEOUT 120 SKIP_RETURN_CODE 77)
# Its install, upgrade, remove and purge into a directory (dpkg --root), on the same package.
add_test(NAME package.lifecycle COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_lifecycle_test.sh CONFIGURATIONS package)
set_tests_properties(package.lifecycle PROPERTIES LABELS package TIMEOUT 120 SKIP_RETURN_CODE 77)

# tools/demo.sh redirected to a file keeps the whole run; and the demo of the physical arm (rigid body,
# computed torque, a tick of actuation delay) reaches every target.
add_test(NAME ops.demo_output COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_output_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(ops.demo_output PROPERTIES LABELS ops TIMEOUT 300)
add_test(NAME ops.demo_physical_arm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/demo_output_test.sh ${CMAKE_BINARY_DIR}
  ${PROJECT_SOURCE_DIR}/config/physical-arm.toml 7888)
set_tests_properties(ops.demo_physical_arm PROPERTIES LABELS ops TIMEOUT 300)
