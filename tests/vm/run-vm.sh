#!/usr/bin/env bash
# Boots Debian's own kernel in QEMU with the kernel CAN stack (can, can-raw, can-dev, vcan) and
# vcan0 up, runs the SocketCAN test cases (the gtest binary mwd_vm_tests) inside it, and writes
# one line per case to OUT_DIR/results.txt: "PASS Suite.Case", "FAIL Suite.Case" or
# "SKIP Suite.Case" (a skip is not a pass).
#
# Usage: tests/vm/run-vm.sh [--harness-status] BUILD_DIR OUT_DIR [gtest arguments...]
#
#   --harness-status   exit 0 when the guest ran the cases, whether or not they passed (ctest's
#                      vm.boot: each case is then judged by its own test from results.txt)
#
# What it needs on the host: qemu-system-x86_64, apt-get and dpkg-deb (to fetch the kernel),
# busybox (static), can-utils, iproute2 (its ip, with its libraries, when busybox's ip cannot
# create a vcan link), cpio, gzip, objcopy and strip (binutils), ldd.
#
# Inputs:
#   BUILD_DIR/tests/mwd_vm_tests      the cases (override: MWD_VM_TESTS_BIN)
#   BUILD_DIR/bin/*                   the project's executables, all that exist (MWD_VM_BIN_DIR)
#   deploy/{fastdds,can,scenarios,config}/  data files, under /mwd/deploy in the guest
# Outputs in OUT_DIR:
#   console.log     everything the guest printed on its console (the kernel, /init, the cases)
#   cases-output.log  the cases binary's output alone, from the guest's second serial port (so
#                   that no kernel message can break a line gtest printed); results come from it
#   results.txt     one line per case, written only when the guest reached its end marker
#   cases/<Suite.Case>.log  each case's own section of the console
#   summary.txt     the gtest summary line and the guest's exit status
#   run.log         what this script did, with timings
#
# Exit status: 0 when the guest ran every case and they all passed; 1 when a case failed;
# 2 when the harness itself failed (no QEMU, no kernel, no boot, timeout, missing end marker):
# the reason is the last line on stderr and in run.log.
#
# Environment:
#   MWD_VM_TIMEOUT=600          seconds before QEMU is killed and the run fails
#   MWD_VM_CACHE=BUILD_DIR/vm-cache   where the kernel package is kept between runs
#   MWD_VM_KERNEL_DEB=FILE      use this linux-image-*.deb instead of downloading one
#   MWD_VM_MEMORY_MB=2048       guest memory
#   MWD_VM_ACCEL=auto|kvm|tcg   auto uses KVM only when /dev/kvm can be opened
#   MWD_VM_QEMU=qemu-system-x86_64   the QEMU binary
#   MWD_VM_EXTRA_FILES="SRC:DEST ..."  more host files to put into the guest (DEST absolute)
set -euo pipefail

SCRIPT_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SOURCE_DIR="$(cd "$SCRIPT_DIR/../.." && pwd)"

# Markers the guest prints; the host looks for them in the console.
readonly kStartMarker="MWD-VM: cases start"
readonly kEndMarker="MWD-VM: cases done, exit status"
readonly kSetupFailedMarker="MWD-VM: setup failed:"
readonly kGuestRoot=/mwd
# The kernel modules the cases need; their dependencies are added from each module's modinfo.
readonly kModules=(can can-raw can-dev vcan)
# Only these parts of the package's module tree are unpacked (it is 400 MB whole); a module
# that needs one outside them is reported as not found: add its directory here.
readonly kModuleDirs=(kernel/net/can kernel/drivers/net/can)
readonly kCanUtils=(cangen candump canplayer cansend)

HARNESS_STATUS=0
if [[ "${1:-}" == --harness-status ]]; then
  HARNESS_STATUS=1
  shift
