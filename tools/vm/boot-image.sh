# boot-image.sh: the helpers that make run-in-vm.sh's boot images: files and ELF binaries with the libraries
# they load, kernel modules with their dependencies, the cpio archive, and the kernel's uncompressed PVH image.
# Sourced by run-in-vm.sh; uses its die, $moddir (the kernel's modules) and $strip_cmd (strip, or "").
# shellcheck shell=bash disable=SC2154  # $moddir and $strip_cmd are run-in-vm.sh's

declare -A copied=()
add_file() {  # add_file ROOT SRC DEST [strip]: copy SRC (symlinks followed) to ROOT/DEST, once per ROOT
  local root=$1 src=$2 dest=$3 how=${4:-}
  [ -n "${copied["$root|$dest"]:-}" ] && return 0
  mkdir -p "$root$(dirname "$dest")"
  # Debug sections only make the initramfs bigger (a RelWithDebInfo binary is 20 times its stripped size,
  # and unpacking it costs seconds under TCG). strip fails on what is not ELF: that is copied as it is.
  if [ "$how" = strip ] && [ -n "$strip_cmd" ] &&
     "$strip_cmd" --strip-debug -o "$root$dest" "$src" 2>/dev/null; then
    chmod --reference="$src" "$root$dest"
  else
    cp -L --preserve=mode "$src" "$root$dest" || die "cannot copy $src"
  fi
  copied["$root|$dest"]=1
}
add_elf() {  # add_elf ROOT SRC DEST [strip]: add_file, plus every shared library and the loader ldd lists for SRC
  local root=$1 src=$2 dest=$3 how=${4:-} out lib
  add_file "$root" "$src" "$dest" "$how"
  out=$(LC_ALL=C ldd "$src" 2>/dev/null) || return 0  # static binaries and scripts need nothing more
  if grep -q 'not found' <<<"$out"; then
    die "$src: ldd cannot resolve all of its libraries:"$'\n'"$out"
  fi
  while read -r lib; do
    [ -n "$lib" ] && add_file "$root" "$lib" "$lib" "$how"
  done < <(awk '$2 == "=>" && $3 ~ /^\// { print $3; next } $1 ~ /^\// { print $1 }' <<<"$out")
}

resolve_modules() {  # resolve_modules NAME...: module files (relative to $moddir), dependencies first
  awk -v want="$*" -v builtin="$moddir/modules.builtin" '
    function norm(p,   b) { b = p; sub(/.*\//, "", b); sub(/\.ko(\.(xz|zst|gz))?$/, "", b); gsub(/_/, "-", b); return b }
    function visit(n,   k, d, i) {
      if (n in done) return
      done[n] = 1
      if (!(n in file)) {
        if (!(n in isbuiltin)) { print "MISSING " n; bad = 1 }
        return
      }
      k = split(deps[n], d, " ")
      for (i = 1; i <= k; i++) visit(d[i])
      print file[n]
    }
    BEGIN { while ((getline line < builtin) > 0) isbuiltin[norm(line)] = 1 }
    {
      p = $1; sub(/:$/, "", p); n = norm(p); file[n] = p; deps[n] = ""
      for (i = 2; i <= NF; i++) deps[n] = deps[n] " " norm($i)
    }
    END {
      k = split(want, w, " ")
      for (i = 1; i <= k; i++) { x = w[i]; gsub(/_/, "-", x); visit(x) }
      exit bad
    }' "$moddir/modules.dep"
}

add_module() {  # add_module ROOT RELPATH LIST: copy a module, decompressed (busybox insmod wants a plain .ko)
  local root=$1 rel=$2 list=$3 plain
  plain=${rel%.xz}; plain=${plain%.zst}; plain=${plain%.gz}
  mkdir -p "$root$moddir/$(dirname "$plain")"
  case $rel in
    *.xz) xz -dc "$moddir/$rel" > "$root$moddir/$plain" ;;
    *.zst) command -v zstd >/dev/null || die "need zstd to unpack $rel"; zstd -qdc "$moddir/$rel" > "$root$moddir/$plain" ;;
    *.gz) gzip -dc "$moddir/$rel" > "$root$moddir/$plain" ;;
    *) cp "$moddir/$rel" "$root$moddir/$plain" ;;
  esac
  echo "$moddir/$plain" >> "$root/etc/vm/$list"
}

make_cpio() {  # make_cpio ROOT OUTFILE: gzip-compressed newc archive of ROOT, everything owned by root
  (cd "$1" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc --owner=0:0 --quiet) | gzip -1 -n > "$2.part"
  mv -f "$2.part" "$2"
}

