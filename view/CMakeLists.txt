# arm-view: the live view in a browser. The view's logic (snapshot, frames, requests, queues) is a library of its
# own without Boost, for the unit tests; Boost.Beast is compiled in web_server.cpp only.

add_library(arm_view_core asset.cpp arm_snapshot.cpp frame_json.cpp page_requests.cpp outbound_queue.cpp
  listen_address.cpp view_node.cpp)
target_include_directories(arm_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_view_core PUBLIC arm::lcm arm::signing arm::config PRIVATE nlohmann_json::nlohmann_json arm_warnings)

# The page, its script's ES modules and its styles, compiled into the binary so that the view works offline. A
# module not listed here is a 404, which tests/view/view_assets_test.cpp catches from the imports.
set(view_asset_names index.html view.css main.js socket.js requests.js input.js panel.js canvas.js charts.js
  history.js stale.js format.js dom.js)
list(TRANSFORM view_asset_names PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/assets/ OUTPUT_VARIABLE view_asset_files)
string(JOIN "," view_asset_list ${view_asset_names})
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp -DNAMESPACE=arm::view
    -DFUNCTION=embeddedAssets
    -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/assets -DFILES=${view_asset_list} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  DEPENDS ${view_asset_files} ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  COMMENT "Embedding the live view's page" VERBATIM)

# A library of their own, without Boost, so that the unit tests check what arm-view serves.
add_library(arm_view_assets ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
target_link_libraries(arm_view_assets PUBLIC arm_view_core PRIVATE arm_warnings)

add_library(arm_view_server web_server.cpp)
target_include_directories(arm_view_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_view_server PUBLIC arm_view_core Boost::headers PRIVATE arm_warnings)
# Beast's one file builds alone: in a unity batch it would be rebuilt with every change to its neighbours.
set_source_files_properties(web_server.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_executable(arm-view main.cpp)
target_link_libraries(arm-view PRIVATE arm_view_server arm_view_assets nlohmann_json::nlohmann_json arm_warnings)
install(TARGETS arm-view RUNTIME DESTINATION bin)
