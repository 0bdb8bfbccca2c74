#pragma once
// One reader per section of the config file, each in its own read_<section>.cpp; a process's own section is read
// beside that process (readPlant, readController and readBridge: plant_config.hpp and the others, through
// config.hpp). A reader takes its table (absent tables read as empty), fills its part of the config over the
// defaults, checks each key on its own and refuses keys it does not know. Checks that span several keys are in
// validate.cpp.
#include "arm_config/config.hpp"
#include "arm_config/table_reader.hpp"

namespace arm {

void readLcm(TableReader lcm, LcmConfig& out);
void readLoop(TableReader loop, LoopConfig& out);
void readArm(TableReader arm, ArmGeometry& geometry, JointLimits& limits);
// The models take the link lengths from [arm] and their period from [loop]: read those first.
void readDynamics(TableReader dynamics, const ArmGeometry& geometry, const LoopConfig& loop, DynamicsConfig& out);
void readCan(TableReader can, CanConfig& out);
void readSafety(TableReader safety, SafetyConfig& out);
void readRealtime(TableReader realtime, RealtimeConfig& out);
void readSecurity(TableReader security, SecurityConfig& out);

// The checks that span keys, over the whole config once every section is read. Throws ConfigError.
void validate(const SystemConfig& config);

}  // namespace arm
