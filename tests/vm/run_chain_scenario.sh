# shellcheck shell=bash
# Sourced by the VM chain tests (each sets $here, tests/vm, first): how each starts, and one guest scenario of the
# chain (plant --can, bridge, controller, armctl) over a real vcan0.
#   chain_test_start "$@"                    the test's own arguments: BUILD_DIR [--direct]
#   run_chain_scenario GUEST_SCRIPT [CONFIG]  runs it and leaves its evidence in $out
#   fail MESSAGE                             the test's verdict: FAIL, exit 1
#   check_joint_speeds LIMIT [FACTOR]        no joint passed FACTOR (1.5) x LIMIT rad/s; after a reflex, it came to rest
#   check_reflex_named WATCH-LOG             the controller's status names the reflex that ended the moves
#   pass_if_reflex WATCH-LOG WHAT            after check_joint_speeds: a reflex ended the moves, named: PASS, exit 0

# Sets root (the source tree), build (BUILD_DIR, absolute), mode (vm: in qemu, this kernel has no CAN; --direct: on
# this machine's own vcan0, tools/vcan.sh up) and out, where the evidence goes: ARM_KEEP_OUT=DIR (or ARM_VM_OUT, an
# older name) keeps it in DIR, else a temporary directory is removed at exit.
chain_test_start() {
  root=$(cd "$here/../.." && pwd)
  build=$(cd "${1:?usage: $(basename "$0") BUILD_DIR [--direct]}" && pwd)
  mode=${2:-vm}
  local keep=${ARM_KEEP_OUT:-${ARM_VM_OUT:-}}
  if [ -n "$keep" ]; then
    out=$keep
    mkdir -p "$out"
  else
    out=$(mktemp -d)
    trap 'rm -rf "$out"' EXIT
  fi
}

fail() { echo "FAIL: $*"; exit 1; }

# From the guest's $out/states.lcm (every ARM_STATE), each joint's speed over 10 ms windows of the states' own stamps
# (check_joint_speeds.py). Sets outcome: "reached", or "reflex" (move_or_reflex in the guest wrote it), after which the
# last half second must be at rest.
check_joint_speeds() {
  "$build/tools/armctl" log2csv "$out/states.lcm" -o "$out/states.csv" > "$out/log2csv.txt" 2>&1 ||
    fail "armctl log2csv of the guest's states: $(cat "$out/log2csv.txt")"
  outcome=$(cat "$out/outcome.txt")
  local rest=()
  [ "$outcome" = reflex ] && rest=(--rest-last-s 0.5 --rest-rad-s 0.1)
  python3 "$here/check_joint_speeds.py" "$out/states.csv" --limit "$1" --factor "${2:-1.5}" "${rest[@]}" ||
    fail "the joints' speeds (states.csv)"
}

check_reflex_named() {
  grep -q '| fault ' "$1" && grep -q 'reflex ' "$1" ||
    fail "a reflex ended the moves, but the controller's status does not name it: $(cat "$1")"
  echo "reflex: $(sed 's/.*| \(reflex [^|]*\)|.*/\1/' "$1")"
}

pass_if_reflex() {
  [ "$outcome" = reflex ] || return 0
  check_reflex_named "$1"
  echo "PASS: $2: a reflex stopped it, named, and it came to rest"
  exit 0
}

# CONFIG (default arm.toml) is the file of config/ the guest reads: in the VM it is at /etc/arm/CONFIG (beside
# /etc/arm/arm.toml); with --direct the guest's ARM_CONFIG is config/CONFIG. Exits 1 with the guest's console when
# the scenario fails.
run_chain_scenario() {
  local guest=$1 config=${2:-arm.toml} status=0
  if [ "$mode" = --direct ]; then
    ip link show vcan0 >/dev/null 2>&1 || { echo "no vcan0 here: run tools/vcan.sh up first"; exit 1; }
    PATH="$build/plant:$build/bridge:$build/controller:$build/tools:$PATH" ARM_CONFIG="$root/config/$config" \
      ARM_OUT="$out" ARM_GUEST_HELPERS="$here/guest_helpers.sh" sh "$here/$guest" > "$out/console.log" 2>&1 || status=$?
  else
    bash "$root/tools/vm/install-deps.sh" --check  # tools/test.sh installs them
    # ARM_CPU_HOGS=N: the guest runs N busy loops beside the chain (physical_arm_chain_guest.sh reads the file).
    echo "${ARM_CPU_HOGS:-0}" > "$out/cpu-hogs"
    bash "$root/tools/vm/run-in-vm.sh" --timeout 600 --quiet --out "$out" --file "$out/cpu-hogs:/etc/arm/cpu-hogs" \
      --bin "$build/plant/arm-plant" --bin "$build/bridge/arm-bridge" \
      --bin "$build/controller/arm-controller" --bin "$build/tools/armctl" --bin "$(command -v lcm-logger)" \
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
