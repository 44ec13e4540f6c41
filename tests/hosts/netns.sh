#!/usr/bin/env bash
# Hosts on one machine for tests: each "host" a network namespace with one veth link to a bridge
# that lives in a namespace of its own (the machine's root namespace gets nothing: no link, no
# address, no route), addresses link-local 169.254.10.N/24. A process runs on a host through
# `netns.sh exec`, which also gives it a private mount namespace with its own tmpfs on /dev/shm
# and its own hostname, so two hosts share no memory and talk only over the network.
#
# Usage:
#   netns.sh up [--no-multicast] OWNER_PID HOST...
#                                     make the hosts (names [a-z0-9]{1,8}); prints "NAME NS ADDRESS";
#                                     --no-multicast: the bridge carries no multicast at all
#   netns.sh down OWNER_PID           kill what runs in them, delete them (idempotent)
#   netns.sh reap                     `down` every run whose owner process is gone (stale ones)
#   netns.sh exec NS COMMAND...       run COMMAND on the host whose namespace is NS
#   netns.sh link OWNER_PID HOST down|up
#                                     cut the host's cable at the switch (its bridge port), or heal it;
#                                     the host keeps its address and routes, as with a pulled cable
#   netns.sh shape OWNER_PID HOST RATE
#                                     limit the host's link to RATE (tc tbf, e.g. 1mbit) both ways
#   netns.sh loss OWNER_PID HOST PERCENT
#                                     drop PERCENT % (0-100) of the frames on the host's link, each
#                                     way, at random (nftables numgen random; 0 removes the rules)
#   netns.sh dropped OWNER_PID HOST   print how many frames the loss rules dropped so far
#   netns.sh shaped OWNER_PID HOST    print how many frames the rate limit (shape) dropped so far
#   netns.sh fragments OWNER_PID HOST print how many IP fragments the host received so far (its
#                                     /proc/net/snmp ReasmReqds: datagrams a sender had to split)
#   netns.sh check                    exit 1 with the reason if namespaces cannot be made here
#
# Namespaces are named mwdh-OWNER_PID-HOST (the bridge: mwdh-OWNER_PID-br), so parallel runs do
# not collide and a run killed before its cleanup is found and removed by the next `reap`.
# Needs root and iproute2 (ip, bridge and veth support in the kernel), util-linux (unshare);
# `loss` needs nftables.
set -euo pipefail

PREFIX=mwdh
die() { printf 'netns.sh: ERROR: %s\n' "$*" >&2; exit 1; }

check() {
  [[ "$(id -u)" -eq 0 ]] || die "network namespaces need root (running as uid $(id -u))"
  command -v ip >/dev/null || die "'ip' (iproute2) is not installed"
  command -v unshare >/dev/null || die "'unshare' (util-linux) is not installed"
  local probe="$PREFIX-$$-probe"
  ip netns add "$probe" 2>/dev/null || die "'ip netns add' fails here (no network namespaces?)"
  if ! ip -n "$probe" link add probe0 type veth peer name probe1 2>/dev/null ||
     ! ip -n "$probe" link add probebr type bridge 2>/dev/null; then
    ip netns del "$probe"
    die "the kernel refuses veth or bridge links in a namespace"
  fi
  ip netns del "$probe"
}

namespaces_of() {  # namespaces_of OWNER_PID
  ip netns list 2>/dev/null | awk '{print $1}' | grep -E "^$PREFIX-$1-[a-z0-9]+$" || true
}

down() {
  local owner="$1" ns pid
  [[ "$owner" =~ ^[0-9]+$ ]] || die "down needs the owner's pid, not '$owner'"
  for ns in $(namespaces_of "$owner"); do
    for pid in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
  done
  for ns in $(namespaces_of "$owner"); do ip netns del "$ns" 2>/dev/null || true; done
  [[ -z "$(namespaces_of "$owner")" ]] || die "could not delete $(namespaces_of "$owner" | tr '\n' ' ')"
}

reap() {
  local owner
  for owner in $(ip netns list 2>/dev/null | awk '{print $1}' |
                 sed -nE "s/^$PREFIX-([0-9]+)-[a-z0-9]+$/\1/p" | sort -u); do
    kill -0 "$owner" 2>/dev/null || down "$owner"
  done
}

