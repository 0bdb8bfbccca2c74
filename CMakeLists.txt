cmake_minimum_required(VERSION 3.22)
project(lcm_arm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the tests" ON)
option(ARM_WERROR "Treat warnings as errors" OFF)
option(BUILD_BENCHMARKS "Build the micro-benchmarks (needs Google Benchmark)" ON)
option(ARM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; tools/fuzz.sh)" OFF)
option(ARM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (ARM_FUZZ turns it on)" OFF)
if(ARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARM_FUZZ=ON needs clang: cmake -DCMAKE_CXX_COMPILER=clang++ (tools/fuzz.sh does it)")
  endif()
  # libFuzzer's coverage hooks go into what the fuzz targets run (see the end of this file), not into the tests
  # that share this build (tools/sanitize.sh): they slow every compile, and the tests gain nothing from them.
  set(ARM_SANITIZE ON)
endif()
if(ARM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LcmTypes)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Beast, header-only: arm-view's server
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)  # crypto_auth: signed messages
find_package(Threads REQUIRED)  # the key files' watcher

add_library(arm_warnings INTERFACE)
target_compile_options(arm_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<BOOL:${ARM_WERROR}>:-Werror>)

add_subdirectory(lcmtypes)
add_subdirectory(arm_math)
add_subdirectory(arm_identify)
add_subdirectory(arm_loop)
add_subdirectory(arm_lcm)
add_subdirectory(arm_config)
add_subdirectory(arm_signing)
add_subdirectory(arm_safety)
add_subdirectory(arm_can)
add_subdirectory(arm_subprocess)
add_subdirectory(plant)
add_subdirectory(controller)
add_subdirectory(bridge)
add_subdirectory(sim)
add_subdirectory(view)
add_subdirectory(tools)

# The files beyond the programs that an install holds, and the Debian package (tools/package.sh).
include(Package)

if(BUILD_TESTING)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ARM_FUZZ)
  # The code the fuzz targets reach; tests/fuzz instruments the targets' own sources. They add -fsanitize=fuzzer
  # (the driver) when linking.
  foreach(covered arm_math arm_loop arm_lcm arm_config arm_signing arm_safety arm_can arm_bridge_core arm_view_core)
    target_compile_options(${covered} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()

# After enable_testing(), so that the benchmarks' ctest smoke run is registered.
if(BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found (libbenchmark-dev): the micro-benchmarks are not built")
  endif()
endif()
