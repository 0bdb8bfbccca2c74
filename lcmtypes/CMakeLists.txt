set(ARM_LCM_FILES
  auth_t.lcm
  joint_state_t.lcm
  joint_command_t.lcm
  pose_target_t.lcm
  joint_target_t.lcm
  controller_status_t.lcm
  plant_status_t.lcm
  bridge_status_t.lcm
  bridge_command_t.lcm
  motion_command_t.lcm
  program_move_t.lcm
  program_t.lcm
  excitation_t.lcm
  drive_torque_t.lcm)
# Installed as share/java/lcm-arm-types-VERSION.jar with the link lcm-arm-types.jar, as Debian names a jar.
lcm_add_types(arm_lcmtypes FILES ${ARM_LCM_FILES} JAR_NAME lcm-arm-types JAR_VERSION ${PROJECT_VERSION})
add_library(arm::lcmtypes ALIAS arm_lcmtypes)
set(ARM_LCMTYPES_PYTHON_DIR ${arm_lcmtypes_PYTHON_DIR} CACHE INTERNAL "")
set(ARM_LCMTYPES_JAR "${arm_lcmtypes_JAR}" CACHE INTERNAL "")
list(TRANSFORM ARM_LCM_FILES REPLACE "\\.lcm$" "" OUTPUT_VARIABLE names)
set(ARM_LCMTYPES_NAMES "${names}" CACHE INTERNAL "the message types of package arm, e.g. joint_state_t")