up() {
  local multicast=1
  if [[ "${1:-}" == --no-multicast ]]; then multicast=0; shift; fi
  local owner="${1:-}"
  shift
  [[ "$owner" =~ ^[0-9]+$ ]] || die "up needs the owner's pid, not '$owner'"
  [[ $# -ge 1 && $# -le 200 ]] || die "up needs 1 to 200 host names"
  check
  reap
  [[ -z "$(namespaces_of "$owner")" ]] || die "owner $owner already has hosts: netns.sh down $owner first"
  local br="$PREFIX-$owner-br" i=0 name ns
  trap 'down "$owner"' ERR
  ip netns add "$br"
  if [[ $multicast -eq 1 ]]; then
    ip -n "$br" link add br0 type bridge mcast_snooping 0
  else
    # A switch that drops multicast: snooping on, no querier anywhere (so no group counts as
    # known and every multicast frame is flooded) and no port taking flooded multicast.
    ip -n "$br" link add br0 type bridge mcast_snooping 1 mcast_querier 0
  fi
  ip -n "$br" link set br0 up
  for name in "$@"; do
    [[ "$name" =~ ^[a-z0-9]{1,8}$ && "$name" != br ]] || die "bad host name '$name'"
    i=$((i + 1))
    ns="$PREFIX-$owner-$name"
    ip netns add "$ns"
    # Both ends made inside the bridge's namespace, the host's end then moved: the root
    # namespace never holds a link of the run.
    ip -n "$br" link add "to-$name" type veth peer name eth0 netns "$ns"
    ip -n "$br" link set "to-$name" master br0 up
    [[ $multicast -eq 1 ]] || ip netns exec "$br" bridge link set dev "to-$name" mcast_flood off mcast_router 0
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "169.254.10.$i/24" dev eth0
    ip -n "$ns" link set eth0 up
    if [[ $multicast -eq 1 ]]; then
      # Multicast (Fast DDS's default discovery) leaves through the host's one link.
      ip -n "$ns" route add 224.0.0.0/4 dev eth0
    else
      ip -n "$ns" link set eth0 multicast off
    fi
    printf '%s %s 169.254.10.%d\n' "$name" "$ns" "$i"
  done
  trap - ERR
}

exec_on() {
  local ns="$1"
  shift
  [[ "$ns" =~ ^$PREFIX-[0-9]+-[a-z0-9]+$ ]] || die "exec needs a namespace of this harness, not '$ns'"
  [[ $# -ge 1 ]] || die "exec needs a command"
  # A private mount namespace with its own /dev/shm (Fast DDS's shared memory cannot cross
  # hosts), and its own hostname; then the command replaces the shell (same pid).
  exec ip netns exec "$ns" unshare --mount --uts --propagation private \
    sh -c 'mount -t tmpfs -o size=256m tmpfs /dev/shm && hostname "$0" && exec "$@"' \
    "${ns#"$PREFIX"-*-}" "$@"
}

link() {
  [[ $# -eq 3 && "$1" =~ ^[0-9]+$ && ( "$3" == up || "$3" == down ) ]] ||
    die "usage: netns.sh link OWNER_PID HOST down|up"
  ip -n "$PREFIX-$1-br" link set "to-$2" "$3" || die "no host '$2' of owner $1"
}

shape() {
  [[ $# -eq 3 && "$1" =~ ^[0-9]+$ && "$3" =~ ^[0-9]+[kmg]?bit$ ]] ||
    die "usage: netns.sh shape OWNER_PID HOST RATE (e.g. 1mbit)"
  # Out of the host (its eth0) and into it (its bridge port): a token bucket each way.
  ip netns exec "$PREFIX-$1-$2" tc qdisc replace dev eth0 root tbf rate "$3" burst 16kb latency 500ms ||
    die "cannot shape host '$2' of owner $1 (tc tbf)"
  ip netns exec "$PREFIX-$1-br" tc qdisc replace dev "to-$2" root tbf rate "$3" burst 16kb latency 500ms ||
    die "cannot shape host '$2' of owner $1 (tc tbf)"
}

loss() {
  [[ $# -eq 3 && "$1" =~ ^[0-9]+$ && "$3" =~ ^[0-9]+$ && "$3" -le 100 ]] ||
    die "usage: netns.sh loss OWNER_PID HOST PERCENT (0-100)"
  command -v nft >/dev/null || die "'nft' (nftables, deploy/install-deps.sh) is not installed"
  local host_ns="$PREFIX-$1-$2" br_ns="$PREFIX-$1-br" ns dev
  ip netns exec "$host_ns" true 2>/dev/null || die "no host '$2' of owner $1"
  # At the ingress of each end of the host's veth: into the host (its eth0) and from it into the
  # switch (its bridge port). Frames vanish on the wire; no sender is told (an output-hook drop
  # would fail the sender's sendto, which a lost frame does not). This kernel has no egress hook.
  for ns in "$host_ns" "$br_ns"; do
    if [[ "$ns" == "$host_ns" ]]; then dev=eth0; else dev="to-$2"; fi
    ip netns exec "$ns" nft delete table netdev "mwdloss-$2" 2>/dev/null || true
    [[ "$3" -eq 0 ]] && continue
    ip netns exec "$ns" nft -f - <<EOF || die "cannot add the loss rules on host '$2' (nft)"
table netdev mwdloss-$2 {
  chain ingress {
    type filter hook ingress device "$dev" priority 0;
    numgen random mod 100 < $3 counter drop
  }
}
EOF
  done
}

dropped() {
  [[ $# -eq 2 && "$1" =~ ^[0-9]+$ ]] || die "usage: netns.sh dropped OWNER_PID HOST"
  local ns total=0 n
  for ns in "$PREFIX-$1-$2" "$PREFIX-$1-br"; do
    n="$(ip netns exec "$ns" nft list table netdev "mwdloss-$2" 2>/dev/null |
         sed -nE 's/.* counter packets ([0-9]+) .*/\1/p')"
    total=$((total + ${n:-0}))
  done
  echo "$total"
}

shaped() {
  [[ $# -eq 2 && "$1" =~ ^[0-9]+$ ]] || die "usage: netns.sh shaped OWNER_PID HOST"
  local total=0 n
  # tc -s: " Sent 1234 bytes 56 pkt (dropped 7, overlimits 8 requeues 0)", one per token bucket.
  for n in $(ip netns exec "$PREFIX-$1-$2" tc -s qdisc show dev eth0 2>/dev/null |
             sed -nE 's/.*\(dropped ([0-9]+),.*/\1/p') \
           $(ip netns exec "$PREFIX-$1-br" tc -s qdisc show dev "to-$2" 2>/dev/null |
             sed -nE 's/.*\(dropped ([0-9]+),.*/\1/p'); do
    total=$((total + n))
  done
  echo "$total"
}

fragments() {
  [[ $# -eq 2 && "$1" =~ ^[0-9]+$ ]] || die "usage: netns.sh fragments OWNER_PID HOST"
  ip netns exec "$PREFIX-$1-$2" true 2>/dev/null || die "no host '$2' of owner $1"
  # Two "Ip:" lines, the names and then the values; found by name, not by place.
  ip netns exec "$PREFIX-$1-$2" awk '
    $1 == "Ip:" && !names { for (i = 2; i <= NF; i++) if ($i == "ReasmReqds") at = i; names = 1; next }
    $1 == "Ip:" && names && at { print $at; found = 1 }
    END { exit !found }' /proc/net/snmp || die "no ReasmReqds in /proc/net/snmp on host '$2'"
}

[[ $# -ge 1 ]] || die "usage: netns.sh up|down|reap|exec|link|shape|loss|dropped|shaped|fragments|check ... (see the header)"
command="$1"
shift
case "$command" in
  up) up "$@" ;;
  down) [[ $# -eq 1 ]] || die "usage: netns.sh down OWNER_PID"; down "$1" ;;
  reap) reap ;;
  exec) exec_on "$@" ;;
  link) link "$@" ;;
  shape) shape "$@" ;;
  loss) loss "$@" ;;
  dropped) dropped "$@" ;;
  shaped) shaped "$@" ;;
  fragments) fragments "$@" ;;
  check) check ;;
  *) die "unknown command '$command'" ;;
esac
