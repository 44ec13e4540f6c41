#!/usr/bin/env bash
# The soak: the whole rig with 10 tools at 100 Hz for an hour while the chaos driver kills the
# services around the solver and the gateway (acquisition, recorder, rig depth) with SIGKILL and
# restarts them. The solver and the gateway live the whole run, seeing their peers die and
# come back; their memory and descriptors are sampled every 30 s and must not grow after the
# warm-up. At the end the chaos invariants are checked as in tests/chaos/run_chaos.sh (nothing
# lost or duplicated in the log store, stations once, recordings valid, the line resumed).
#
# Usage: tests/chaos/run_soak.sh [--minutes M] [--tools N] [--resources FILE] [any option of
#                                 run_chaos.sh]
#   --minutes M       how long the kills go on (default 60)
#   --tools N         simulated tools (default 10)
#   --resources FILE  the samples as CSV (default soak-resources.csv in the current directory)
# Later options override these; --services solver,gateway,... kills those too (then no
# service lives the whole run and only the figures per generation are reported).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
case "${1-}" in -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
exec "$here/run_chaos.sh" --minutes 60 --tools 10 --services acquisition,recorder,rig-depth \
  --resources soak-resources.csv "$@"
