#!/usr/bin/env bash
# Starts the lcm-arm processes that this machine runs in a deployment, and supervises them in the
# foreground: each line they print is prefixed with the process name; if one exits, launch.sh reports
# its status, stops the others and exits 1; on Ctrl-C (SIGINT) or SIGTERM it stops them all (SIGTERM,
# then SIGKILL after --stop-timeout) and exits 0 if they all stopped cleanly.
#
#   tools/launch.sh [DEPLOYMENT.toml] [--host NAME] [--lcm-url URL] [--config FILE] [--bin-dir DIR]
#                   [--arg PROCESS=ARG]... [--stop-timeout S] [--dry-run]
#
# Without a file it runs deploy/dev.toml: the whole simulated system on this machine. --host picks the
# machine in the file (default: this host's name; a host "*" matches any). --lcm-url and --config
# override the file; --arg adds one argument to one process (--arg plant=--lockstep). --dry-run prints
# the commands and starts nothing. Binaries come from --bin-dir, else this checkout's build/ (built on
# first use), else PATH.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# wait -n -p (which process ended) is bash 5.1's; Debian 12 has 5.2.
if [ "${BASH_VERSINFO[0]}" -lt 5 ] || { [ "${BASH_VERSINFO[0]}" -eq 5 ] && [ "${BASH_VERSINFO[1]}" -lt 1 ]; }; then
  echo "launch.sh: needs bash 5.1 or later, this is $BASH_VERSION" >&2
  exit 2
fi

deployment=""
host=$(hostname)
lcm_url_override=""
config_override=""
bin_dir=""
stop_timeout=5
dry_run=0
declare -a extra_args=()
usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --host) host=$2; shift 2 ;;
    --lcm-url) lcm_url_override=$2; shift 2 ;;
    --config) config_override=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    --arg) extra_args+=("$2"); shift 2 ;;
    --stop-timeout) stop_timeout=$2; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "launch.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) [ -z "$deployment" ] || { echo "launch.sh: one deployment file only, got '$1'" >&2; exit 2; }
       deployment=$1; shift ;;
  esac
done
[ -n "$deployment" ] || deployment="$root/deploy/dev.toml"
[ -f "$deployment" ] || { echo "launch.sh: no deployment file '$deployment'" >&2; exit 2; }

# The deployment file, read by Python's tomllib: one line per setting, tab-separated.
plan=$(python3 - "$deployment" "$host" <<'PY'
import os, sys, tomllib
path, host = sys.argv[1], sys.argv[2]
PROCESSES = ("plant", "controller", "bridge", "view")
def fail(msg):
    print(f"launch.sh: {path}: {msg}", file=sys.stderr); sys.exit(2)
try:
    with open(path, "rb") as f:
        doc = tomllib.load(f)
except tomllib.TOMLDecodeError as e:
    fail(f"not valid TOML: {e}")
for key in doc:
    if key not in ("lcm_url", "config", "hosts"):
        fail(f"unknown key '{key}' (expected lcm_url, config, hosts)")
for key in ("lcm_url", "config"):
    if not isinstance(doc.get(key, ""), str):
        fail(f"'{key}' must be a string")
hosts = doc.get("hosts")
if not isinstance(hosts, dict) or not hosts:
    fail("no [hosts.NAME] table")
entry = hosts.get(host, hosts.get("*"))
if entry is None:
    fail(f"no host '{host}' (hosts: {', '.join(sorted(hosts))}); pick one with --host")
name = host if host in hosts else "*"
for key in entry:
    if key not in ("processes", "args"):
        fail(f"hosts.{name}: unknown key '{key}' (expected processes, args)")
processes = entry.get("processes", [])
if not isinstance(processes, list) or not processes:
    fail(f"hosts.{name}.processes: expected a non-empty list of {', '.join(PROCESSES)}")
args = entry.get("args", {})
for p in processes:
    if p not in PROCESSES:
        fail(f"hosts.{name}.processes: unknown process '{p}' (expected one of {', '.join(PROCESSES)})")
for p, a in args.items():
    if p not in processes or not isinstance(a, list) or not all(isinstance(x, str) for x in a):
        fail(f"hosts.{name}.args.{p}: expected a list of strings for a process of this host")
config = doc.get("config", "")
if config and not os.path.isabs(config):
    config = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), config))
print("lcm_url\t" + doc.get("lcm_url", ""))
print("config\t" + config)
for p in processes:
    print("\t".join(["process", p] + args.get(p, [])))
PY
)

lcm_url="" config="" processes=()
declare -A process_args=()
while IFS=$'\t' read -r -a fields; do
  case "${fields[0]}" in
    lcm_url) lcm_url=${fields[1]:-} ;;
    config) config=${fields[1]:-} ;;
    process) processes+=("${fields[1]}"); process_args[${fields[1]}]=$(printf '%s\t' "${fields[@]:2}") ;;
  esac
