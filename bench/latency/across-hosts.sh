#!/usr/bin/env bash
# mwd-pipeline-latency with every service on a host of its own: three network-namespace hosts of
# tests/hosts/netns.sh (own link on one bridge, own address, own /dev/shm), so every DDS hop is
# UDP over a link, as on three machines.
#   tool     mwd-pipeline-latency: the raw-sample publisher, the attitude subscriber, the pty
#            reader (the serial line stays with it, as the gateway's cable would); mwd-acquisition
#            too when --acquisition-seconds is given
#   solver   mwd-solver, and mwd-bare-relay for the baseline run
#   gateway  mwd-gateway (its log store in the tool's work directory)
# Latencies still come from one clock: the hosts share the machine's kernel.
#
# Usage: across-hosts.sh [OPTIONS] [--] [mwd-pipeline-latency flags...]
#   --bin-dir DIR          where the executables are (default: build/bin of this checkout)
#   --discovery KIND       multicast: the services' built-in profile, as the hosts tests use it
#                          (default); peers: deploy/fastdds/mwd-profile.sh peers, the three hosts'
#                          addresses as unicast initial peers and no multicast
#   --loss PERCENT         drop PERCENT % (0-100) of the frames each way on the solver's link
#   --shape RATE           limit the solver's link to RATE each way (tc tbf, e.g. 1mbit)
# Any other flag goes to mwd-pipeline-latency (--tools, --seconds, --json, ...), except those this
# script sets itself (--launcher, --qos-file, --bin-dir). Without --acquisition-seconds, it passes
# --acquisition-seconds 0 (no acquisition memory run).
# At the end it prints what the loss rules dropped and what the token buckets dropped on the
# solver's link. Needs root, iproute2 and util-linux (and nftables for --loss), as netns.sh does.
# Exit status: mwd-pipeline-latency's; 2 for a bad flag; 1 when the hosts cannot be made.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SOURCE="$(cd "$HERE/../.." && pwd)"
NETNS="$SOURCE/tests/hosts/netns.sh"
usage() { sed -n '/^# Usage:/,/^# Exit status/s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"; }
bad() { printf 'across-hosts.sh: ERROR: %s\n' "$*" >&2; exit 2; }
die() { printf 'across-hosts.sh: ERROR: %s\n' "$*" >&2; exit 1; }

bin_dir="$SOURCE/build/bin"
discovery=multicast
loss=0
shape=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --bin-dir) [[ $# -ge 2 ]] || bad "--bin-dir needs a directory"; bin_dir="$2"; shift 2 ;;
    --discovery)
      [[ $# -ge 2 && ( "$2" == multicast || "$2" == peers ) ]] ||
        bad "--discovery is multicast or peers, not '${2:-}'"
      discovery="$2"; shift 2 ;;
    --loss)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -le 100 ]] || bad "--loss needs a percentage 0-100, not '${2:-}'"
      loss="$2"; shift 2 ;;
    --shape)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+[kmg]?bit$ ]] || bad "--shape needs a rate such as 1mbit, not '${2:-}'"
      shape="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
acquisition_given=0
for arg in "$@"; do
  case "$arg" in
    --launcher*|--qos-file*|--bin-dir*) bad "$arg is set by this script (see --help)" ;;
    --acquisition-seconds*) acquisition_given=1 ;;
  esac
done
extra=()
[[ $acquisition_given -eq 1 ]] || extra+=(--acquisition-seconds 0)
tool="$bin_dir/mwd-pipeline-latency"
[[ -x "$tool" ]] || bad "cannot execute $tool (build it, or pass --bin-dir)"
bin_dir="$(cd "$bin_dir" && pwd)"
tool="$bin_dir/mwd-pipeline-latency"
# The tool splits a launcher's words at blanks, with no quoting.
[[ "$NETNS" != *[[:space:]]* ]] || die "the checkout's path has a blank in it: $SOURCE"

work="$(mktemp -d -t mwd-across-hosts.XXXXXX)"
tool_pid=""
finish() {
  if [[ -n "$tool_pid" ]]; then  # interrupted: the tool stops its services, then the hosts go
    kill -TERM "$tool_pid" 2>/dev/null || true
    wait "$tool_pid" 2>/dev/null || true
  fi
  "$NETNS" down $$ || true
  rm -rf "$work"
}
trap finish EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

hosts="$("$NETNS" up $$ tool solver gateway)" || die "cannot make the hosts (netns.sh up)"
declare -A ns address
while read -r name namespace addr; do
  ns[$name]="$namespace"
  address[$name]="$addr"
done <<<"$hosts"
[[ ${#ns[@]} -eq 3 ]] || die "netns.sh up printed: $hosts"

qos=()
if [[ "$discovery" == peers ]]; then
  "$SOURCE/deploy/fastdds/mwd-profile.sh" peers "${address[tool]}" "${address[solver]}" \
    "${address[gateway]}" >"$work/site.xml"
  qos=(--qos-file "$work/site.xml")
fi
[[ "$loss" -eq 0 ]] || "$NETNS" loss $$ solver "$loss"
[[ -z "$shape" ]] || "$NETNS" shape $$ solver "$shape"

printf 'across-hosts.sh: hosts tool %s, solver %s, gateway %s; discovery %s; solver link: loss %s %%, rate %s; net.core.rmem_max %s, wmem_max %s\n' \
  "${address[tool]}" "${address[solver]}" "${address[gateway]}" "$discovery" "$loss" \
  "${shape:-unlimited}" "$(cat /proc/sys/net/core/rmem_max)" "$(cat /proc/sys/net/core/wmem_max)"

# In the background, so that this shell can pass on SIGINT/SIGTERM and still take the hosts down.
"$NETNS" exec "${ns[tool]}" "$tool" --bin-dir "$bin_dir" "${qos[@]}" \
  --launcher "mwd-solver=$NETNS exec ${ns[solver]}" \
  --launcher "mwd-bare-relay=$NETNS exec ${ns[solver]}" \
  --launcher "mwd-gateway=$NETNS exec ${ns[gateway]}" \
  "${extra[@]}" "$@" &
tool_pid=$!
status=0
wait "$tool_pid" || status=$?
tool_pid=""

[[ "$loss" -eq 0 ]] || printf 'across-hosts.sh: the loss rules dropped %s frames on the solver link\n' \
  "$("$NETNS" dropped $$ solver)"
[[ -z "$shape" ]] || printf 'across-hosts.sh: the token buckets dropped %s frames on the solver link\n' \
  "$("$NETNS" shaped $$ solver)"
exit "$status"
