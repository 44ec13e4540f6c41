#!/usr/bin/env bash
# The project's demo: install dependencies, build, run the main job.
#
# Usage: deploy/demo.sh [--help] [--seconds N] [other arguments of the main job...]
#
# Now the main job is the virtual turntable, build/bin/mwd-turntable, which prints an accuracy
# table; every argument but --help is passed to it unchanged (--seconds N among them).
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

Installs the Debian packages (deploy/install-deps.sh), configures and builds build/
(Ninja, RelWithDebInfo) and runs the main job: now the virtual turntable
build/bin/mwd-turntable, which prints an accuracy table.

  --seconds N   passed to the main job (how long it runs)
  --help        this text (build/bin/mwd-turntable --help lists the job's own options)

All arguments except --help are passed to the main job unchanged.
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
# The main job. MAIN_JOB_TARGETS are the build targets it needs; run_main_job runs it with the
# script's arguments. Later this starts several services (and stops them on exit).
# ---------------------------------------------------------------------------------------------
MAIN_JOB_TARGETS=(mwd-turntable)

run_main_job() {
  local turntable="$BUILD_DIR/bin/mwd-turntable"
  [[ -x "$turntable" ]] || die "$turntable was not built"
  # The turntable report is finite: --seconds N (the services' run time) does not apply to it.
  local job_args=() i
  for ((i = 1; i <= $#; i++)); do
    case "${!i}" in
      --seconds) i=$((i + 1)) ;;
      --seconds=*) ;;
      *) job_args+=("${!i}") ;;
    esac
  done
  log "main job: ${turntable#"$ROOT"/} ${job_args[*]:-}"
  "$turntable" "${job_args[@]}"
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
  log "configure build/"
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi

log "build build/: ${MAIN_JOB_TARGETS[*]} (-j$(nproc))"
cmake --build "$BUILD_DIR" -j"$(nproc)" --target "${MAIN_JOB_TARGETS[@]}"

run_main_job "$@"