fi
if [[ $# -lt 2 ]]; then
  echo "usage: $0 [--harness-status] BUILD_DIR OUT_DIR [gtest arguments...]" >&2
  exit 2
fi
if [[ ! -d "$1" ]]; then
  echo "run-vm: HARNESS FAILED: the build directory $1 does not exist" >&2
  exit 2
fi
BUILD_DIR="$(cd "$1" && pwd)"
mkdir -p "$2"
OUT_DIR="$(cd "$2" && pwd)"
shift 2
GTEST_ARGS=("$@")

TIMEOUT="${MWD_VM_TIMEOUT:-600}"
CACHE_DIR="${MWD_VM_CACHE:-$BUILD_DIR/vm-cache}"
TESTS_BIN="${MWD_VM_TESTS_BIN:-$BUILD_DIR/tests/mwd_vm_tests}"
BIN_DIR="${MWD_VM_BIN_DIR:-$BUILD_DIR/bin}"
MEMORY_MB="${MWD_VM_MEMORY_MB:-2048}"
ACCEL="${MWD_VM_ACCEL:-auto}"
QEMU="${MWD_VM_QEMU:-qemu-system-x86_64}"

# Everything from an earlier run goes first, so that a stale results.txt can never be read as
# this run's.
rm -rf "$OUT_DIR/cases" "$OUT_DIR/initramfs-root"
rm -f "$OUT_DIR/console.log" "$OUT_DIR/cases-output.log" "$OUT_DIR/results.txt" "$OUT_DIR/summary.txt" "$OUT_DIR/run.log" \
  "$OUT_DIR/initramfs.cpio.gz" "$OUT_DIR/qemu-stderr.log"
mkdir -p "$OUT_DIR/cases"

start_all=$SECONDS
log() { printf 'run-vm: [%3d s] %s\n' "$((SECONDS - start_all))" "$*" | tee -a "$OUT_DIR/run.log"; }
fail() {
  printf 'run-vm: [%3d s] HARNESS FAILED: %s\n' "$((SECONDS - start_all))" "$*" |
    tee -a "$OUT_DIR/run.log" >&2
  exit 2
}
need() { command -v "$1" > /dev/null 2>&1 || fail "'$1' not found on this host ($2)"; }

need "$QEMU" "package qemu-system-x86"
need cpio "package cpio"
need gzip "package gzip"
need objcopy "package binutils"
need strip "package binutils"
need ldd "package libc-bin"
need dpkg-deb "package dpkg"
[[ -x "$TESTS_BIN" ]] || fail "the cases binary $TESTS_BIN does not exist: build the target mwd_vm_tests"

# 1. The kernel: Debian's linux-image-6.1.0-*-amd64, downloaded once into the cache.
find_kernel_package_name() {
  local name
  name="$(apt-cache depends linux-image-amd64 2> /dev/null |
    sed -n 's/^ *Depends: \(linux-image-6\.1\.0-[0-9]*-amd64\)$/\1/p' | head -n 1)"
  if [[ -z "$name" ]]; then
    name="$(apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64$' 2> /dev/null |
      awk '{print $1}' | sort -V | tail -n 1)"
  fi
  printf '%s' "$name"
}

