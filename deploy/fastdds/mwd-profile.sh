#!/usr/bin/env bash
# Writes a site's Fast DDS profiles for a rig over several hosts: the participant for the site's
# discovery, and the endpoint profiles copied unchanged from mwd_single_host.xml (the profile
# names the code looks up, the same QoS everywhere). One file serves every host of the site: it
# names the discovery servers or the peers, never the host it runs on.
#
# Usage:
#   mwd-profile.sh server ADDR:PORT [ADDR:PORT...]   CLIENT of these discovery servers; the first
#                                                    is `fast-discovery-server -i 0`, the next -i 1
#   mwd-profile.sh peers ADDR [ADDR...]              SIMPLE discovery to these unicast peers only,
#                                                    no multicast at all
#   mwd-profile.sh multicast                         the default (mwd_single_host.xml as it is)
# The XML goes to stdout. deploy/rig.sh --hosts writes it from the hosts file; the committed
# mwd_discovery_server.xml and mwd_unicast_peers.xml are this script's output for the example
# site in deploy/rig-hosts.example (a test checks that they still are).
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BASE="$HERE/mwd_single_host.xml"
die() { printf 'mwd-profile.sh: ERROR: %s\n' "$*" >&2; exit 2; }
is_ipv4() {
  [[ "$1" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] || return 1
  local i
  for i in 1 2 3 4; do [[ ${BASH_REMATCH[i]} -le 255 ]] || return 1; done
}

[[ $# -ge 1 ]] || die "usage: mwd-profile.sh server ADDR:PORT... | peers ADDR... | multicast"
kind="$1"
shift
case "$kind" in
  multicast) [[ $# -eq 0 ]] || die "multicast takes no address"; cat "$BASE"; exit 0 ;;
  server)
    [[ $# -ge 1 ]] || die "server needs at least one ADDR:PORT"
    [[ $# -le 256 ]] || die "at most 256 discovery servers"
    for s in "$@"; do
      [[ "$s" =~ ^([^:]+):([0-9]{1,5})$ ]] && is_ipv4 "${BASH_REMATCH[1]}" &&
        [[ ${BASH_REMATCH[2]} -ge 1 && ${BASH_REMATCH[2]} -le 65535 ]] ||
        die "a discovery server is IPV4:PORT, not '$s'"
    done ;;
  peers)
    [[ $# -ge 1 ]] || die "peers needs at least one address"
    for p in "$@"; do is_ipv4 "$p" || die "a peer is an IPv4 address, not '$p'"; done ;;
  *) die "unknown discovery '$kind' (server, peers or multicast)" ;;
esac

cat <<EOF
<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Written by deploy/fastdds/mwd-profile.sh $kind $*
  The profile names and endpoint QoS are mwd_single_host.xml's (see its header); only the
  participant differs: shared memory between processes of one host, UDPv4 between hosts,
EOF
if [[ "$kind" == server ]]; then
  cat <<'EOF'
  discovery through discovery servers (CLIENT of every server listed; Fast DDS's
  fast-discovery-server -i N is the N-th, counting from 0). Any one server alive is enough.
-->
EOF
else
  cat <<'EOF'
  discovery by unicast to the initial peers only: no multicast is sent or joined (a network
  that drops multicast). A peer address reaches the first 8 participants of a domain there.
-->
EOF
fi
cat <<'EOF'
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>mwd_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>mwd_udpv4</transport_id>
        <type>UDPv4</type>
        <!-- a tick of 100 tools is 100 datagrams at once: the OS default (208 KiB) holds two ticks -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <maxInitialPeersRange>8</maxInitialPeersRange>
        <!-- at most 1200 bytes a datagram (QUIC's choice), below the MTU of any link, tunnels
             included: the IP layer splits a larger one, and a datagram is lost when any one of
             its pieces is. At 30 % loss Fast DDS's repairs, many samples a datagram, then never
             got through, and the gateway lost solutions (docs/RIG.md, "A cut cable, loss"). -->
        <maxMessageSize>1200</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="mwd_participant">
      <rtps>
        <builtin>
EOF
# The lease of mwd_single_host.xml: a participant killed without a goodbye is forgotten after
# 3 s, so a restarted process that reuses its ports receives again (deploy/fastdds/README.md).
lease() {
  printf '            <leaseDuration><sec>3</sec></leaseDuration>\n'
  printf '            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>\n'
}
if [[ "$kind" == server ]]; then
  printf '          <discovery_config>\n'
  printf '            <discoveryProtocol>CLIENT</discoveryProtocol>\n'
  lease
  printf '            <discoveryServersList>\n'
  id=0
  for s in "$@"; do
    # Fast DDS 2.9 names server N by this GUID prefix (what fast-discovery-server -i N uses).
    printf '              <RemoteServer prefix="44.53.%02x.5f.45.50.52.4f.53.49.4d.41">\n' "$id"
    printf '                <metatrafficUnicastLocatorList>\n'
    printf '                  <locator><udpv4><address>%s</address><port>%s</port></udpv4></locator>\n' \
      "${s%:*}" "${s##*:}"
    printf '                </metatrafficUnicastLocatorList>\n'
    printf '              </RemoteServer>\n'
    id=$((id + 1))
  done
  printf '            </discoveryServersList>\n'
  printf '          </discovery_config>\n'
else
  # A unicast metatraffic locator of its own (any address, the domain's port) replaces the
  # default one and the multicast one.
  printf '          <metatrafficUnicastLocatorList>\n'
  printf '            <locator/>\n'
  printf '          </metatrafficUnicastLocatorList>\n'
  printf '          <initialPeersList>\n'
  for p in "$@"; do
    printf '            <locator><udpv4><address>%s</address></udpv4></locator>\n' "$p"
  done
  printf '          </initialPeersList>\n'
  printf '          <discovery_config>\n'
  lease
  printf '          </discovery_config>\n'
fi
cat <<'EOF'
        </builtin>
        <userTransports>
          <transport_id>mwd_shm</transport_id>
          <transport_id>mwd_udpv4</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

EOF
start="$(grep -n '<!-- mwd/raw_sample:' "$BASE" | head -n 1 | cut -d: -f1)"
[[ -n "$start" ]] || die "$BASE has no endpoint profiles (no '<!-- mwd/raw_sample:' line)"
tail -n +"$start" "$BASE"