fingerprint() {  # fingerprint FILE...: name, size and mtime of each FILE and of every library it loads
  local files
  files=$( { printf '%s\n' "$@"; readlink -f "$@"
             LC_ALL=C ldd "$@" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// { print $3 } $1 ~ /^\/.*[^:]$/ { print $1 }'
           } | sort -u)
  tr '\n' '\0' <<<"$files" | xargs -0 stat -L -c '%n %s %Y'
}

extract_vmlinux() {  # extract_vmlinux BZIMAGE OUT: the uncompressed ELF kernel, if it can boot by PVH
  # Booting the ELF through its PVH entry skips the kernel's self-decompression, which takes ~4 s under TCG.
  local bz=$1 out=$2 off
  off=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$bz" | head -n 1 | cut -d: -f1) || true
  [ -n "$off" ] || return 1
  tail -c +"$((off + 1))" "$bz" | xz -dcq > "$out.part" 2>/dev/null || true  # trailing data makes xz complain
  # an ELF file with the Xen PVH entry note (namesz 4, type XEN_ELFNOTE_PHYS32_ENTRY = 18, "Xen")
  if [ "$(head -c 4 "$out.part" | od -An -c | tr -d ' ')" = '177ELF' ] &&
     LC_ALL=C grep -qaP '\x04\x00\x00\x00[\x04\x08]\x00\x00\x00\x12\x00\x00\x00Xen\x00' "$out.part"; then
    mv -f "$out.part" "$out"
  else
    rm -f "$out.part"
    return 1
  fi
}

# make_vm_workspace NAME: a temporary directory for one run, in $tmp, removed with everything the run started (qemu,
# its console's reader, its timer) when the script exits or is interrupted; first it removes those of earlier runs
# that were killed with SIGKILL, whose trap could not run. The caller defines note().
make_vm_workspace() {
  local d p
  for d in "${TMPDIR:-/tmp}/$1".*; do
    p=""
    if [ -f "$d/pid" ]; then read -r p < "$d/pid" 2>/dev/null || true; fi
    if [ -n "$p" ] && [ ! -d "/proc/$p" ]; then rm -rf "$d" 2>/dev/null || true; fi
  done
  tmp=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX")
  echo $$ > "$tmp/pid"
  qemu_pid=""
  tail_pid=""
  timer_pid=""
  trap remove_vm_workspace EXIT
  trap 'note "interrupted"; exit 130' INT
  trap 'note "terminated"; exit 143' TERM
  trap 'note "hangup"; exit 129' HUP
}

# shellcheck disable=SC2317  # runs from the trap
remove_vm_workspace() {
  local rc=$? p
  trap - EXIT INT TERM HUP
  if [ -n "$qemu_pid" ]; then
    kill -KILL "$qemu_pid" 2>/dev/null || true
    wait "$qemu_pid" 2>/dev/null || true
  fi
  for p in "$tail_pid" "$timer_pid"; do
    [ -n "$p" ] || continue
    kill "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  rm -rf "$tmp"
  exit "$rc"
}

# run_qemu TIMEOUT CONSOLE QUIET LOG COMMAND...: runs qemu's COMMAND (its output to LOG) until it ends or TIMEOUT s
# pass, whichever comes first (then it is killed), showing CONSOLE as it grows unless QUIET is 1. Sets qemu_rc,
# timed_out, start_ns and end_ns; qemu_pid, tail_pid and timer_pid are set while it runs, for the caller's cleanup.
run_qemu() {
  local timeout=$1 console=$2 quiet=$3 log=$4 ended=""
  shift 4
  local pdeath=()  # qemu dies with this script, even when it is killed
  if command -v setpriv >/dev/null 2>&1 && setpriv --pdeathsig KILL true 2>/dev/null; then
    pdeath=(setpriv --pdeathsig KILL)
  fi
  start_ns=$(date +%s%N)
  "${pdeath[@]}" "$@" </dev/null >"$log" 2>&1 &
  qemu_pid=$!
  if [ "$quiet" = 0 ]; then
    tail -n +1 -s 0.1 --pid="$qemu_pid" -f "$console" &
    tail_pid=$!
  fi
  sleep "$timeout" &  # the timer: it ends at the timeout
  timer_pid=$!
  timed_out=0
  qemu_rc=0
  wait -n -p ended "$qemu_pid" "$timer_pid" || qemu_rc=$?
  if [ "$ended" = "$qemu_pid" ]; then
    kill "$timer_pid" 2>/dev/null || true
    wait "$timer_pid" 2>/dev/null || true
  else
    timed_out=1
    qemu_rc=0
    kill -KILL "$qemu_pid" 2>/dev/null || true
    wait "$qemu_pid" 2>/dev/null || qemu_rc=$?
  fi
  timer_pid=""
  qemu_pid=""
  end_ns=$(date +%s%N)
  if [ -n "$tail_pid" ]; then
    wait "$tail_pid" 2>/dev/null || true
    tail_pid=""
  fi
}