get_kernel_deb() {
  if [[ -n "${MWD_VM_KERNEL_DEB:-}" ]]; then
    [[ -f "$MWD_VM_KERNEL_DEB" ]] || fail "MWD_VM_KERNEL_DEB=$MWD_VM_KERNEL_DEB does not exist"
    KERNEL_DEB="$MWD_VM_KERNEL_DEB"
    return
  fi
  mkdir -p "$CACHE_DIR"
  local cached
  cached="$(ls -1 "$CACHE_DIR"/linux-image-6.1.0-*-amd64_*.deb 2> /dev/null | sort -V | tail -n 1 || true)"
  if [[ -n "$cached" ]]; then
    KERNEL_DEB="$cached"
    log "kernel package: $(basename "$cached") (cached)"
    return
  fi
  need apt-get "package apt"
  local name
  name="$(find_kernel_package_name)"
  local updated=0
  if [[ -z "$name" && $(id -u) -eq 0 ]]; then
    log "no linux-image-6.1.0-*-amd64 in the apt lists: running apt-get update once"
    apt-get update > "$OUT_DIR/apt-update.log" 2>&1 || true
    updated=1
    name="$(find_kernel_package_name)"
  fi
  [[ -n "$name" ]] || fail "no linux-image-6.1.0-*-amd64 package in the apt lists (are Debian 12 sources configured? run apt-get update), or set MWD_VM_KERNEL_DEB"
  log "kernel package: downloading $name into $CACHE_DIR"
  if ! (cd "$CACHE_DIR" && apt-get download "$name" > "$OUT_DIR/apt-download.log" 2>&1); then
    if [[ $(id -u) -eq 0 && $updated -eq 0 ]]; then
      log "apt-get download $name failed (stale lists?): running apt-get update once and retrying"
      apt-get update > "$OUT_DIR/apt-update.log" 2>&1 || true
      name="$(find_kernel_package_name)"
      (cd "$CACHE_DIR" && apt-get download "$name" > "$OUT_DIR/apt-download.log" 2>&1) ||
        fail "apt-get download $name failed after apt-get update: $(tail -n 1 "$OUT_DIR/apt-download.log")"
    else
      fail "apt-get download $name failed (apt lists missing or stale? run apt-get update as root; no network?): $(tail -n 1 "$OUT_DIR/apt-download.log")"
    fi
  fi
  KERNEL_DEB="$(ls -1 "$CACHE_DIR"/"$name"_*.deb 2> /dev/null | tail -n 1 || true)"
  [[ -n "$KERNEL_DEB" ]] || fail "apt-get download $name left no .deb in $CACHE_DIR"
}

get_kernel_deb
KERNEL_DIR="$CACHE_DIR/$(basename "$KERNEL_DEB" .deb)"
if [[ ! -f "$KERNEL_DIR/.extracted" ]]; then
  rm -rf "$KERNEL_DIR"
  mkdir -p "$KERNEL_DIR"
  members=(--wildcards './boot/vmlinuz-*')
  for dir in "${kModuleDirs[@]}"; do members+=("./lib/modules/*/$dir/*"); done
  dpkg-deb --fsys-tarfile "$KERNEL_DEB" | tar -x -C "$KERNEL_DIR" "${members[@]}" ||
    fail "unpacking $KERNEL_DEB failed (an interrupted download? delete it to fetch it again)"
  touch "$KERNEL_DIR/.extracted"
fi
VMLINUZ="$(ls -1 "$KERNEL_DIR"/boot/vmlinuz-* 2> /dev/null | head -n 1 || true)"
[[ -n "$VMLINUZ" ]] || fail "no boot/vmlinuz-* in $KERNEL_DEB"
KERNEL_RELEASE="${VMLINUZ##*/vmlinuz-}"
MODULE_TREE="$KERNEL_DIR/lib/modules/$KERNEL_RELEASE"
log "kernel: $KERNEL_RELEASE"

