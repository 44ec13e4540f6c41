#!/usr/bin/env bash
# The installed rig works: installs the Debian package into a fresh Debian 12 minbase chroot with
# apt (which resolves every dependency), then runs the rig there from the installed paths and the
# /etc/mwd configs on the simulated tool, each service as its systemd unit would start it (its
# ExecStart, User, Group, SupplementaryGroups, StateDirectory and WorkingDirectory; no systemd in
# the chroot), the serial line on a pseudo-terminal read by mwd-monitor. Passes when frames reach
# the monitor and the log store in /var/lib/mwd holds attitudes; reports the package size, the
# install time and the time from the first service's start to the first frame. With --secure,
# the PKI is made in the chroot with the installed mwd-pki (openssl comes as a Recommends) and
# /etc/default/mwd switches every unit to DDS Security, as docs/SECURITY.md tells an operator.
#
# Usage: deploy/package/chroot-check.sh [options]     (--help)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SUITE=bookworm
# shellcheck source=.ci/chroot-lib.sh
source "$ROOT/.ci/chroot-lib.sh"

log() { printf '\n=== chroot-check: %s\n' "$*"; }
warn() { printf 'chroot-check: warning: %s\n' "$*" >&2; }
die() { printf 'chroot-check: ERROR: %s\n' "$*" >&2; exit 1; }

