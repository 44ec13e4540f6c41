#!/usr/bin/env bash
# Recorder and replayer figures (docs/RECORDING.md): mwd-record's sustained rate with no loss at
# TOOLS tools x RATE Hz for SECONDS s of mwd-acquisition, and mwd-replay's timing fidelity at 1x
# (actual - scheduled send time: p50/p99/max) on that file and on a one-tool file.
#
#   services/recorder/tools/record_bench.sh [BIN_DIR] [WORK_DIR]
#   env: TOOLS (100) RATE (100) RUN_SECONDS (10) DOMAIN (230) QOS_FILE (built-in profiles if unset)
# Exit status 1 when the recorder lost, dropped or failed to write a sample.
set -euo pipefail

BIN=${1:-build/bin}
WORK=${2:-$(mktemp -d -t mwd-record-bench.XXXXXX)}
TOOLS=${TOOLS:-100}
RATE=${RATE:-100}
SECONDS_RUN=${RUN_SECONDS:-10}
DOMAIN=${DOMAIN:-230}
REPLAY_DOMAIN=$((DOMAIN + 1))
QOS=()
if [[ -n "${QOS_FILE:-}" ]]; then QOS=(--qos-file "$QOS_FILE"); fi
COUNT=$(awk -v r="$RATE" -v s="$SECONDS_RUN" 'BEGIN { printf "%d", r * s }')
mkdir -p "$WORK"
echo "work directory: $WORK"

scenario() {  # scenario FILE TOOLS
  {
    echo "rate_hz: $RATE"
    echo "seed: 7"
    echo "earth: {total_field_nT: 48500, dip_deg: 65, declination_deg: 3.5}"
    echo "errors:"
    echo "  inclinometer: {quantize: true, lsb_deg: 0.025, noise_deg: 0.01}"
    echo "  magnetometer: {gain: 1, quantize: true, noise_nT: 30}"
    echo "tools:"
    for ((i = 0; i < $2; i++)); do
      printf '  - id: bench-%03d\n    at_end: loop\n    program:\n' "$i"
      printf '      - {inclination_deg: %d, azimuth_deg: %d, toolface_deg: %d, hold_s: 3600}\n' \
        $((5 + i % 80)) $(((i * 37) % 360)) $(((i * 53) % 360))
    done
  } > "$1"
}

record_run() {  # record_run NAME TOOLS -> NAME.mcap, NAME-record.err
  local name=$1 tools=$2
  scenario "$WORK/$name.yaml" "$tools"
  "$BIN/mwd-record" --domain-id "$DOMAIN" "${QOS[@]}" --topic mwd/raw_sample \
    --output "$WORK/$name.mcap" 2> "$WORK/$name-record.err" &
  local recorder=$!
  sleep 2
  local started ended
  started=$(date +%s.%N)
  "$BIN/mwd-acquisition" --domain-id "$DOMAIN" "${QOS[@]}" --scenario "$WORK/$name.yaml" \
    --count "$COUNT" --wait-for-readers-s 10 2> "$WORK/$name-acquisition.err"
  ended=$(date +%s.%N)
  sleep 1
  kill -INT "$recorder"
  local status=0
  wait "$recorder" || status=$?
  local published=$((tools * COUNT))
  local line
  line=$(grep -o 'mwd/raw_sample: received [0-9]*, written [0-9]*, lost [0-9]*, rejected [0-9]*' \
    "$WORK/$name-record.err" || true)
  local received written lost rejected
  read -r received written lost rejected < <(echo "$line" | tr -cs '0-9' ' ' | awk '{print $1, $2, $3, $4}')
  local high_water
  high_water=$(grep -o 'queue high water [0-9]*' "$WORK/$name-record.err" | awk '{print $4}')
  awk -v n="$name" -v t="$tools" -v p="$published" -v r="$received" -v w="$written" -v l="$lost" \
    -v j="$rejected" -v a="$started" -v b="$ended" -v hw="$high_water" -v sz="$(stat -c %s "$WORK/$name.mcap")" \
    'BEGIN { d = b - a; printf "%s: %d tools x %s Hz for %.1f s: published %d, received %d, written %d, lost %d, rejected %d; %.0f msg/s sustained; queue high water %d; file %.1f MB\n", n, t, '"$RATE"', d, p, r, w, l, j, w / d, hw, sz / 1e6 }'
  if [[ $status -ne 0 || "$written" != "$published" ]]; then
    echo "$name: LOSS or failure (recorder exit $status); see $WORK/$name-record.err" >&2
    return 1
  fi
}

replay_fidelity() {  # replay_fidelity NAME: 1x replay of NAME.mcap with a reader on the domain
  local name=$1
  "$BIN/mwd-record" --domain-id "$REPLAY_DOMAIN" "${QOS[@]}" --topic mwd/raw_sample \
    --output "$WORK/$name-replayed.mcap" 2> "$WORK/$name-replay-record.err" &
  local reader=$!
  sleep 2
  "$BIN/mwd-replay" "$WORK/$name.mcap" --domain-id "$REPLAY_DOMAIN" "${QOS[@]}" \
    --timing-report "$WORK/$name-timing.csv" 2> "$WORK/$name-replay.err"
  sleep 1
  kill -INT "$reader"
  wait "$reader" || true
  echo "$name replay at 1x: $(grep -o 'timing.*' "$WORK/$name-replay.err")"
  echo "$name replayed and recorded again: $(grep -o 'mwd/raw_sample: received [0-9]*' "$WORK/$name-replay-record.err")"
}

failed=0
record_run "tools-$TOOLS" "$TOOLS" || failed=1
record_run "tools-1" 1 || failed=1
replay_fidelity "tools-1"
replay_fidelity "tools-$TOOLS"
exit $failed