# The package ships no modules.dep (depmod runs at install), so dependencies come from each
# module's .modinfo section. Debian 6.1 ships plain .ko; .ko.xz/.ko.zst are unpacked here.
find "$MODULE_TREE/kernel" -name '*.ko*' > "$OUT_DIR/modules.list"
module_file() {
  local name="$1" candidate file=""
  # A module's name and its file name may differ in - and _ (can_raw is can-raw.ko).
  for candidate in "$name" "${name//-/_}" "${name//_/-}"; do
    file="$(grep -E "/${candidate}\.ko(\.xz|\.zst)?\$" "$OUT_DIR/modules.list" | head -n 1 || true)"
    [[ -n "$file" ]] && break
  done
  printf '%s' "$file"
}
module_depends() {
  local file="$1" plain="$1"
  case "$file" in
    *.xz) plain="$OUT_DIR/modinfo.ko" && xz -dc "$file" > "$plain" ;;
    *.zst) plain="$OUT_DIR/modinfo.ko" && zstd -qdc "$file" > "$plain" ;;
  esac
  objcopy -O binary --only-section=.modinfo "$plain" /dev/stdout | tr '\0' '\n' |
    sed -n 's/^depends=//p' | tr ',' ' '
}
MODULE_ORDER=()
add_module() {
  local name="$1" file dep m
  for m in "${MODULE_ORDER[@]+"${MODULE_ORDER[@]}"}"; do
    [[ "${m##*/}" == "$name".ko* || "${m##*/}" == "${name//-/_}".ko* ||
      "${m##*/}" == "${name//_/-}".ko* ]] && return 0
  done
  file="$(module_file "$name")"
  [[ -n "$file" ]] || fail "kernel module $name not found under $MODULE_TREE (${kModuleDirs[*]}): add its directory to kModuleDirs"
  for dep in $(module_depends "$file"); do add_module "$dep"; done
  MODULE_ORDER+=("$file")
}
for m in "${kModules[@]}"; do add_module "$m"; done
rm -f "$OUT_DIR/modinfo.ko" "$OUT_DIR/modules.list"

# 2. The initramfs.
ROOT="$OUT_DIR/initramfs-root"
mkdir -p "$ROOT"/{bin,sbin,usr/bin,usr/sbin,lib/modules,etc,proc,sys,dev,tmp,run,root}
mkdir -p "$ROOT$kGuestRoot"/{bin,deploy}

BUSYBOX="$(command -v busybox.static || true)"
[[ -n "$BUSYBOX" ]] || BUSYBOX=/bin/busybox
[[ -x "$BUSYBOX" ]] || fail "busybox not found (package busybox-static)"
if ldd "$BUSYBOX" > /dev/null 2>&1; then
  fail "$BUSYBOX is dynamically linked: install busybox-static"
fi
cp "$BUSYBOX" "$ROOT/bin/busybox"
# The guest's /init makes the applet links (busybox --install -s, which leaves files already
# there, such as iproute2's ip, alone); the shell that runs /init is the one link needed first.
ln -s busybox "$ROOT/bin/sh"

module_index=0
INSMOD_LINES=""
for file in "${MODULE_ORDER[@]}"; do
  module_index=$((module_index + 1))
  base="$(basename "$file")"
  base="${base%.xz}"
  base="${base%.zst}"
  dest="$ROOT/lib/modules/$(printf '%02d' "$module_index")-$base"
  case "$file" in
    *.xz) xz -dc "$file" > "$dest" ;;
    *.zst) zstd -qdc "$file" > "$dest" ;;
    *) cp "$file" "$dest" ;;
  esac
  INSMOD_LINES+="insmod /lib/modules/$(basename "$dest") || setup_failed 'insmod $base'"$'\n'
done
log "modules in load order: $(for f in "${MODULE_ORDER[@]}"; do printf '%s ' "$(basename "$f")"; done)"

