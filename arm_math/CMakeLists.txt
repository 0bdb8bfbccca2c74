# arm_math: the arm's maths, pure C++ with no I/O: kinematics, dynamics, trajectories, control laws.
add_library(arm_math
  src/kinematics.cpp
  src/joint_limits.cpp
  src/torque_guard.cpp
  src/seed_model.cpp
  src/rigid_body_model.cpp
  src/dynamics_config.cpp
  src/drive_hold.cpp
  src/velocity_pi.cpp
  src/trapezoidal_profile.cpp
  src/time_scaling.cpp
  src/path_piece.cpp
  src/composite_path.cpp
  src/joint_control.cpp
  src/computed_torque_control.cpp
  src/loop_stability.cpp
  src/inertia_survey.cpp
  src/momentum_observer.cpp
  src/drive_hold_stability.cpp
  src/fourier_trajectory.cpp
  src/dynamics_regressor.cpp)
add_library(arm::math ALIAS arm_math)
target_include_directories(arm_math PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(arm_math PUBLIC Eigen3::Eigen PRIVATE arm_warnings)
