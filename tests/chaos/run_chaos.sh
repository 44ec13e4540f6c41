#!/usr/bin/env bash
# The chaos run as a command: the whole rig at 100 Hz, one service at a time killed with
# SIGKILL at seeded random moments and restarted after 0-3 s, then the invariants checked
# (tests/chaos/test_chaos.cpp; docs/RIG.md, "A process killed without warning").
#
# Usage: tests/chaos/run_chaos.sh [--kills N | --minutes M] [--seed N] [--tools N]
#                                  [--services LIST] [--max-outage-ms MS] [--sample-s S]
#                                  [--qos-file FILE] [--build-dir DIR]
#   --kills N           kills in the run (default 60; the ctest case runs 12)
#   --minutes M         kill for M minutes instead, however many kills that makes (a soak;
#                       tests/chaos/run_soak.sh); the services never killed must not grow
#   --sample-s S        each service's memory and descriptors every S s (default 30), into
#                       resources.csv in the run's directory and one line each on the output
#   --resources FILE    write those samples to FILE instead (kept after the run)
#   --seed N            the random schedule's seed (default 13); the same seed, the same schedule
#   --tools N           simulated tools (default 3)
#   --services LIST     the services killed, comma-separated (default
#                       acquisition,solver,gateway,recorder,rig-depth)
#   --max-outage-ms MS  outages drawn from 0 to MS (default 3000; beyond the guarantee of
#                       docs/RIG.md the run fails and names the lost ranges)
#   --qos-file FILE     the rig's Fast DDS profiles (default deploy/fastdds/mwd_test_loopback.xml,
#                       UDP; deploy/fastdds/mwd_single_host.xml: shared memory)
#   --build-dir D       the configured build directory (default build); builds test_chaos in it
#
# The last line printed is the run's figures; exit status 0 when every invariant held. A failed
# run keeps the services' output in a mwd-rig-* directory under the temporary directory.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
kills=60
seed=13
tools=3
services=acquisition,solver,gateway,recorder,rig-depth
max_outage_ms=3000
minutes=0
sample_s=30
resources=
qos_file=
build_dir=build

die() { printf 'run_chaos.sh: %s\n' "$*" >&2; exit 2; }
number() { [[ "$2" =~ ^[0-9]+$ ]] || die "$1 needs a whole number, not '$2'"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --kills) number "$1" "${2-}"; kills="$2"; shift 2 ;;
    --minutes) number "$1" "${2-}"; minutes="$2"; shift 2 ;;
    --sample-s) number "$1" "${2-}"; sample_s="$2"; shift 2 ;;
    --resources) [[ -n "${2-}" ]] || die "--resources needs a file"; resources="$(realpath -m "$2")"; shift 2 ;;
    --seed) number "$1" "${2-}"; seed="$2"; shift 2 ;;
    --tools) number "$1" "${2-}"; tools="$2"; shift 2 ;;
    --services) [[ -n "${2-}" ]] || die "--services needs a list"; services="$2"; shift 2 ;;
    --max-outage-ms) number "$1" "${2-}"; max_outage_ms="$2"; shift 2 ;;
    --qos-file) [[ -f "${2-}" ]] || die "--qos-file needs a profiles file, not '${2-}'"; qos_file="$(realpath "$2")"; shift 2 ;;
    --build-dir) [[ -n "${2-}" ]] || die "--build-dir needs a directory"; build_dir="$2"; shift 2 ;;
    -h|--help) sed -n '2,26p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1' (see --help)" ;;
  esac
done
[[ $kills -ge 1 ]] || die "--kills must be at least 1"
[[ $tools -ge 1 ]] || die "--tools must be at least 1"
cd "$ROOT"
[[ -f "$build_dir/CMakeCache.txt" ]] || die "$build_dir is not a configured build directory"

cmake --build "$build_dir" --target test_chaos
MWD_CHAOS_KILLS="$kills" MWD_CHAOS_SEED="$seed" MWD_CHAOS_TOOLS="$tools" \
  MWD_CHAOS_SERVICES="$services" MWD_CHAOS_MAX_OUTAGE_MS="$max_outage_ms" \
  MWD_CHAOS_MINUTES="$minutes" MWD_CHAOS_SAMPLE_S="$sample_s" MWD_CHAOS_RESOURCES="$resources" \
  MWD_TEST_QOS_FILE="$qos_file" \
  "$build_dir/tests/test_chaos" --gtest_color=no \
  --gtest_filter=ChaosTest.sigkill_of_any_service_loses_and_duplicates_nothing