done <<<"$plan"
[ -z "$lcm_url_override" ] || lcm_url=$lcm_url_override
[ -z "$config_override" ] || config=$config_override
for extra in "${extra_args[@]}"; do
  p=${extra%%=*}
  [ -n "${process_args[$p]+set}" ] || { echo "launch.sh: --arg $extra: '$p' does not run on this host (${processes[*]})" >&2; exit 2; }
  process_args[$p]+="${extra#*=}"$'\t'
done

binary_of() {  # the program of a process: --bin-dir, this checkout's build/, then PATH
  local program="arm-$1"
  local candidates=()
  [ -z "$bin_dir" ] || candidates+=("$bin_dir/$program" "$bin_dir/$1/$program")
  [ -n "$bin_dir" ] || candidates+=("$root/build/$1/$program")
  for c in "${candidates[@]}"; do [ -x "$c" ] && { echo "$c"; return 0; }; done
  command -v "$program" || return 1
}

missing=()
[ "$dry_run" = 1 ] || for p in "${processes[@]}"; do binary_of "$p" >/dev/null || missing+=("arm-$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  [ -z "$bin_dir" ] && [ -f "$root/CMakeLists.txt" ] || { echo "launch.sh: cannot find ${missing[*]}" >&2; exit 2; }
  echo "launch.sh: building ${missing[*]} into build/"
  # shellcheck source=tools/deps.sh
  source "$root/tools/deps.sh"
  arm_install_deps
  arm_build "$root" "${missing[@]}"
fi

width=6  # "launch"
for p in "${processes[@]}"; do [ ${#p} -le $width ] || width=${#p}; done
say() { printf "%-${width}s | %s\n" launch "$*"; }

declare -a commands=()
for p in "${processes[@]}"; do
  IFS=$'\t' read -r -a args <<<"${process_args[$p]}" || true
  cmd=("$(binary_of "$p" || echo "arm-$p")")
  [ -z "$config" ] || cmd+=(--config "$config")
  [ -z "$lcm_url" ] || cmd+=(--lcm-url "$lcm_url")
  cmd+=("${args[@]}")
  commands+=("$(printf '%q ' "${cmd[@]}")")
done

shown_url=${lcm_url:-"LCM's default (this host only)"}
say "host '$host', deployment ${deployment#"$root"/}: ${processes[*]}; LCM URL $shown_url"
if [ "$dry_run" = 1 ]; then
  for i in "${!processes[@]}"; do printf '%s\n' "${commands[$i]}"; done
  exit 0
fi

declare -A name_of=()
pids=() prefixers=()
run_dir=$(mktemp -d "${TMPDIR:-/tmp}/lcm-arm-launch.XXXXXX")  # the FIFOs to the prefixers
stopped=0
on_exit() {  # also when launch.sh itself fails: leave no process behind
  [ "$stopped" = 1 ] || for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  rm -rf "$run_dir"
}
trap on_exit EXIT
stopping=0
trap 'stopping=1' INT TERM
for i in "${!processes[@]}"; do
  p=${processes[$i]}
  mkfifo "$run_dir/$p"
  # The prefixer outlives a Ctrl-C, so the last lines of a stopping process still get through.
  ( trap '' INT TERM; exec sed -u "s#^#$(printf "%-${width}s | " "$p")#" <"$run_dir/$p" ) &
  prefixers+=($!)
  eval "exec ${commands[$i]}" >"$run_dir/$p" 2>&1 </dev/null &
  pids+=($!)
  name_of[$!]=$p
  say "started arm-$p (pid $!)"
done

describe() {  # describe STATUS: how a process ended
  if [ "$1" -gt 128 ]; then echo "was killed by signal $(($1 - 128)) (SIG$(kill -l "$1"))"; else echo "exited with status $1"; fi
}

failed=0
while [ "$stopping" = 0 ]; do
  done_pid=""
  status=0
  wait -n -p done_pid "${pids[@]}" || status=$?
  [ -n "${done_pid:-}" ] || continue  # a signal interrupted wait
  say "arm-${name_of[$done_pid]} $(describe "$status") while running: stopping the others"
  failed=1
  live=()
  for pid in "${pids[@]}"; do [ "$pid" = "$done_pid" ] || live+=("$pid"); done
  pids=("${live[@]}")
  break
done
trap '' INT TERM
[ "$failed" = 1 ] || say "stopping ${processes[*]}"

for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
# Whatever has not stopped when the timeout runs out is killed; the statuses below tell which.
( sleep "$stop_timeout"; for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done ) >/dev/null 2>&1 &
killer=$!
for pid in "${pids[@]}"; do
  status=0
  wait "$pid" || status=$?
  if [ "$status" -eq 137 ]; then
    say "arm-${name_of[$pid]} did not stop within ${stop_timeout} s after SIGTERM: killed"
    failed=1
  else
    say "arm-${name_of[$pid]} $(describe "$status")"
    [ "$status" -eq 0 ] || failed=1
  fi
done
stopped=1
kill "$killer" 2>/dev/null || true
wait "$killer" 2>/dev/null || true
wait "${prefixers[@]}" 2>/dev/null || true
if [ "$failed" = 0 ]; then say "all stopped cleanly"; exit 0; fi
exit 1
