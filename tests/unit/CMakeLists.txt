# Unit tests of arm_math: pure maths, no I/O, no processes.
arm_add_gtest(arm_math_tests
  SOURCES
    rototranslation_test.cpp
    kinematics_forward_test.cpp
    kinematics_inverse_test.cpp
    kinematics_inverse_errors_test.cpp
    kinematics_singularities_test.cpp
    seed_model_test.cpp
    velocity_pi_test.cpp
    trapezoidal_profile_test.cpp
    trapezoidal_profile_moving_start_test.cpp
    composite_path_line_test.cpp
    time_scaling_test.cpp
    composite_path_test.cpp
    joint_limits_test.cpp
    joint_control_test.cpp
    torque_guard_test.cpp
    rigid_body_model_structure_test.cpp
    rigid_body_model_newton_euler_test.cpp
    rigid_body_model_integrator_test.cpp
    rigid_body_model_payload_test.cpp
    loop_stability_test.cpp
    momentum_observer_test.cpp
    dynamics_regressor_test.cpp
    fourier_trajectory_test.cpp
  LIBRARIES arm::math)
