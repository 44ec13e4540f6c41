#!/usr/bin/env bash
# Starts the rig over several hosts from one hosts file (deploy/rig-hosts.example): each service
# on the host the file names, through ssh or a local command prefix (the tests: a network
# namespace), with the site's Fast DDS profile written from the file's discovery line. Stops
# everything on Ctrl-C, SIGTERM or after --seconds N. `deploy/rig.sh --hosts FILE ...` runs this.
#
# Usage: deploy/rig-hosts.sh --hosts FILE [options]     (--help)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

usage() {
  cat <<'USAGE'
Usage: deploy/rig.sh --hosts FILE [options]

Runs mwd-acquisition, mwd-solver, mwd-gateway with mwd-monitor beside it (and mwd-rig-depth when
the file places it) each on its host, plus the discovery servers of `discovery server`. The file's
format: deploy/rig-hosts.example.

  --hosts FILE       the hosts file (required)
  --seconds N        stop after N seconds (default: run until Ctrl-C)
  --scenario FILE    the simulator scenario (copied to ssh hosts; default: the embedded demo)
  --work-dir DIR     here: the service logs and the site profile (default: build/rig-hosts);
                     on the hosts: the file's work-dir, else this same path
  --bin-dir DIR      where the executables are on every host (default: build/bin; /usr/bin for
                     the Debian package)
  --csv              the monitor prints CSV instead of live lines
  --help             this text

Each service's stderr goes to WORK_DIR/<service>.log here, the monitor's output to the terminal.
An ssh host needs key login (BatchMode) and a POSIX sh; the service stops when its ssh session
ends (rig.sh stopping, or killed: the session's stdin closes).
USAGE
}

die() { printf 'rig.sh --hosts: ERROR: %s\n' "$*" >&2; exit 2; }
say() { printf '=== rig.sh: %s\n' "$*" >&2; }

hosts_file=""
seconds=""
scenario=""
work_dir="$ROOT/build/rig-hosts"
bin_dir="$ROOT/build/bin"
monitor_csv=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --hosts) [[ $# -ge 2 ]] || die "--hosts needs a file"; hosts_file="$2"; shift 2 ;;
    --seconds) [[ $# -ge 2 ]] || die "--seconds needs a value"; seconds="$2"; shift 2 ;;
    --scenario) [[ $# -ge 2 ]] || die "--scenario needs a file"; scenario="$2"; shift 2 ;;
    --work-dir) [[ $# -ge 2 ]] || die "--work-dir needs a directory"; work_dir="$2"; shift 2 ;;
    --bin-dir) [[ $# -ge 2 ]] || die "--bin-dir needs a directory"; bin_dir="$2"; shift 2 ;;
    --csv) monitor_csv=1; shift ;;
    *) die "unknown argument '$1' (see --help; with --hosts: $0 --help)" ;;
  esac
done
[[ -n "$hosts_file" ]] || die "--hosts FILE is required"
[[ -f "$hosts_file" ]] || die "hosts file '$hosts_file' does not exist"
[[ -z "$seconds" || "$seconds" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--seconds needs a number, not '$seconds'"
[[ -z "$scenario" || -f "$scenario" ]] || die "--scenario '$scenario' does not exist"

# --- the hosts file ------------------------------------------------------------------------
declare -A address kind run service_host
host_names=()
discovery=multicast
servers=()
domain=0
remote_dir=""
n=0
while IFS= read -r line || [[ -n "$line" ]]; do
  n=$((n + 1))
  line="${line%%#*}"
  read -r -a w <<<"$line"
  [[ ${#w[@]} -eq 0 ]] && continue
  where="$hosts_file:$n"
  case "${w[0]}" in
    host)
      [[ ${#w[@]} -ge 4 ]] || die "$where: host NAME ADDRESS ssh DEST... | exec [PREFIX...]"
      [[ "${w[1]}" =~ ^[A-Za-z0-9_.-]+$ ]] || die "$where: bad host name '${w[1]}'"
      [[ -z "${address[${w[1]}]:-}" ]] || die "$where: host '${w[1]}' twice"
      [[ "${w[2]}" =~ ^[0-9]+\.[0-9]+\.[0-9]+\.[0-9]+$ ]] || die "$where: '${w[2]}' is not an IPv4 address"
      [[ "${w[3]}" == ssh || "${w[3]}" == exec ]] || die "$where: reach a host with ssh or exec, not '${w[3]}'"
      [[ "${w[3]}" == exec || ${#w[@]} -ge 5 ]] || die "$where: ssh needs a destination"
      address[${w[1]}]="${w[2]}"
      kind[${w[1]}]="${w[3]}"
      run[${w[1]}]="${w[*]:4}"
      host_names+=("${w[1]}") ;;
    service)
      [[ ${#w[@]} -eq 3 ]] || die "$where: service SERVICE HOST"
      case "${w[1]}" in acquisition | solver | gateway | rig-depth) ;; *)
        die "$where: unknown service '${w[1]}' (acquisition, solver, gateway, rig-depth)" ;;
      esac
      service_host[${w[1]}]="${w[2]}" ;;
    discovery)
      discovery="${w[1]:-}"
      case "$discovery" in
        multicast | peers) [[ ${#w[@]} -eq 2 ]] || die "$where: discovery $discovery takes nothing more" ;;
        server) [[ ${#w[@]} -ge 3 ]] || die "$where: discovery server HOST:PORT..."; servers=("${w[@]:2}") ;;
        *) die "$where: discovery multicast, peers or server, not '$discovery'" ;;
      esac ;;
    domain) [[ ${#w[@]} -eq 2 && "${w[1]}" =~ ^[0-9]+$ && ${w[1]} -le 232 ]] || die "$where: domain 0..232"; domain="${w[1]}" ;;
    work-dir) [[ ${#w[@]} -eq 2 && "${w[1]}" == /* ]] || die "$where: work-dir ABSOLUTE-PATH"; remote_dir="${w[1]}" ;;
    *) die "$where: unknown line '${w[0]}' (host, service, discovery, domain, work-dir)" ;;
  esac
done <"$hosts_file"
for s in acquisition solver gateway; do
  [[ -n "${service_host[$s]:-}" ]] || die "$hosts_file: no 'service $s HOST' line"
done
for s in "${!service_host[@]}"; do
  [[ -n "${address[${service_host[$s]}]:-}" ]] || die "$hosts_file: service $s on unknown host '${service_host[$s]}'"
done
server_addrs=()
for s in "${servers[@]}"; do
  [[ "$s" =~ ^([^:]+):([0-9]+)$ && -n "${address[${BASH_REMATCH[1]}]:-}" ]] ||
    die "$hosts_file: discovery server '$s' is not KNOWN-HOST:PORT"
  server_addrs+=("${address[${BASH_REMATCH[1]}]}:${BASH_REMATCH[2]}")
done

mkdir -p "$work_dir"
work_dir="$(cd "$work_dir" && pwd)"
remote_dir="${remote_dir:-$work_dir}"

# --- the site profile ------------------------------------------------------------------------
profile=""
case "$discovery" in
  peers)
    peers=()
    for h in "${host_names[@]}"; do peers+=("${address[$h]}"); done
    profile="$work_dir/mwd_site.xml"
    "$ROOT/deploy/fastdds/mwd-profile.sh" peers "${peers[@]}" >"$profile" ;;
  server)
    profile="$work_dir/mwd_site.xml"
    "$ROOT/deploy/fastdds/mwd-profile.sh" server "${server_addrs[@]}" >"$profile" ;;
esac

# --- running things on hosts -----------------------------------------------------------------
# The ssh sessions' stdin: the read end of a pipe whose only writer is this script (fd 3; every
# child closes it), which nobody writes: a remote command waits on it, so it ends when its
# session ends or this script goes, killed or not.
fifo="$work_dir/.ssh-stdin.$$"
mkfifo "$fifo"
exec 4<>"$fifo"  # held open for a moment, so that neither open below blocks
exec 3>"$fifo" 5<"$fifo"
exec 4>&-
rm -f "$fifo"

quote() { local a out=""; for a in "$@"; do out+="$(printf '%q' "$a") "; done; printf '%s' "$out"; }
# on HOST COMMAND...: runs COMMAND there in the foreground (stdin from /dev/null for exec).
on() {
  local host="$1" prefix
  shift
  read -r -a prefix <<<"${run[$host]}"
  if [[ "${kind[$host]}" == exec ]]; then
    "${prefix[@]}" "$@" </dev/null 3>&- 5<&-
  else
    ssh -o BatchMode=yes "${prefix[@]}" "$(quote "$@")" </dev/null 3>&- 5<&-
  fi
}
# copy_to HOST FILE: FILE at the same name in the host's work dir; prints the host's path.
copy_to() {
  local host="$1" file="$2"
  if [[ "${kind[$host]}" == exec ]]; then printf '%s\n' "$file"; return; fi
  on "$host" mkdir -p "$remote_dir" >/dev/null
  local prefix
  read -r -a prefix <<<"${run[$host]}"
  ssh -o BatchMode=yes "${prefix[@]}" "cat > $(quote "$remote_dir/$(basename "$file")")" <"$file" 3>&- 5<&-
  printf '%s\n' "$remote_dir/$(basename "$file")"
}

pids=()
names=()
# start HOST NAME COMMAND...: in the background, its output to WORK_DIR/NAME.log here (the
# monitor's stdout to this script's).
start() {
  local host="$1" name="$2" prefix out=1
  shift 2
  read -r -a prefix <<<"${run[$host]}"
  [[ "$name" == monitor ]] || exec {out}>>"$work_dir/$name.log"
  if [[ "${kind[$host]}" == exec ]]; then
    "${prefix[@]}" "$@" </dev/null >&"$out" 2>>"$work_dir/$name.log" 3>&- 5<&- &
  else
    # The service runs while the session's stdin is open; then it gets SIGTERM.
    ssh -o BatchMode=yes "${prefix[@]}" \
      "sh -c '\"\$@\" </dev/null & p=\$!; trap \"kill -TERM \$p\" HUP TERM; read _; kill -TERM \$p; wait \$p' sh $(quote "$@")" \
      <&5 >&"$out" 2>>"$work_dir/$name.log" 3>&- 5<&- &
  fi
  [[ "$out" -eq 1 ]] || exec {out}>&-
  pids+=($!)
  names+=("$name@$host")
}

# shellcheck source=lib/processes.sh
source "$ROOT/deploy/lib/processes.sh"  # stop_all, on exit and on a signal

bus_for() {  # bus_for HOST: the bus arguments of a service there
  printf '%s\n' --domain-id "$domain"
  [[ -n "$profile" ]] && printf '%s\n' --qos-file "$(copy_to "$1" "$profile")"
  return 0
}

say "discovery: $discovery${profile:+ (profile $profile)}; domain $domain; logs: $work_dir/*.log"
id=0
for s in "${servers[@]}"; do
  h="${s%:*}"
  start "$h" "discovery-server-$id" fast-discovery-server -x "$ROOT/deploy/fastdds/mwd_server.xml" \
    -i "$id" -l "${address[$h]}" -p "${s##*:}"
  id=$((id + 1))
done

gw="${service_host[gateway]}"
on "$gw" mkdir -p "$remote_dir"
tty_link="$remote_dir/ttyMWD0"
log_store="$remote_dir/mwd-log.sqlite"
monitor_args=(--pty-link "$tty_link" --stats)
[[ $monitor_csv -eq 1 ]] && monitor_args+=(--csv)
start "$gw" monitor "$bin_dir/mwd-monitor" "${monitor_args[@]}"
for _ in $(seq 200); do on "$gw" test -e "$tty_link" && break; sleep 0.05; done
on "$gw" test -e "$tty_link" || die "mwd-monitor on $gw did not open its pseudo-terminal (see $work_dir/monitor.log)"

mapfile -t bus < <(bus_for "$gw")
start "$gw" gateway "$bin_dir/mwd-gateway" "${bus[@]}" --device "$tty_link" --log-store "$log_store"
mapfile -t bus < <(bus_for "${service_host[solver]}")
start "${service_host[solver]}" solver "$bin_dir/mwd-solver" "${bus[@]}" \
  --journal "$work_dir/mwd-solver.journal"
scenario_args=()
if [[ -n "${service_host[rig-depth]:-}" ]]; then
  h="${service_host[rig-depth]}"
  mapfile -t bus < <(bus_for "$h")
  [[ -n "$scenario" ]] && scenario_args=(--scenario "$(copy_to "$h" "$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")")")
  start "$h" depth "$bin_dir/mwd-rig-depth" "${bus[@]}" "${scenario_args[@]}"
fi
h="${service_host[acquisition]}"
mapfile -t bus < <(bus_for "$h")
scenario_args=()
[[ -n "$scenario" ]] && scenario_args=(--scenario "$(copy_to "$h" "$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")")")
start "$h" acquisition "$bin_dir/mwd-acquisition" "${bus[@]}" --wait-for-readers-s 30 "${scenario_args[@]}"
say "started: ${names[*]}"

if [[ -n "$seconds" ]]; then
  end=$(awk -v s="$SECONDS" -v d="$seconds" 'BEGIN { printf "%d", s + d + 0.999 }')
  while [[ $SECONDS -lt $end ]]; do
    for i in "${!pids[@]}"; do
      kill -0 "${pids[i]}" 2>/dev/null || { say "${names[i]} exited early (see $work_dir/${names[i]%@*}.log)"; end=0; }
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
  if kill -0 "${pids[i]}" 2>/dev/null; then say "${names[i]} is still running"; status=1; fi
done
say "log store on $gw: $(on "$gw" "$bin_dir/mwd-log" --store "$log_store" --tools 2>&1 | tr '\n' ' ')"
trap - EXIT
exit $status
