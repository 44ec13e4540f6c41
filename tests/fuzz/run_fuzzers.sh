#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time.
#
# Usage: tests/fuzz/run_fuzzers.sh <build-dir> <seconds-per-target>
#        (0 seconds: run the seed inputs once only, a smoke test)
#
# Targets are the directories under tests/fuzz/corpus/; each target starts from a temporary copy
# of its seed corpus, so the committed corpus never grows. Crash inputs and full logs are kept in
# <build-dir>/fuzz-artifacts/ and <build-dir>/fuzz-logs/. Prints one line per target and exits
# non-zero when any target crashes, times out, leaks, or is missing from the build.
set -uo pipefail

usage() { echo "usage: $0 <build-dir> <seconds-per-target>" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
BUILD_DIR="$1"
SECONDS_PER_TARGET="$2"
[[ -d "$BUILD_DIR" ]] || { echo "run_fuzzers.sh: no build directory '$BUILD_DIR'" >&2; exit 2; }
[[ "$SECONDS_PER_TARGET" =~ ^[0-9]+$ ]] || usage
# libFuzzer reads -max_total_time=0 as "no limit".
if [[ "$SECONDS_PER_TARGET" -eq 0 ]]; then
  LIMIT=(-runs=0)
else
  LIMIT=(-max_total_time="$SECONDS_PER_TARGET")
fi

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ARTIFACTS="$BUILD_DIR/fuzz-artifacts"
LOGS="$BUILD_DIR/fuzz-logs"
mkdir -p "$ARTIFACTS" "$LOGS"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mwd-fuzz.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

# find_target NAME: the fuzz binary in the build tree (bin/ first).
find_target() {
  local name="$1"
  if [[ -x "$BUILD_DIR/bin/$name" ]]; then
    echo "$BUILD_DIR/bin/$name"
  else
    find "$BUILD_DIR" -type f -name "$name" -perm -u+x -print -quit 2>/dev/null
  fi
}

# stat_of LOG KEY: a libFuzzer final statistic (-print_final_stats=1).
stat_of() { sed -n "s/^stat::$2: *//p" "$1" | tail -n 1; }

failed=0
for seeds in "$HERE"/corpus/*/; do
  name="$(basename "$seeds")"
  binary="$(find_target "$name")"
  if [[ -z "$binary" ]]; then
    printf '%-28s MISSING  not built in %s\n' "$name" "$BUILD_DIR"
    failed=1
    continue
  fi
  corpus="$WORK/$name"
  mkdir -p "$corpus"
  cp -R "$seeds". "$corpus/"
  log="$LOGS/$name.log"
  # -timeout: one input running for 10 s is a hang; leak detection stays on (ASan's default).
  "$binary" "$corpus" "${LIMIT[@]}" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$ARTIFACTS/$name-" >"$log" 2>&1
  rc=$?
  runs="$(stat_of "$log" number_of_executed_units)"
  speed="$(stat_of "$log" average_exec_per_sec)"
  rss="$(stat_of "$log" peak_rss_mb)"
  last="$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -n 1)"
  cov="$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")"
  ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
  corp="$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")"
  if [[ $rc -eq 0 ]]; then
    verdict="OK"
  else
    verdict="FAILED"
    failed=1
  fi
  printf '%-28s %-7s budget=%ss runs=%s exec/s=%s cov=%s ft=%s corpus=%s rss=%sMB%s\n' \
    "$name" "$verdict" "$SECONDS_PER_TARGET" "${runs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" \
    "${corp:-?}" "${rss:-?}" "$([[ $rc -ne 0 ]] && echo " exit=$rc log=$log")"
  if [[ $rc -ne 0 ]]; then
    grep -E 'ERROR: |invariant violated|SUMMARY: |Test unit written to|^ *#[0-9]+ 0x' "$log" |
      head -n 16 | sed 's/^/    /'
    # The input itself, so that a failure seen only in a log can be replayed (base64 -d).
    for input in "$ARTIFACTS/$name"-*; do
      [[ -f "$input" && $(stat -c %s "$input") -le 8192 ]] || continue
      echo "    input $(basename "$input") (base64):"
      base64 -w 100 "$input" | sed 's/^/      /'
    done
  fi
done
exit "$failed"
