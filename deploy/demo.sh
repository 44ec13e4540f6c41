#!/usr/bin/env bash
# The project's demo: install dependencies, build, run the main job.
#
# Usage: deploy/demo.sh [--help] [--seconds N] [other arguments of deploy/rig.sh...]
#
# The main job is the whole rig on the simulated tool (deploy/rig.sh): acquisition, solver and
# gateway as separate processes, the serial line on a pseudo-terminal read by mwd-monitor, the
# log store in build/rig/mwd-log.sqlite. Every argument but --help is passed to deploy/rig.sh.
#
# Environment:
#   MWD_SKIP_DEPS=1   do not run deploy/install-deps.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="$ROOT/build"

log() { printf '\n=== demo.sh: %s\n' "$*"; }
die() { printf 'demo.sh: ERROR: %s\n' "$*" >&2; exit 1; }

usage() {
  cat <<'USAGE'
Usage: deploy/demo.sh [--help] [--seconds N] [arguments of the main job...]

Installs the Debian packages (deploy/install-deps.sh), configures build/ (Ninja,
RelWithDebInfo, warnings as errors: as tests/run.sh does), builds the target mwd-rig
(every executable of the rig) and runs the main job: the whole rig on the simulated tool
(deploy/rig.sh), showing live inclination, azimuth and toolface as the legacy surface
equipment decodes them from the serial line. Ctrl-C stops it cleanly.

  --seconds N   stop after N seconds (default: run until Ctrl-C)
  --secure      the rig secured: DDS Security with a PKI made on first use (docs/SECURITY.md)
  --help        this text (deploy/rig.sh --help lists the other options)

All arguments except --help are passed to deploy/rig.sh unchanged.
Environment: MWD_SKIP_DEPS=1 skips the package installation.
USAGE
}

# Check the arguments before the (slow) install and build.
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[i]}" in
    -h | --help)
      usage
      exit 0
      ;;
    --seconds)
      next="${args[i + 1]:-}"
      [[ "$next" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--seconds needs a number of seconds (got '${next}'); see --help"
      i=$((i + 1))
      ;;
    --seconds=*)
      [[ "${args[i]#--seconds=}" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--seconds needs a number of seconds (got '${args[i]}'); see --help"
      ;;
  esac
done

# ---------------------------------------------------------------------------------------------
# The main job. The build target mwd-rig builds every executable deploy/rig.sh runs (one list,
# MWD_RIG_EXECUTABLES in cmake/MwdRig.cmake, which rig.sh checks); run_main_job runs it with the
# script's arguments (deploy/rig.sh starts the services and stops them on exit).
# ---------------------------------------------------------------------------------------------
MAIN_JOB_TARGETS=(mwd-rig)

run_main_job() {
  log "main job: deploy/rig.sh $*"
  exec bash "$ROOT/deploy/rig.sh" --bin-dir "$BUILD_DIR/bin" "$@"
}

# ---------------------------------------------------------------------------------------------
cd "$ROOT"

if [[ "${MWD_SKIP_DEPS:-0}" == "1" ]]; then
  log "MWD_SKIP_DEPS=1: not installing dependencies"
else
  log "install dependencies"
  bash "$ROOT/deploy/install-deps.sh"
fi

if [[ -f "$BUILD_DIR/CMakeCache.txt" ]]; then
  log "configure build/ (already configured: keeping its cache)"
  cmake -S . -B "$BUILD_DIR"
else
  # The options of tests/run.sh, so that the test command goes on with this build directory.
  log "configure build/"
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMWD_WERROR=ON
fi

log "build build/: ${MAIN_JOB_TARGETS[*]} (-j$(nproc))"
cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${MAIN_JOB_TARGETS[@]}"

run_main_job "$@"
