# The allocation counter: a test binary that links it counts its heap allocations per thread (allocation_counter.hpp).
# An object library, so that its operator new and malloc always land in the binary.
add_library(arm_allocation_counter OBJECT allocation_counter.cpp)
target_include_directories(arm_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(arm_allocation_counter PRIVATE arm_warnings)
