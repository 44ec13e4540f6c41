#!/usr/bin/env bash
# The dashboard under load (docs/DASHBOARD.md, "Load"): 100 simulated tools at 100 Hz through
# the real acquisition and solver into mwd-dashboard, then 20 page clients, then 20 page clients
# and 2 Foxglove clients on the full-rate attitude stream. The dashboard's CPU (user + system,
# from /proc) is measured in each phase; the first phase (no client) is the baseline, and each
# phase is reported beside it as a ratio. Not a test: a documented command.
#
# Usage: tests/dashboard/bench_load.sh [BUILD_DIR] [SECONDS_PER_PHASE]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
phase_s="${2:-20}"
bin="$build/bin"
node_dir="$build/tests/dashboard-node"
work="$(mktemp -d)"
domain=$((150 + $$ % 50))
port=$((20000 + $$ % 20000))
qos="${MWD_BENCH_QOS:-$root/deploy/fastdds/mwd_single_host.xml}"
sh "$root/tests/dashboard/install.sh" "$root/tests/dashboard" "$node_dir" >/dev/null

{
  echo "rate_hz: 100"
  echo "seed: 5"
  echo "earth: {total_field_nT: 50000, dip_deg: 60, declination_deg: 2}"
  echo "tools:"
  for i in $(seq 1 100); do
    echo "  - id: tool-$i"
    echo "    at_end: loop"
    echo "    program:"
    echo "      - spin: {inclination_deg: $((5 + i % 80)), azimuth_deg: $((i * 7 % 360)), toolface_from_deg: 0, toolface_to_deg: 360, rate_deg_s: 30}"
  done
} >"$work/scenario.yaml"

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
bus=(--domain-id "$domain" --qos-file "$qos")
"$bin/mwd-dashboard" "${bus[@]}" --listen "127.0.0.1:$port" --log-level warn >"$work/dashboard.out" 2>&1 &
dashboard=$!; pids+=($dashboard)
"$bin/mwd-solver" "${bus[@]}" --log-level warn 2>"$work/solver.err" &
pids+=($!)
sleep 2
"$bin/mwd-acquisition" "${bus[@]}" --scenario "$work/scenario.yaml" --wait-for-readers-s 10 \
  --log-level warn 2>"$work/acquisition.err" &
pids+=($!)
sleep 5  # discovery, the first samples

cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
hz=$(getconf CLK_TCK)
stats() { node -e "fetch('http://127.0.0.1:$port/api/stats').then(r=>r.json()).then(j=>console.log(JSON.stringify(j)))"; }
measure() {  # measure LABEL PAGES FOXGLOVE
  local before after clients="{}"
  local b0; b0="$(stats)"
  before=$(cpu_ticks "$dashboard")
  if [[ "$2" -gt 0 || "$3" -gt 0 ]]; then
    clients="$(node "$node_dir/bench_clients.mjs" "127.0.0.1:$port" "$2" "$3" "$phase_s")"
  else
    sleep "$phase_s"
  fi
  after=$(cpu_ticks "$dashboard")
  local cpu; cpu=$(awk -v t=$((after - before)) -v hz="$hz" -v s="$phase_s" 'BEGIN { printf "%.1f", 100 * t / hz / s }')
  printf '%s\t%s\t%s\t%s\t%s\n' "$1" "$cpu" "$b0" "$(stats)" "$clients"
}
echo "phase	dashboard_cpu_percent	stats_before	stats_after	clients"
measure "no client (baseline)" 0 0
measure "20 page clients" 20 0
measure "20 page + 2 Foxglove (attitude cdr, full rate)" 20 2
