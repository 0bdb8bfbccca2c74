# arm_signing: signed messages ([security] key_file): the MAC and replay checks the bus is given, and the key files
# with their watcher.
add_library(arm_signing
  src/message_auth.cpp
  src/key_file.cpp
  src/key_ring.cpp)
add_library(arm::signing ALIAS arm_signing)
target_include_directories(arm_signing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_signing PUBLIC arm::lcm arm::config PkgConfig::SODIUM Threads::Threads PRIVATE arm_warnings)