# Binaries with their shared libraries at the paths ldd names (the loader included).
declare -A COPIED=()
LIB_DIRS=()
copy_file_stripped() {
  local src="$1" dest="$2"
  mkdir -p "$(dirname "$dest")"
  # --strip-debug into the initramfs; the build directory's files are never touched.
  strip --strip-debug -o "$dest" "$src" 2> /dev/null || cp -L "$src" "$dest"
  chmod --reference="$src" "$dest" 2> /dev/null || true
}
copy_libraries_of() {
  local bin="$1" lib dir d known
  while read -r lib; do
    [[ -n "$lib" && -z "${COPIED[$lib]:-}" ]] || continue
    COPIED[$lib]=1
    copy_file_stripped "$(readlink -f "$lib")" "$ROOT$lib"
    dir="$(dirname "$lib")"
    known=0
    for d in "${LIB_DIRS[@]+"${LIB_DIRS[@]}"}"; do [[ "$d" == "$dir" ]] && known=1; done
    [[ $known -eq 1 ]] || LIB_DIRS+=("$dir")
  done < <(ldd "$bin" 2> /dev/null | sed -n 's/.*=> \(\/[^ ]*\) .*/\1/p; s/^[[:space:]]*\(\/[^ ]*\) (.*/\1/p')
  if ldd "$bin" 2> /dev/null | grep -q 'not found'; then
    fail "$bin needs a library this host does not have: $(ldd "$bin" | grep 'not found' | head -n 1)"
  fi
}
add_binary() {
  local src="$1" dest="$2"
  copy_file_stripped "$src" "$ROOT$dest"
  copy_libraries_of "$src"
}

# busybox ip creates vcan links only if it knows "type"; iproute2's ip certainly does.
if command -v ip > /dev/null 2>&1 && ldd "$(command -v ip)" > /dev/null 2>&1; then
  add_binary "$(readlink -f "$(command -v ip)")" /sbin/ip
  log "ip: iproute2's $(command -v ip)"
else
  log "ip: busybox (iproute2 not found on this host)"
fi
for tool in "${kCanUtils[@]}"; do
  path="$(command -v "$tool" || true)"
  [[ -n "$path" ]] || fail "'$tool' not found on this host (package can-utils)"
  add_binary "$path" "/usr/bin/$tool"
