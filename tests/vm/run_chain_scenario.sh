# Sourced by the VM chain tests: runs one guest scenario of the chain (plant --can, bridge, controller,
# armctl) over a real vcan0 and leaves its evidence in $out.
#   run_chain_scenario GUEST_SCRIPT BUILD_DIR MODE [CONFIG]   MODE: vm (qemu, this kernel has no CAN) or --direct
# CONFIG (default arm.toml) is the file of config/ the guest reads: in the VM it is at /etc/arm/CONFIG (beside
# /etc/arm/arm.toml); with --direct the guest's ARM_CONFIG is config/CONFIG.
# Needs $here (tests/vm), $root and $out; exits 1 with the guest's console when the scenario fails.
run_chain_scenario() {
  local guest=$1 build=$2 mode=$3 config=${4:-arm.toml} status=0
  if [ "$mode" = --direct ]; then
    ip link show vcan0 >/dev/null 2>&1 || { echo "no vcan0 here: run tools/vcan.sh up first"; exit 1; }
    PATH="$build/plant:$build/bridge:$build/controller:$build/tools:$PATH" ARM_CONFIG="$root/config/$config" \
      ARM_OUT="$out" ARM_GUEST_HELPERS="$here/guest_helpers.sh" sh "$here/$guest" > "$out/console.log" 2>&1 || status=$?
  else
    bash "$root/tools/vm/install-deps.sh" --check  # tools/test.sh installs them
    bash "$root/tools/vm/run-in-vm.sh" --timeout 600 --quiet --out "$out" \
      --bin "$build/plant/arm-plant" --bin "$build/bridge/arm-bridge" \
      --bin "$build/controller/arm-controller" --bin "$build/tools/armctl" \
      --file "$root/config/arm.toml:/etc/arm/arm.toml" \
      --file "$root/config/$config:/etc/arm/$config" \
      --file "$here/guest_helpers.sh:/usr/local/lib/lcm-arm/guest_helpers.sh" "$here/$guest" || status=$?
  fi
  grep '^\[guest' "$out/console.log" || true
  if [ "$status" -ne 0 ]; then
    echo "FAIL: the guest scenario exited with $status"
    tail -n 60 "$out/console.log"
    exit 1
  fi
}
