# arm_identify: identification of the arm's dynamics, pure C++ with no I/O: the excitation, the filtering, the
# estimation of the base and the physically consistent parameters, and the validation.
add_library(arm_identify
  src/recording.cpp
  src/reported_torque.cpp
  # the estimation
  src/signal_filter.cpp
  src/filtered_motion.cpp
  src/regression_data.cpp
  src/base_fit.cpp
  src/physical_bounds.cpp
  src/consistent_fit.cpp
  src/torque_validation.cpp

  # the excitation
  src/excitation_limits.cpp
  src/excitation_check.cpp
  src/excitation_fit.cpp
  src/excitation_conditioning.cpp
  src/excitation_planner.cpp

)
add_library(arm::identify ALIAS arm_identify)
target_include_directories(arm_identify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_identify PUBLIC arm::math Eigen3::Eigen PRIVATE arm_warnings)
