# arm-view: its logic in unit tests; the real processes with a WebSocket client in the integration test. The page
# in a real browser is tests/browser.
arm_add_gtest(arm_view_tests
  SOURCES listen_address_test.cpp outbound_queue_test.cpp frame_pacer_test.cpp page_requests_test.cpp
    frame_json_test.cpp view_node_test.cpp view_assets_test.cpp
  LIBRARIES arm_view_core arm_view_assets nlohmann_json::nlohmann_json)

arm_add_gtest(arm_view_integration_tests
  SOURCES view_integration_test.cpp websocket_client.cpp
  LIBRARIES arm_integration_support Boost::headers nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 300)
target_compile_definitions(arm_view_integration_tests PRIVATE ARM_VIEW_BIN="$<TARGET_FILE:arm-view>")
set_source_files_properties(websocket_client.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(arm_view_integration_tests arm-plant arm-controller arm-view)
