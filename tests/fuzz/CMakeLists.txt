# Fuzz targets: one per LCM type, through the processes' checked decode, one for the bridge's CAN receive path
# (per protocol), one for what arm-view takes in (a page's request, its channels' bytes), and one for signed
# messages' check and seal. With ARM_FUZZ=ON (clang) each is a libFuzzer binary fuzz_<name> (tools/fuzz.sh runs them). In every
# build each is also a replay binary that runs the committed corpus, tests/fuzz/corpus/<name>, as a test:
# an input that once crashed stays a regression test, in the plain build and under tools/sanitize.sh.
set(ARM_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

# The replay driver, compiled once for every target.
add_library(arm_fuzz_replay_main OBJECT replay_main.cpp)
target_link_libraries(arm_fuzz_replay_main PRIVATE arm_warnings)

# arm_add_fuzz_target(<name> SOURCES <file>... LIBRARIES <target>... [DEFINITIONS <def>...])
# The target's sources compile once, into fuzz_input_<name>, which both its replay binary and its libFuzzer
# binary link.
function(arm_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEFINITIONS" ${ARGN})
  add_library(fuzz_input_${name} OBJECT ${ARG_SOURCES})
  target_link_libraries(fuzz_input_${name} PUBLIC ${ARG_LIBRARIES} PRIVATE arm_warnings)
  target_compile_definitions(fuzz_input_${name} PRIVATE ${ARG_DEFINITIONS})
  if(ARM_FUZZ)
    target_compile_options(fuzz_input_${name} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
  add_executable(fuzz_replay_${name} $<TARGET_OBJECTS:arm_fuzz_replay_main>)
  target_link_libraries(fuzz_replay_${name} PRIVATE fuzz_input_${name})
  add_test(NAME fuzz.corpus.${name} COMMAND fuzz_replay_${name} ${ARM_FUZZ_CORPUS_DIR}/${name})
  set_tests_properties(fuzz.corpus.${name} PROPERTIES LABELS unit TIMEOUT 120)
  if(ARM_FUZZ)
    add_executable(fuzz_${name})
    target_link_libraries(fuzz_${name} PRIVATE fuzz_input_${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY ARM_FUZZ_TARGETS fuzz_${name})
  endif()
endfunction()

foreach(message joint_state_t joint_command_t joint_target_t pose_target_t motion_command_t program_t excitation_t
                drive_torque_t controller_status_t plant_status_t bridge_status_t bridge_command_t)
  arm_add_fuzz_target(lcm_${message} SOURCES lcm_message_fuzz.cpp LIBRARIES arm::lcm
    DEFINITIONS ARM_FUZZ_MESSAGE=${message})
endforeach()

arm_add_fuzz_target(bridge_can SOURCES bridge_can_fuzz.cpp LIBRARIES arm_bridge_core arm::can)
arm_add_fuzz_target(bridge_can_mit SOURCES bridge_can_fuzz.cpp LIBRARIES arm_bridge_core arm::can
  DEFINITIONS ARM_FUZZ_MIT)
arm_add_fuzz_target(view_input SOURCES view_input_fuzz.cpp LIBRARIES arm_view_core nlohmann_json::nlohmann_json)
arm_add_fuzz_target(message_auth SOURCES message_auth_fuzz.cpp LIBRARIES arm::signing)
target_include_directories(fuzz_input_bridge_can PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)
target_include_directories(fuzz_input_bridge_can_mit PRIVATE ${PROJECT_SOURCE_DIR}/tests/can)
if(ARM_FUZZ)
  get_property(fuzz_targets GLOBAL PROPERTY ARM_FUZZ_TARGETS)
  add_custom_target(fuzz_targets DEPENDS ${fuzz_targets})
endif()
