# package_guest_keys.sh: step 6 of package_guest.sh (sourced): the key handed to the units by LoadCredential= is
# used (a signed move works, an unsigned sender is refused), and a rotation under systemd: as the credential is
# copied at each start, each step of docs/deploying.md's rotation is a key.conf naming other files and a restart of
# the units one at a time.
# shellcheck shell=bash disable=SC2154,SC2034  # guest_lib.sh's and package_guest.sh's (armctl_key is arm()'s)
log "6. a key by LoadCredential=: signed moves work, unsigned ones are refused; the key rotated under systemd"
key_conf() {  # key_conf UNIT CREDENTIAL:FILE...: the unit's key.conf drop-in (docs/deploying.md, "Keys")
  local unit=$1; shift
  mkdir -p "/etc/systemd/system/$unit.service.d"
  { echo "[Service]"; printf 'LoadCredential=%s\n' "$@"; } > "/etc/systemd/system/$unit.service.d/key.conf"
}
keyed_units=(arm-plant@arm1 arm-controller@arm1)
restart_one_by_one() {  # restart_one_by_one WHAT: each keyed unit in turn, each running again before the next
  local unit
  systemctl daemon-reload
  for unit in "${keyed_units[@]}"; do
    systemctl restart "$unit"
    wait_for 60 systemctl is-active -q "$unit" || { fail "$1: $unit did not start again"; return 1; }
  done
  wait_for 90 watch_shows "| idle " || { fail "$1: the controller is not idle: $(cat "$out/watch-last.txt")"; return 1; }
}
use_key() { armctl_key=(--set "security.key_file=\"$1\""); }  # armctl signs with this key file
# key_ids: "SIGNING ACCEPTED" as the statuses in the last watch line show them; one line when they all agree.
key_ids() {
  grep -o 'signed, key [0-9a-f]*\( (also accepts [0-9a-f]*)\)\{0,1\}' "$out/watch-last.txt" |
    sed 's/signed, key \([0-9a-f]*\)\( (also accepts \([0-9a-f]*\))\)\{0,1\}/\1 \3/' | sort -u
}

keys=/etc/lcm-arm/keys
for unit in "${keyed_units[@]}"; do key_conf "$unit" "arm-key:$keys/arm1.key"; done
use_key "$keys/arm1.key"
restart_one_by_one "key by LoadCredential" && pass "plant and controller restarted with the key"
check "their statuses say signed" grep -q "signed, key" "$out/watch-last.txt"
old_id=$(key_ids | cut -d' ' -f1)
log "key id $old_id"
check "a signed move works" move_joints move-signed.log 10 20 -30
armctl_key=()
check "an unsigned move is refused" bash -c "! armctl --config $cfg move-joints 0 0 0 --timeout 15 >> $out/move-unsigned.log 2>&1"
check "the controller logs the unsigned target" journal_has arm-controller@arm1 "unsigned"

# The rotation of docs/deploying.md, "Rotating a key under systemd": each step names other files in key.conf, then
# restarts the units one at a time.
armctl keygen "$keys/arm1.next.key" > /dev/null
use_key "$keys/arm1.key"
for unit in "${keyed_units[@]}"; do key_conf "$unit" "arm-key:$keys/arm1.key" "arm-accept-key:$keys/arm1.next.key"; done
restart_one_by_one "rotation 1 (accept the next key)"
next_id=$(key_ids | cut -d' ' -f2)
check "rotation 1: signing with the old key, accepting the next" test -n "$next_id" -a "$(key_ids)" = "$old_id $next_id"
for unit in "${keyed_units[@]}"; do key_conf "$unit" "arm-key:$keys/arm1.next.key" "arm-accept-key:$keys/arm1.key"; done
use_key "$keys/arm1.next.key"
restart_one_by_one "rotation 2 (sign with the next key)"
check "rotation 2: signing with the next key, accepting the old" test "$(key_ids)" = "$next_id $old_id"
check "rotation 2: a move signed with the next key" move_joints move-rotated.log 20 -20 10
for unit in "${keyed_units[@]}"; do key_conf "$unit" "arm-key:$keys/arm1.next.key"; done
restart_one_by_one "rotation 3 (the old key no longer accepted)"
check "rotation 3: the next key alone" test "$(key_ids)" = "$next_id "
check "rotation 3: a move signed with the old key is refused" \
  bash -c "! armctl --config $cfg --set 'security.key_file=\"$keys/arm1.key\"' move-joints 0 0 0 --timeout 15 >> $out/move-old-key.log 2>&1"
check "the controller logs the old key's bad MAC" journal_has arm-controller@arm1 "bad MAC"
arm_key=$keys/arm1.next.key  # the arm's key from now on
