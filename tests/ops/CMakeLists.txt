# Operating tests (label "ops"): lcm-spy with our types, recording, replaying and plotting a run, and the
# docs' links.
set(types_header ${CMAKE_CURRENT_BINARY_DIR}/all_lcm_types.hpp)
set(includes "")
set(entries "")
foreach(name IN LISTS ARM_LCMTYPES_NAMES)
  string(APPEND includes "#include <arm/${name}.hpp>\n")
  string(APPEND entries " ARM_LCM_TYPE(${name})")
endforeach()
file(CONFIGURE OUTPUT ${types_header} CONTENT
  "// Generated from lcmtypes/CMakeLists.txt: every message type of package arm.\n#pragma once\n@includes@#define ARM_ALL_LCM_TYPES@entries@\n"
  @ONLY)
list(LENGTH ARM_LCMTYPES_NAMES type_count)

add_executable(lcm_type_fingerprints lcm_type_fingerprints.cpp)
target_include_directories(lcm_type_fingerprints PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(lcm_type_fingerprints PRIVATE arm::lcmtypes arm_warnings)

# The real lcm-logger and lcm-logplayer (liblcm-bin) around the lockstep arm, and gnuplot (gnuplot-nox).
arm_add_gtest(arm_log_tests
  SOURCES log_plot_test.cpp
  LIBRARIES arm_integration_support
  LABELS ops TIMEOUT 300)
add_dependencies(arm_log_tests armctl arm-plant arm-controller)

if(ARM_LCMTYPES_JAR)
  set(classes ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(java_sources ${CMAKE_CURRENT_SOURCE_DIR}/SpyTypeCheck.java ${CMAKE_CURRENT_SOURCE_DIR}/SpyProbe.java)
  add_custom_command(
    OUTPUT ${classes}/SpyTypeCheck.class ${classes}/SpyProbe.class
    COMMAND ${CMAKE_COMMAND} -E make_directory ${classes}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${classes} ${java_sources}
    DEPENDS ${java_sources}
    COMMENT "javac: lcm-spy test probes"
    VERBATIM)
  add_custom_target(arm_spy_probes ALL DEPENDS ${classes}/SpyTypeCheck.class ${classes}/SpyProbe.class)

  arm_add_gtest(arm_spy_tests
    SOURCES lcm_spy_test.cpp virtual_display.cpp
    LIBRARIES arm_integration_support
    LABELS ops TIMEOUT 300)
  target_compile_definitions(arm_spy_tests PRIVATE
    ARM_LCM_SPY_SCRIPT="${PROJECT_SOURCE_DIR}/tools/lcm-spy.sh"
    ARM_SPY_TEST_CLASSES="${classes}"
    ARM_TYPE_FINGERPRINTS_BIN="$<TARGET_FILE:lcm_type_fingerprints>"
    ARM_LCM_TYPE_COUNT=${type_count}
    LCM_JAR_PATH="${LCM_JAR}")
  add_dependencies(arm_spy_tests arm_spy_probes arm_lcmtypes_jar lcm_type_fingerprints arm-plant arm-controller)
else()
  # Only a machine without a JDK gets here (CI has one): say so in the test results instead of passing.
  add_test(NAME ops.lcm_spy COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: no JDK or lcm.jar (Debian packages default-jdk-headless liblcm-java), so no types jar for lcm-spy")
  set_tests_properties(ops.lcm_spy PROPERTIES LABELS ops SKIP_REGULAR_EXPRESSION "SKIPPED")
endif()

# Every relative link in README.md and docs/*.md points at an existing file, and every #anchor at a heading.
add_test(NAME ops.docs_links COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(ops.docs_links PROPERTIES LABELS ops TIMEOUT 60)

# armctl run's program files.
arm_add_gtest(program_file_test SOURCES program_file_test.cpp LIBRARIES armctl_program LABELS unit)
target_compile_definitions(program_file_test PRIVATE ARM_DEMO_PROGRAM="${PROJECT_SOURCE_DIR}/config/programs/demo-program.toml")

# armctl identify's config output and its LCM log.
arm_add_gtest(identified_config_test SOURCES identified_config_test.cpp
  LIBRARIES armctl_identify arm::config PkgConfig::LCM LABELS unit)
target_compile_definitions(identified_config_test PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml"
  ARM_LECTURE_CONFIG="${PROJECT_SOURCE_DIR}/config/arm.toml")

# armctl identify --from-log: logs of a simulated arm, good and bad.
arm_add_gtest(identify_from_log_test SOURCES identify_from_log_test.cpp
  LIBRARIES armctl_identify arm::config PkgConfig::LCM LABELS unit TIMEOUT 300)
target_compile_definitions(identify_from_log_test PRIVATE ARM_PHYSICAL_CONFIG="${PROJECT_SOURCE_DIR}/config/physical-arm.toml")
