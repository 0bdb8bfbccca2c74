# arm-view's page in a real browser: node runs view.test.mjs, which drives Debian's chromium with playwright-core
# (package.json; tools/test.sh runs npm ci here) against the real processes. lcm_tap lets it hear LCM.
add_executable(lcm_tap lcm_tap.cpp)
target_link_libraries(lcm_tap PRIVATE arm::lcm nlohmann_json::nlohmann_json arm_warnings)

add_test(NAME browser.arm_view
  COMMAND ${CMAKE_COMMAND} -E env
    ARM_BUILD_DIR=${PROJECT_BINARY_DIR}
    ARM_CONFIG=${PROJECT_SOURCE_DIR}/config/arm.toml
    ARM_LCM_PORT=7906
    ARM_ARTIFACT_DIR=${CMAKE_CURRENT_BINARY_DIR}/artifacts
    ${CMAKE_CURRENT_SOURCE_DIR}/run-browser-test.sh
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(browser.arm_view PROPERTIES LABELS "browser;integration" TIMEOUT 480)
