#!/usr/bin/env bash
# Starts the whole rig on one host: mwd-monitor (the legacy surface equipment, reading a
# pseudo-terminal it opens), mwd-gateway (writing the other end and the log store), mwd-solver,
# mwd-rig-depth (the simulated rig depth) and mwd-acquisition, each its own process. Shows the monitor's live values; stops everything
# on Ctrl-C, SIGTERM or after --seconds N, and checks that no process and no shared-memory file
# of the run is left behind.
#
# Usage: deploy/rig.sh [options]     (deploy/rig.sh --help)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'USAGE'
Usage: deploy/rig.sh [options]

Runs mwd-monitor, mwd-gateway, mwd-solver, mwd-rig-depth and mwd-acquisition as separate
processes, the serial line on a pseudo-terminal pair, the log store (attitudes and survey
stations with their depth) in an SQLite file.

  --seconds N        stop after N seconds (default: run until Ctrl-C)
  --config-dir DIR   use DIR/acquisition.yaml, DIR/solver.yaml, DIR/gateway.yaml,
                     DIR/rig-depth.yaml and DIR/monitor.yaml where present (default: the services' embedded defaults)
  --scenario FILE    the simulator scenario (default: the acquisition's embedded demo scenario)
  --work-dir DIR     where the log store, the pty link and the service logs go
                     (default: build/rig)
  --domain-id N      DDS domain id (default: 0, or the configs')
  --qos-file FILE    Fast DDS XML profiles (default: the built-in single-host profiles)
  --bin-dir DIR      where the executables are (default: build/bin)
  --secure           DDS Security (docs/SECURITY.md): every service authenticates with its own
                     identity, payloads encrypted; the PKI is WORK_DIR/security, made by
                     deploy/security/mwd-pki on first use
  --security-dir DIR --secure with an existing PKI (mwd-pki init DIR)
  --executables FILE the build's list of the rig's executables (default: rig-executables.txt
                     beside the bin directory; the build writes it from cmake/MwdRig.cmake)
  --check            check the executables and the list, start nothing
  --csv              the monitor prints CSV instead of live lines
  --hosts FILE       the rig over several hosts instead (deploy/rig-hosts.sh --help)
  --help             this text

Each service's log goes to WORK_DIR/<service>.log; the monitor's output to the terminal.
Every executable the launcher starts must be in the build's list (cmake/MwdRig.cmake,
MWD_RIG_EXECUTABLES) and built: `cmake --build build --target mwd-rig` builds exactly the list.
USAGE
}

die() { printf 'rig.sh: ERROR: %s\n' "$*" >&2; exit 2; }

# Over several hosts (a hosts file, deploy/rig-hosts.example): deploy/rig-hosts.sh does it.
for arg in "$@"; do
  [[ "$arg" == --hosts ]] && exec "$ROOT/deploy/rig-hosts.sh" "$@"
done
say() { printf '=== rig.sh: %s\n' "$*" >&2; }

seconds=""
config_dir=""
scenario=""
work_dir="$ROOT/build/rig"
domain_id=""
qos_file=""
bin_dir="$ROOT/build/bin"
executables_file=""
secure=0
security_dir=""
check_only=0
monitor_csv=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --seconds) [[ $# -ge 2 ]] || die "--seconds needs a value"; seconds="$2"; shift 2 ;;
    --seconds=*) seconds="${1#--seconds=}"; shift ;;
    --config-dir) [[ $# -ge 2 ]] || die "--config-dir needs a value"; config_dir="$2"; shift 2 ;;
    --scenario) [[ $# -ge 2 ]] || die "--scenario needs a value"; scenario="$2"; shift 2 ;;
    --work-dir) [[ $# -ge 2 ]] || die "--work-dir needs a value"; work_dir="$2"; shift 2 ;;
    --domain-id) [[ $# -ge 2 ]] || die "--domain-id needs a value"; domain_id="$2"; shift 2 ;;
    --qos-file) [[ $# -ge 2 ]] || die "--qos-file needs a value"; qos_file="$2"; shift 2 ;;
    --bin-dir) [[ $# -ge 2 ]] || die "--bin-dir needs a value"; bin_dir="$2"; shift 2 ;;
    --executables) [[ $# -ge 2 ]] || die "--executables needs a value"; executables_file="$2"; shift 2 ;;
    --secure) secure=1; shift ;;
    --security-dir) [[ $# -ge 2 ]] || die "--security-dir needs a value"; secure=1; security_dir="$2"; shift 2 ;;
    --check) check_only=1; shift ;;
    --csv) monitor_csv=1; shift ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ -z "$seconds" || "$seconds" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--seconds needs a number, not '$seconds'"
[[ -z "$domain_id" || "$domain_id" =~ ^[0-9]+$ ]] || die "--domain-id needs a number, not '$domain_id'"
[[ -z "$config_dir" || -d "$config_dir" ]] || die "--config-dir '$config_dir' is not a directory"
[[ -z "$scenario" || -f "$scenario" ]] || die "--scenario '$scenario' does not exist"
[[ -z "$qos_file" || -f "$qos_file" ]] || die "--qos-file '$qos_file' does not exist"
[[ -z "$security_dir" || -d "$security_dir" ]] || die "--security-dir '$security_dir' is not a directory (make one with deploy/security/mwd-pki init DIR)"
# The executables this script runs. Each must be in the build's list, so that the target mwd-rig
# (which the demo builds) builds it: a service added here but not there fails on every machine.
RUN_EXECUTABLES=(mwd-monitor mwd-gateway mwd-solver mwd-rig-depth mwd-acquisition mwd-log mwd-survey)
[[ -n "$executables_file" ]] || executables_file="$(dirname "$bin_dir")/rig-executables.txt"
[[ -f "$executables_file" ]] ||
  die "$executables_file is missing: configure the build first (cmake -S . -B build), or give --executables"
for exe in "${RUN_EXECUTABLES[@]}"; do
  grep -qxF "$exe" "$executables_file" ||
    die "$exe is not in the rig's executables ($executables_file): add it to MWD_RIG_EXECUTABLES in cmake/MwdRig.cmake"
  [[ -x "$bin_dir/$exe" ]] || die "$bin_dir/$exe is missing: build first (cmake --build build --target mwd-rig)"
done
if [[ $check_only -eq 1 ]]; then
  say "ok: ${RUN_EXECUTABLES[*]} are in $executables_file and built in $bin_dir"
  exit 0
fi

mkdir -p "$work_dir"
work_dir="$(cd "$work_dir" && pwd)"
tty_link="$work_dir/ttyMWD0"
log_store="$work_dir/mwd-log.sqlite"

# Arguments every DDS service shares.
common=()
[[ -n "$domain_id" ]] && common+=(--domain-id "$domain_id")
[[ -n "$qos_file" ]] && common+=(--qos-file "$qos_file")
if [[ $secure -eq 1 ]]; then
  if [[ -z "$security_dir" ]]; then
    security_dir="$work_dir/security"
    if [[ ! -e "$security_dir/governance.p7s" ]]; then
      say "making the rig's PKI in $security_dir (deploy/security/mwd-pki init)"
      "$ROOT/deploy/security/mwd-pki" init "$security_dir" >&2 || die "mwd-pki init failed"
    fi
  fi
  common+=(--security-dir "$security_dir")
  say "secured: identities, governance and permissions from $security_dir"
fi
config_of() {  # config_of SERVICE: the --config arguments for it, if the user gave one
  [[ -n "$config_dir" && -f "$config_dir/$1.yaml" ]] && printf '%s\n' --config "$config_dir/$1.yaml"
  return 0
}
mapfile -t monitor_config < <(config_of monitor)
mapfile -t gateway_config < <(config_of gateway)
mapfile -t solver_config < <(config_of solver)
mapfile -t acquisition_config < <(config_of acquisition)
mapfile -t depth_config < <(config_of rig-depth)

# Shared-memory files of Fast DDS present before the run, to tell what the run leaves behind.
shm_before="$(ls /dev/shm 2>/dev/null | sort || true)"

pids=()
names=()
start() {  # start NAME COMMAND...: in the background, its stderr to WORK_DIR/NAME.log
  local name="$1"
  shift
  "$@" 2>>"$work_dir/$name.log" &
  pids+=($!)
  names+=("$name")
}

# shellcheck source=lib/processes.sh
source "$ROOT/deploy/lib/processes.sh"  # stop_all, on exit and on a signal

: >"$work_dir/monitor.log"
rm -f "$tty_link"
monitor_args=(--pty-link "$tty_link" --stats)
[[ $monitor_csv -eq 1 ]] && monitor_args+=(--csv)
start monitor "$bin_dir/mwd-monitor" "${monitor_config[@]}" "${monitor_args[@]}"
for _ in $(seq 100); do [[ -e "$tty_link" ]] && break; sleep 0.05; done
[[ -e "$tty_link" ]] || die "mwd-monitor did not open its pseudo-terminal (see $work_dir/monitor.log)"

say "serial line: $tty_link; log store: $log_store; service logs: $work_dir/*.log"
start gateway "$bin_dir/mwd-gateway" "${gateway_config[@]}" "${common[@]}" \
  --device "$tty_link" --log-store "$log_store"
start solver "$bin_dir/mwd-solver" "${solver_config[@]}" "${common[@]}" \
  --journal "$work_dir/mwd-solver.journal"
# The rig's depth, simulated from the same scenario: drilling while the tool moves, still while
# it holds (so every survey station has a depth).
depth_args=()
[[ -n "$scenario" ]] && depth_args+=(--scenario "$scenario")
start depth "$bin_dir/mwd-rig-depth" "${depth_config[@]}" "${common[@]}" "${depth_args[@]}"
# The driller's display (docs/DASHBOARD.md), when it was built; MWD_DASHBOARD_LISTEN=ADDR:PORT
# opens it to the rig network (default 127.0.0.1:8080, or DIR/dashboard.yaml's listen).
if [[ -x "$bin_dir/mwd-dashboard" ]]; then
  mapfile -t dashboard_config < <(config_of dashboard)
  dashboard_args=()
  [[ -n "${MWD_DASHBOARD_LISTEN:-}" ]] && dashboard_args+=(--listen "$MWD_DASHBOARD_LISTEN")
  start dashboard "$bin_dir/mwd-dashboard" "${dashboard_config[@]}" "${common[@]}" \
    "${dashboard_args[@]}" >>"$work_dir/dashboard.log"
  for _ in $(seq 100); do grep -q "^mwd-dashboard: http" "$work_dir/dashboard.log" 2>/dev/null && break; sleep 0.05; done
  url="$(grep -o "^mwd-dashboard: http://[^ ]*" "$work_dir/dashboard.log" | tail -n 1 | cut -d" " -f2)"
  say "dashboard: ${url:-not serving (see $work_dir/dashboard.log)}; Foxglove: ${url:+${url/http/ws}foxglove}"
fi
acquisition_args=(--wait-for-readers-s 10)
[[ -n "$scenario" ]] && acquisition_args+=(--scenario "$scenario")
start acquisition "$bin_dir/mwd-acquisition" "${acquisition_config[@]}" "${common[@]}" \
  "${acquisition_args[@]}"

if [[ -n "$seconds" ]]; then
  end=$(awk -v s="$SECONDS" -v d="$seconds" 'BEGIN { printf "%d", s + d + 0.999 }')
  while [[ $SECONDS -lt $end ]]; do
    for i in "${!pids[@]}"; do
      kill -0 "${pids[i]}" 2>/dev/null || { say "${names[i]} exited early (see $work_dir/${names[i]}.log)"; end=0; }
    done
    sleep 0.2
  done
else
  wait -n "${pids[@]}" || true
  say "a service exited (see the logs in $work_dir)"
fi
stop_all

status=0
for i in "${!pids[@]}"; do
  if kill -0 "${pids[i]}" 2>/dev/null; then
    say "${names[i]} is still running"
    status=1
  fi
done
shm_after="$(ls /dev/shm 2>/dev/null | sort || true)"
left="$(comm -13 <(printf '%s\n' "$shm_before") <(printf '%s\n' "$shm_after") | grep -i fastrtps || true)"
if [[ -n "$left" ]]; then
  say "shared-memory files left behind: $(echo "$left" | tr '\n' ' ')"
  status=1
else
  say "stopped cleanly: no process and no shared-memory file left behind"
fi
if [[ -f "$log_store" ]]; then
  say "log store: $("$bin_dir/mwd-log" --store "$log_store" --tools 2>&1 | tr '\n' ' ')"
fi
if [[ -f "$log_store" ]]; then
  stations="$("$bin_dir/mwd-survey" stations --log-store "$log_store" --all 2>/dev/null | tail -n +2 | wc -l)"
  say "survey stations logged: $stations (mwd-survey stations --log-store $log_store)"
fi
trap - EXIT
exit $status
