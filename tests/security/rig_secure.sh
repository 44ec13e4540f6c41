#!/usr/bin/env bash
# deploy/rig.sh --secure: the whole rig (monitor, gateway, solver, rig depth, dashboard,
# acquisition) secured for a few seconds, its PKI made on first use; the monitor decodes frames,
# the log store fills, no service refuses its security files.
#
# Usage: rig_secure.sh SOURCE_DIR BIN_DIR
set -euo pipefail
root="$1"
bin="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() {
  printf 'rig_secure: FAIL: %s\n' "$*" >&2
  for f in "$work"/rig.err "$work"/*.log; do
    [[ -f "$f" ]] && { printf -- '--- %s\n' "${f##*/}" >&2; tail -n 20 "$f" >&2; }
  done
  exit 1
}
# shellcheck source=../support/test_domain.sh
source "$root/tests/support/test_domain.sh"
take_test_domain 100 199 || fail "every test domain id of 100-199 is held by another test"
domain=$test_domain # held until this script and the rig it starts end
status=0
MWD_DASHBOARD_LISTEN=127.0.0.1:0 bash "$root/deploy/rig.sh" --secure --seconds 10 \
  --work-dir "$work" --bin-dir "$bin" --domain-id "$domain" \
  --qos-file "$root/deploy/fastdds/mwd_test_loopback.xml" --csv \
  >"$work/monitor.csv" 2>"$work/rig.err" || status=$?
[[ $status -eq 0 ]] || fail "rig.sh --secure exited $status"
grep -q "making the rig's PKI in $work/security" "$work/rig.err" || fail "no PKI made"
grep -q "secured: identities, governance and permissions from $work/security" "$work/rig.err" ||
  fail "the services were not given the security directory"
if grep -h "exited early\|security:" "$work/rig.err" "$work"/*.log; then
  fail "a service exited early or refused its security files"
fi
frames=$(grep -c '^[0-9]' "$work/monitor.csv" || true)
[[ $frames -ge 20 ]] || fail "the monitor decoded $frames frames (want >= 20)"
logged=$(grep -o 'attitudes_received=[0-9]*' "$work/gateway.log" | tail -n 1 | cut -d= -f2)
[[ -n "$logged" && $logged -ge 20 ]] || fail "the gateway received ${logged:-no} attitudes"
grep -q "log store: tool_id,count.* tool-1,[1-9]" "$work/rig.err" || fail "nothing in the log store"
echo "rig_secure: ok: $frames frames decoded, $logged attitudes at the gateway"
