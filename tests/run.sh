#!/usr/bin/env bash
# The project's test command (CI runs it through .ci/run).
#
# Usage: tests/run.sh [ctest arguments...]        e.g. tests/run.sh -L unit
#
# 1. deploy/install-deps.sh                       (skip with MWD_SKIP_DEPS=1)
# 2. configure + build build/      (gcc, RelWithDebInfo, -DMWD_WERROR=ON)
#    then the dependency rule: configure + build + ctest build-core/ (-DMWD_CORE_ONLY=ON: base,
#    core and their tests, Eigen and std only; tests/check_core_includes.sh among them)
# 2b. tests/tidy.sh: clang-tidy on the C++ files changed against main (skip: MWD_SKIP_TIDY=1)
# 3. configure + build build-fuzz/ (clang, libFuzzer targets) and run
#    tests/fuzz/run_fuzzers.sh build-fuzz ${MWD_FUZZ_SECONDS:-30}
# 4. last: ctest --test-dir build --output-on-failure -j2 [arguments...]
#
# A failing build of build/ stops the run at once. A failing fuzz build or fuzz run, or a
# clang-tidy warning, does not stop ctest from running, but fails the run: the exit status is
# ctest's when ctest fails, else the fuzz step's, else tidy's. An already configured build
# directory is reused as it is configured.
#
# Environment:
#   MWD_SKIP_DEPS=1        do not run deploy/install-deps.sh
#   MWD_FUZZ_SECONDS=N     seconds of fuzzing given to run_fuzzers.sh (default 30)
#   MWD_SKIP_TIDY=1        do not run tests/tidy.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

BUILD_DIR=build
FUZZ_DIR=build-fuzz
FUZZ_RUNNER=tests/fuzz/run_fuzzers.sh
FUZZ_SECONDS="${MWD_FUZZ_SECONDS:-30}"
JOBS="$(nproc)"

log() { printf '\n=== run.sh: %s\n' "$*"; }
die() { printf 'run.sh: ERROR: %s\n' "$*" >&2; exit 1; }

[[ "$FUZZ_SECONDS" =~ ^[0-9]+$ ]] || die "MWD_FUZZ_SECONDS must be a whole number of seconds, not '$FUZZ_SECONDS'"

# configure DIR [cmake -D options...]: a fresh DIR is configured with Ninja and the options; an
# already configured DIR is re-run as it is (its generator and cache are kept).
configure() {
  local dir="$1"
  shift
  if [[ -f "$dir/CMakeCache.txt" ]]; then
    log "configure $dir/ (already configured: keeping its cache)"
    cmake -S . -B "$dir"
  else
    log "configure $dir/: $*"
    cmake -S . -B "$dir" -G Ninja "$@"
  fi
}

start_all=$SECONDS

# 1. Dependencies.
if [[ "${MWD_SKIP_DEPS:-0}" == "1" ]]; then
  log "MWD_SKIP_DEPS=1: not installing dependencies"
else
  log "install dependencies"
  bash "$ROOT/deploy/install-deps.sh"
fi

# 2. Main build (gcc). Any failure here ends the run.
configure "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMWD_WERROR=ON
log "build $BUILD_DIR/ (-j$JOBS)"
cmake --build "$BUILD_DIR" -j"$JOBS"

# 2b. The core-only build (small: the core's own sources and tests). Any failure ends the run:
# the core then includes something the dependency rule does not allow.
CORE_DIR=build-core
configure "$CORE_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMWD_WERROR=ON -DMWD_CORE_ONLY=ON
log "build $CORE_DIR/ and run its tests (the dependency rule)"
cmake --build "$CORE_DIR" -j"$JOBS"
ctest --test-dir "$CORE_DIR" --output-on-failure -j2 --no-tests=error
# 2b. clang-tidy on the C++ files changed against main (tests/tidy.sh; nothing on main itself).
# A warning is remembered like a fuzz failure; ctest still runs.
tidy_status=0
if [[ "${MWD_SKIP_TIDY:-0}" == "1" ]]; then
  log "MWD_SKIP_TIDY=1: not running clang-tidy"
else
  log "clang-tidy: tests/tidy.sh (files changed against main)"
  set +e
  MWD_TIDY_BUILD_DIR="$BUILD_DIR" bash tests/tidy.sh
  tidy_status=$?
  set -e
fi

# 3. Fuzzers (clang). A failure is remembered; ctest still runs.
fuzz_status=0
fuzz_what=""
if ! configure "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
       -DMWD_BUILD_FUZZERS=ON -DMWD_BUILD_TESTS=OFF -DMWD_BUILD_BENCHMARKS=OFF \
       -DMWD_BUILD_SERVICES=OFF; then
  fuzz_status=1
  fuzz_what="configuring $FUZZ_DIR/ failed"
elif ! (log "build $FUZZ_DIR/ (-j$JOBS)" && cmake --build "$FUZZ_DIR" -j"$JOBS"); then
  fuzz_status=1
  fuzz_what="building $FUZZ_DIR/ failed"
elif [[ ! -f "$FUZZ_RUNNER" ]]; then
  fuzz_status=1
  fuzz_what="$FUZZ_RUNNER is missing"
else
  log "fuzz: $FUZZ_RUNNER $FUZZ_DIR $FUZZ_SECONDS"
  set +e
  bash "$FUZZ_RUNNER" "$FUZZ_DIR" "$FUZZ_SECONDS" 2>&1 | tee "$FUZZ_DIR/fuzz-summary.txt"
  fuzz_status=${PIPESTATUS[0]}
  set -e
  [[ $fuzz_status -eq 0 ]] || fuzz_what="$FUZZ_RUNNER exited with status $fuzz_status"
fi
if [[ $fuzz_status -eq 0 ]]; then
  log "fuzz: passed"
else
  log "fuzz: FAILED: $fuzz_what (the run will fail; running ctest anyway)"
fi

# 4. Last: ctest, so that the output ends with its summary.
log "ctest --test-dir $BUILD_DIR --output-on-failure -j2 --no-tests=error $* (total so far $((SECONDS - start_all)) s)"
set +e
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2 --no-tests=error "$@"
ctest_status=$?
set -e

if [[ $ctest_status -ne 0 ]]; then
  exit "$ctest_status"
fi
if [[ $fuzz_status -ne 0 ]]; then
  # Again here, where the end of a long log shows it: which target, why, and its input.
  [[ -f "$FUZZ_DIR/fuzz-summary.txt" ]] && cat "$FUZZ_DIR/fuzz-summary.txt" >&2
  printf 'run.sh: FAILED: ctest passed, but fuzzing failed: %s\n' "$fuzz_what" >&2
  exit "$fuzz_status"
fi
if [[ $tidy_status -ne 0 ]]; then
  printf 'run.sh: FAILED: ctest passed, but tests/tidy.sh found warnings (status %s)\n' \
    "$tidy_status" >&2
  exit "$tidy_status"
fi
exit 0
