#!/bin/sh
# Runs inside the VM: the kernel's receive stamps of SocketCAN frames, as arm-bridge stamps ARM_STATE with them
# (can_stamp_probe.cpp holds the checks).
exec can_stamp_probe