usage() {
  cat <<'USAGE'
Usage: deploy/package/chroot-check.sh [options]

  --deb FILE        the package to install (default: build it with cpack from --build-dir)
  --build-dir DIR   a configured and built build directory (default: build)
  --seconds N       how long the installed rig runs (default: 10)
  --dir DIR         where the chroot is made (default: a new mktemp directory; removed after
                    the run unless --keep)
  --secure          run the installed rig secured: mwd-pki init /etc/mwd/security (keys owned
                    by mwd), MWD_BUS_ARGS set in /etc/default/mwd
  --keep            keep the chroot
  --mirror URL      Debian mirror (default: the host's first bookworm source)
  -h, --help        this text

Needs root, debootstrap (installed with apt-get if missing), mount and chroot, and the network
to the Debian archive.
USAGE
}

deb=""
build_dir="$ROOT/build"
seconds=10
chroot_dir=""
keep=0
secure=0
mirror=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --deb) [[ $# -ge 2 ]] || die "--deb needs a file"; deb="$2"; shift 2 ;;
    --build-dir) [[ $# -ge 2 ]] || die "--build-dir needs a directory"; build_dir="$2"; shift 2 ;;
    --seconds) [[ $# -ge 2 ]] || die "--seconds needs a value"; seconds="$2"; shift 2 ;;
    --dir) [[ $# -ge 2 ]] || die "--dir needs a directory"; chroot_dir="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --secure) secure=1; shift ;;
    --mirror) [[ $# -ge 2 ]] || die "--mirror needs a URL"; mirror="$2"; shift 2 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ && $seconds -gt 0 ]] || die "--seconds needs a whole number above 0, not '$seconds'"
[[ "$(id -u)" -eq 0 ]] || die "must run as root (debootstrap, mount, chroot)"

# 1. The package.
if [[ -z "$deb" ]]; then
  [[ -f "$build_dir/CPackConfig.cmake" ]] || die "$build_dir is not a configured build directory (see --help)"
  log "cpack -G DEB in $build_dir"
  cpack --config "$build_dir/CPackConfig.cmake" -B "$build_dir/package" >"$build_dir/package/cpack.log" 2>&1 ||
    { cat "$build_dir/package/cpack.log" >&2; die "cpack failed"; }
  deb="$(ls -t "$build_dir"/package/mwd_*_amd64.deb | head -n1)"
fi
[[ -f "$deb" ]] || die "no package '$deb'"
deb="$(cd "$(dirname "$deb")" && pwd)/$(basename "$deb")"
deb_bytes="$(stat -c %s "$deb")"
installed_kib="$(dpkg-deb -f "$deb" Installed-Size)"
log "package $(basename "$deb"): $deb_bytes bytes, Installed-Size $installed_kib KiB"

# 2. A fresh chroot.
if [[ -z "$chroot_dir" ]]; then
  chroot_dir="$(mktemp -d -t mwd-pkg-chroot.XXXXXX)"
fi
mkdir -p "$chroot_dir"
chroot_dir="$(cd "$chroot_dir" && pwd -P)"
[[ "$chroot_dir" != "/" && -z "$(ls -A "$chroot_dir")" ]] || die "$chroot_dir must be a new or empty directory"
[[ -z "$(chroot_stale_mounts)" ]] || die "something is mounted under $chroot_dir"
chmod 755 "$chroot_dir" # the chroot's /: mktemp makes it 0700, which would lock the mwd user out

cleanup() {
  local status=$?
  local proc
  for proc in /proc/[0-9]*; do # whatever still runs in the chroot
    [[ "$(readlink "$proc/root" 2>/dev/null)" == "$chroot_dir" ]] && kill -KILL "${proc#/proc/}" 2>/dev/null
  done
  chroot_unmount_all
  if [[ $keep -eq 0 && -n "$chroot_dir" && -z "$(chroot_stale_mounts)" ]]; then
    rm -rf --one-file-system "$chroot_dir"
  elif [[ $keep -eq 1 ]]; then
    log "kept the chroot in $chroot_dir"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

if ! command -v debootstrap >/dev/null 2>&1; then
  log "installing debootstrap on the host"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap debian-archive-keyring
fi
[[ -n "$mirror" ]] || mirror="$(host_mirror || true)"
log "debootstrap --variant=minbase $SUITE $chroot_dir ${mirror:-(default mirror)}"
t0=$SECONDS
debootstrap --variant=minbase "$SUITE" "$chroot_dir" ${mirror:+"$mirror"} >"$chroot_dir.debootstrap.log" 2>&1 ||
  { tail -n 30 "$chroot_dir.debootstrap.log" >&2; die "debootstrap failed"; }
rm -f "$chroot_dir.debootstrap.log"
debootstrap_s=$((SECONDS - t0))
host_apt_sources "$chroot_dir"
printf '#!/bin/sh\nexit 101\n' >"$chroot_dir/usr/sbin/policy-rc.d" # no service starts on install
chmod 755 "$chroot_dir/usr/sbin/policy-rc.d"
cp -L /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
# apt over HTTPS (a mirror, a proxy) trusts what the host trusts.
if [[ -f /etc/ssl/certs/ca-certificates.crt ]]; then
  mkdir -p "$chroot_dir/etc/ssl/certs"
  cp /etc/ssl/certs/ca-certificates.crt "$chroot_dir/etc/ssl/certs/"
fi
chroot_mount_api
cp "$deb" "$chroot_dir/root/"

in_chroot() { chroot "$chroot_dir" /usr/bin/env -i HOME=/root LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive \
  PATH=/usr/sbin:/usr/bin:/sbin:/bin "$@"; }

# 3. apt-get install ./mwd_*.deb, and nothing else by hand.
log "in the chroot: apt-get update"
in_chroot apt-get -q update >/dev/null || die "apt-get update failed in the chroot"
log "in the chroot: apt-get install -y ./$(basename "$deb")"
t_install0="$(date +%s.%N)"
in_chroot /bin/sh -c "cd /root && apt-get install -y ./$(basename "$deb")" ||
  die "apt-get install ./$(basename "$deb") failed"
t_install1="$(date +%s.%N)"
install_s="$(awk -v a="$t_install0" -v b="$t_install1" 'BEGIN { printf "%.1f", b - a }')"
packages_installed="$(in_chroot dpkg-query -W -f='${db:Status-Abbrev}\n' | grep -c '^ii' || true)"
in_chroot getent passwd mwd >/dev/null || die "the package's postinst made no mwd user"
[[ "$(in_chroot stat -c '%a %U:%G' /etc/mwd/security)" == "750 root:mwd" ]] ||
  die "the package's postinst made no /etc/mwd/security (0750 root:mwd)"
if [[ $secure -eq 1 ]]; then
  log "in the chroot: MWD_PKI_OWNER=mwd:mwd mwd-pki init /etc/mwd/security"
  in_chroot /bin/sh -c 'MWD_PKI_OWNER=mwd:mwd mwd-pki init /etc/mwd/security' ||
    die "the installed mwd-pki could not make the PKI"
  in_chroot sed -i 's|^MWD_BUS_ARGS=$|MWD_BUS_ARGS=--security-dir /etc/mwd/security|' /etc/default/mwd
  in_chroot grep -qx 'MWD_BUS_ARGS=--security-dir /etc/mwd/security' /etc/default/mwd ||
    die "could not set MWD_BUS_ARGS in /etc/default/mwd"
fi

# 4. The rig, from the installed paths, as the units start it.
cat >"$chroot_dir/root/run-installed-rig.sh" <<'RIG'
#!/bin/bash
# Runs inside the chroot: the services of mwd-rig.target as their units would, the monitor (the
# legacy host) on a pseudo-terminal, then checks frames and the log store. Arguments: seconds,
# and 1 when the rig must run secured.
set -euo pipefail
seconds="$1"
secure="$2"
units=/usr/lib/systemd/system
out=/root/rig
mkdir -p "$out" /run/mwd
fail() { echo "installed rig: FAILED: $*" >&2; exit 1; }
now() { date +%s.%N; }
key() { sed -n "s/^$2=//p" "$units/$1" | tail -n1; } # key UNIT KEY: the unit's value of KEY

# The serial line: the monitor's pty, group dialout as udev gives a real /dev/ttyUSB0.
tty_link=/run/mwd/ttyMWD0
sed -i "s|^\(  device:\) *[^ ]*|\1 $tty_link|" /etc/mwd/gateway.yaml
grep -q "^  device: $tty_link" /etc/mwd/gateway.yaml || fail "could not set serial.device in /etc/mwd/gateway.yaml"
/usr/bin/mwd-monitor --pty-link "$tty_link" --csv >"$out/monitor.csv" 2>"$out/monitor.log" &
monitor_pid=$!
for _ in $(seq 100); do [[ -e "$tty_link" ]] && break; sleep 0.05; done
[[ -e "$tty_link" ]] || fail "mwd-monitor opened no pty: $(cat "$out/monitor.log")"
chgrp dialout "$(readlink -f "$tty_link")"
chmod 660 "$(readlink -f "$tty_link")"

pids=()
t_start="$(now)"
for service in $(sed -n 's/^Wants=//p' "$units/mwd-rig.target"); do
  user="$(key "$service" User)"
  group="$(key "$service" Group)"
  groups="$group"
  supplementary="$(key "$service" SupplementaryGroups)"
  [[ -z "$supplementary" ]] || groups="$group,${supplementary// /,}"
  for dir in $(key "$service" StateDirectory); do
    install -d -o "$user" -g "$group" "/var/lib/$dir"
  done
  workdir="$(key "$service" WorkingDirectory)"
  exec_start="$(key "$service" ExecStart)"
  [[ -n "$exec_start" && -n "$user" ]] || fail "$service has no ExecStart or User"
  # EnvironmentFile (a leading '-': it may be missing) and the one variable our units expand.
  env_file="$(key "$service" EnvironmentFile)"
  MWD_BUS_ARGS=""
  if [[ -n "$env_file" && -f "${env_file#-}" ]]; then
    MWD_BUS_ARGS="$(sed -n 's/^MWD_BUS_ARGS=//p' "${env_file#-}" | tail -n1)"
  fi
  exec_start="${exec_start//'$MWD_BUS_ARGS'/$MWD_BUS_ARGS}"
  echo "installed rig: $service as $user:$groups in ${workdir:-/}: $exec_start"
  # shellcheck disable=SC2086 # ExecStart's words, as systemd splits them (no quotes in ours)
  (cd "${workdir:-/}" && exec setpriv --reuid "$user" --regid "$group" --groups "$groups" \
     --inh-caps=-all --no-new-privs -- $exec_start) 2>"$out/${service%.service}.log" &
  pids+=($!)
done

first_frame=""
end=$((SECONDS + seconds + 20))
while [[ $SECONDS -lt $end ]]; do
  if [[ -z "$first_frame" && $(wc -l <"$out/monitor.csv") -ge 2 ]]; then
    first_frame="$(now)"
    end=$((SECONDS + seconds))
  fi
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || fail "a service exited early: $(tail -n 3 "$out"/*.log)"; done
  sleep 0.05
done
for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -TERM "${pids[i]}" 2>/dev/null || true; done
for pid in "${pids[@]}"; do wait "$pid" || true; done
kill -TERM "$monitor_pid" 2>/dev/null || true
wait "$monitor_pid" || true

[[ -n "$first_frame" ]] || fail "no frame reached the monitor; service logs: $(tail -n 5 "$out"/*.log)"
if [[ "$secure" == 1 ]]; then
  for service in $(sed -n 's/^Wants=//p' "$units/mwd-rig.target"); do
    log="$out/${service%.service}.log"
    grep -q "DDS Security on: secured as '${service%.service}' from '/etc/mwd/security'" "$log" ||
      fail "$service did not run secured: $(head -n 3 "$log")"
  done
  echo "installed rig: every service secured from /etc/mwd/security"
fi
frames=$(($(wc -l <"$out/monitor.csv") - 1))
attitudes=$(($(/usr/bin/mwd-log --store /var/lib/mwd/mwd-log.sqlite --format csv | wc -l) - 1))
[[ $attitudes -gt 0 ]] || fail "the log store /var/lib/mwd/mwd-log.sqlite holds no attitude"
owner="$(stat -c %U /var/lib/mwd/mwd-log.sqlite)"
[[ "$owner" == mwd ]] || fail "the log store belongs to $owner, not mwd"
for pid in "${pids[@]}"; do ! kill -0 "$pid" 2>/dev/null || fail "a service is still running after SIGTERM"; done
echo "installed rig: frames=$frames attitudes=$attitudes first_frame_s=$(awk -F, -v a="$t_start" 'NR == 2 { printf "%.2f", $2 / 1e9 - a }' "$out/monitor.csv")"
echo "installed rig: last frames: $(tail -n 3 "$out/monitor.csv" | tr '\n' ' ')"
RIG
chmod 755 "$chroot_dir/root/run-installed-rig.sh"
log "in the chroot: the rig of mwd-rig.target from /usr/bin and /etc/mwd for $seconds s"
in_chroot /root/run-installed-rig.sh "$seconds" "$secure" | tee "$chroot_dir/root/rig.out" ||
  die "the installed rig failed (see above)"
summary="$(grep -o 'frames=.*' "$chroot_dir/root/rig.out" | head -n1)"
[[ -n "$summary" ]] || die "the installed rig reported nothing"

log "PASSED: $(basename "$deb") in a fresh $SUITE minbase chroot$([[ $secure -eq 1 ]] && echo ', secured')"
printf '  package size          %s bytes (%s KiB installed)\n' "$deb_bytes" "$installed_kib"
printf '  debootstrap           %s s\n' "$debootstrap_s"
printf '  apt-get install       %s s (%s packages installed in the chroot)\n' "$install_s" "$packages_installed"
printf '  installed rig         %s\n' "$summary"