done
add_binary "$TESTS_BIN" "$kGuestRoot/bin/mwd_vm_tests"
project_bins=()
if [[ -d "$BIN_DIR" ]]; then
  for bin in "$BIN_DIR"/*; do
    [[ -f "$bin" && -x "$bin" ]] || continue
    add_binary "$bin" "$kGuestRoot/bin/$(basename "$bin")"
    project_bins+=("$(basename "$bin")")
  done
fi
log "project binaries: ${project_bins[*]:-(none in $BIN_DIR)}"
for pattern in fastdds/*.xml can/*.dbc scenarios/*.yaml config/*.yaml; do
  for file in "$SOURCE_DIR"/deploy/$pattern; do
    [[ -f "$file" ]] || continue
    mkdir -p "$ROOT$kGuestRoot/deploy/$(dirname "$pattern")"
    cp "$file" "$ROOT$kGuestRoot/deploy/$(dirname "$pattern")/"
  done
done
for pair in ${MWD_VM_EXTRA_FILES:-}; do
  [[ "$pair" == *:/* && -e "${pair%%:*}" ]] || fail "MWD_VM_EXTRA_FILES entry '$pair' is not SRC:/DEST with an existing SRC"
  mkdir -p "$ROOT$(dirname "${pair#*:}")"
  cp -L "${pair%%:*}" "$ROOT${pair#*:}"
done

# The gtest arguments, quoted for the guest's shell.
gtest_args_line=""
for arg in "${GTEST_ARGS[@]+"${GTEST_ARGS[@]}"}"; do gtest_args_line+=" $(printf '%q' "$arg")"; done
LD_PATH="$(IFS=:; echo "${LIB_DIRS[*]}")"

cat > "$ROOT/init" << EOF
#!/bin/sh
# Guest /init: mounts, loads the CAN modules, creates vcan0, runs the cases, powers off.
export PATH=/sbin:/bin:/usr/sbin:/usr/bin:$kGuestRoot/bin
export LD_LIBRARY_PATH=$LD_PATH
export HOME=/root TMPDIR=/tmp
export MWD_VM_ROOT=$kGuestRoot
setup_failed() {
  echo "$kSetupFailedMarker \$1"
  echo "$kEndMarker 125"
  poweroff -f
}
/bin/busybox mount -t proc proc /proc
/bin/busybox --install -s
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mkdir -p /dev/pts /dev/shm
mount -t devpts -o ptmxmode=666,mode=620 devpts /dev/pts
mount -t tmpfs tmpfs /dev/shm
mount -t tmpfs tmpfs /tmp
mount -t tmpfs tmpfs /run
[ -e /dev/ptmx ] || ln -s pts/ptmx /dev/ptmx
echo  # the firmware's last line has no newline
echo "MWD-VM: kernel \$(uname -r), uptime \$(cut -d' ' -f1 /proc/uptime) s"
$INSMOD_LINES
ip link set lo up || setup_failed 'ip link set lo up'
ip link add dev vcan0 type vcan || setup_failed 'ip link add dev vcan0 type vcan'
ip link set vcan0 up || setup_failed 'ip link set vcan0 up'
echo "MWD-VM: vcan0 up, uptime \$(cut -d' ' -f1 /proc/uptime) s"
cd /tmp
echo "$kStartMarker"
# On the console (live, to see where a hung run stopped) and on ttyS1 (the clean copy).
[ -c /dev/ttyS1 ] || setup_failed 'no /dev/ttyS1 for the cases output'
{ $kGuestRoot/bin/mwd_vm_tests --gtest_color=no$gtest_args_line; echo \$? > /tmp/mwd-vm-status; } 2>&1 |
  tee /dev/ttyS1
status=\$(cat /tmp/mwd-vm-status)
echo "MWD-VM: uptime \$(cut -d' ' -f1 /proc/uptime) s"
echo "$kEndMarker \$status"
poweroff -f
EOF
chmod 755 "$ROOT/init"

(cd "$ROOT" && find . -print0 | cpio --null -o -H newc --quiet | gzip -1 > "$OUT_DIR/initramfs.cpio.gz") ||
  fail "building the initramfs failed"
log "initramfs: $(du -h "$OUT_DIR/initramfs.cpio.gz" | cut -f1)"

# 3. Boot.
accel_args=(-accel tcg)
accel_name="tcg (no KVM)"
if [[ "$ACCEL" == kvm || ("$ACCEL" == auto && -r /dev/kvm && -w /dev/kvm) ]]; then
  if [[ -c /dev/kvm ]] && { exec 3<> /dev/kvm; } 2> /dev/null; then
    exec 3>&-
    accel_args=(-accel kvm -cpu host)
    accel_name="kvm"
  elif [[ "$ACCEL" == kvm ]]; then
    fail "MWD_VM_ACCEL=kvm but /dev/kvm cannot be opened"
  fi
fi
log "boot: $QEMU, $accel_name, ${MEMORY_MB} MiB, 2 vCPUs, timeout ${TIMEOUT} s"
boot_start=$SECONDS
set +e
timeout --kill-after=10 "$TIMEOUT" "$QEMU" "${accel_args[@]}" -display none -monitor none -no-reboot \
  -m "$MEMORY_MB" -smp 2 -kernel "$VMLINUZ" -initrd "$OUT_DIR/initramfs.cpio.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 rdinit=/init" \
  -serial stdio -serial "file:$OUT_DIR/cases-output.log" -nic none < /dev/null > "$OUT_DIR/console.log" \
  2> "$OUT_DIR/qemu-stderr.log"
qemu_status=$?
set -e
# Without the serial line's carriage returns and the firmware's terminal escapes.
for file in console.log cases-output.log; do
  touch "$OUT_DIR/$file"
  sed -e 's/\r$//' -e 's/\x1b\[[0-9;?]*[A-Za-z]//g' -e 's/\x1bc//g' "$OUT_DIR/$file" \
    > "$OUT_DIR/$file.tmp" && mv "$OUT_DIR/$file.tmp" "$OUT_DIR/$file"
done
log "qemu exited with status $qemu_status after $((SECONDS - boot_start)) s"

# 4. Results.
if [[ $qemu_status -eq 124 || $qemu_status -eq 137 ]]; then
  fail "QEMU was killed after the ${TIMEOUT} s timeout; the console so far is $OUT_DIR/console.log (last line: $(tail -n 1 "$OUT_DIR/console.log"))"
fi
if [[ $qemu_status -ne 0 ]]; then
  fail "$QEMU exited with status $qemu_status: $(head -c 600 "$OUT_DIR/qemu-stderr.log")"
fi
if ! grep -q "MWD-VM: kernel" "$OUT_DIR/console.log"; then
  fail "the guest's /init never ran (kernel did not boot?): see $OUT_DIR/console.log, last line: $(tail -n 1 "$OUT_DIR/console.log")"
fi
if grep -q "^$kSetupFailedMarker" "$OUT_DIR/console.log"; then
  fail "guest setup failed: $(grep "^$kSetupFailedMarker" "$OUT_DIR/console.log" | head -n 1)"
fi
end_line="$(grep "^$kEndMarker" "$OUT_DIR/console.log" | tail -n 1 || true)"
if [[ -z "$end_line" ]]; then
  fail "the end marker is missing: the cases binary crashed or the guest died; last line: $(tail -n 1 "$OUT_DIR/console.log")"
fi
guest_status="${end_line##* }"

# One line per case from gtest's "[       OK ]" / "[  FAILED  ]" / "[  SKIPPED ]" lines (those
# with a duration; the summary lists repeat the names without one), and each case's section.
# A parameterised case's name ends in a comma before ", where GetParam() = ...": strip it.
awk -v cases="$OUT_DIR/cases" '
  { case_name = $4; sub(/,$/, "", case_name) }
  /^\[ RUN      \] / { name = case_name; file = cases "/" name ".log"; printf "" > file }
  name != "" { print >> file }
  /^\[       OK \] .* \([0-9]+ ms\)/ { print "PASS " case_name; close(file); name = "" }
  /^\[  FAILED  \] .* \([0-9]+ ms\)/ { print "FAIL " case_name; close(file); name = "" }
  /^\[  SKIPPED \] .* \([0-9]+ ms\)/ { print "SKIP " case_name; close(file); name = "" }
  END { if (name != "") print "FAIL " name " (no verdict: the cases binary stopped in it)" }
' "$OUT_DIR/cases-output.log" > "$OUT_DIR/results.txt"
summary="$(grep -E '^\[==========\] [0-9]+ tests? from [0-9]+ test suites? ran' "$OUT_DIR/cases-output.log" | tail -n 1 || true)"
{
  echo "${summary:-no gtest summary line}"
  echo "guest exit status $guest_status"
} > "$OUT_DIR/summary.txt"
log "cases: $(grep -c '^PASS' "$OUT_DIR/results.txt" || true) passed, $(grep -vc '^PASS' "$OUT_DIR/results.txt" || true) not passed; ${summary:-no gtest summary}; guest exit status $guest_status"
log "guest uptime at the end: $(grep '^MWD-VM: uptime' "$OUT_DIR/console.log" | tail -n 1 | sed 's/^MWD-VM: uptime //')"
# A cases binary that crashed is the cases' failure, not the harness's: the case it died in is
# a FAIL, and the cases after it are missing from results.txt (vm.all_cases_reported fails).
[[ -n "$summary" ]] || log "the cases binary stopped before its summary (exit status $guest_status): the cases after the last one in results.txt did not run"
if [[ "$guest_status" != 0 ]] || grep -qv '^PASS' "$OUT_DIR/results.txt"; then
  log "FAILED cases:"
  grep -v '^PASS' "$OUT_DIR/results.txt" | tee -a "$OUT_DIR/run.log" >&2 || true
  [[ $HARNESS_STATUS -eq 1 ]] && exit 0
  exit 1
fi
log "all cases passed"
exit 0
