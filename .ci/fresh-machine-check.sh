#!/usr/bin/env bash
# Developer tool: prove that the README's two commands work on a fresh Debian 12 machine.
#
# Builds a `debootstrap --variant=minbase bookworm` chroot (or reuses one), copies the repository
# into /root/mwd inside it (and ../shared beside the repository, if there, into /root/shared),
# then runs `./tests/run.sh` and/or `./deploy/demo.sh` there as root, and reports pass/fail and
# the time of every step. Everything it mounts is unmounted on exit. The chroot is kept.
#
# Usage: .ci/fresh-machine-check.sh [options] [DIR]
#        .ci/fresh-machine-check.sh [options] --reuse DIR
# Run .ci/fresh-machine-check.sh --help for the options.
set -euo pipefail

SCRIPT_PATH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SUITE=bookworm
CHROOT_REPO=/root/mwd
CHROOT_SHARED=/root/shared
ORIG_ARGS=("$@")
# shellcheck source=.ci/chroot-lib.sh
source "$ROOT/.ci/chroot-lib.sh"

log() { printf '\n=== fresh-machine-check: %s\n' "$*"; }
warn() { printf 'fresh-machine-check: warning: %s\n' "$*" >&2; }
die() { printf 'fresh-machine-check: ERROR: %s\n' "$*" >&2; exit 1; }

usage() {
  cat <<'USAGE'
Usage: .ci/fresh-machine-check.sh [options] [DIR]
       .ci/fresh-machine-check.sh [options] --reuse DIR

Creates a Debian 12 minbase chroot in DIR (default: a new mktemp directory; DIR must be
empty or absent), or reuses the one in DIR with --reuse, copies the repository's committed
tree (HEAD) to /root/mwd in it and runs the README's commands there as root.

Options:
  --reuse DIR       reuse the chroot made earlier in DIR (no debootstrap)
  --tests           run `cd /root/mwd && ./tests/run.sh`
  --demo            run `cd /root/mwd && ./deploy/demo.sh`      (default: --tests and --demo)
  --deps-only       run only `./deploy/install-deps.sh` and a cmake configure of build/
  --demo-args "A"   arguments for deploy/demo.sh, e.g. --demo-args "--seconds 5"
  --worktree        copy the working tree (tracked and untracked, not ignored files)
                    instead of the committed tree
  --mirror URL      Debian mirror for debootstrap (default: the first bookworm source of
                    this host's apt configuration, else debootstrap's own default)
  -h, --help        this text

Environment variables named MWD_* (MWD_FUZZ_SECONDS, ...) are passed into the chroot, and
CI=true is set there as in CI. Logs: DIR/var/log/mwd-check/. Needs root, mount and chroot;
installs debootstrap on the host with apt-get if missing. The chroot stays for --reuse;
remove it with `rm -rf --one-file-system DIR` once nothing is mounted under it.
USAGE
}

# ---------------------------------------------------------------------------------------------
# Arguments.
chroot_dir=""
reuse=0
run_tests=0
run_demo=0
deps_only=0
worktree=0
mirror=""
demo_args=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --reuse)
      [[ $# -ge 2 ]] || die "--reuse needs a directory"
      reuse=1; chroot_dir="$2"; shift 2 ;;
    --tests) run_tests=1; shift ;;
    --demo) run_demo=1; shift ;;
    --deps-only) deps_only=1; shift ;;
    --demo-args)
      [[ $# -ge 2 ]] || die "--demo-args needs a quoted list of arguments"
      demo_args="$2"; shift 2 ;;
    --worktree) worktree=1; shift ;;
    --mirror)
      [[ $# -ge 2 ]] || die "--mirror needs a URL"
      mirror="$2"; shift 2 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *)
      [[ -z "$chroot_dir" ]] || die "only one chroot directory can be given (see --help)"
      chroot_dir="$1"; shift ;;
  esac
done
if [[ $deps_only -eq 1 && $((run_tests + run_demo)) -gt 0 ]]; then
  die "--deps-only cannot be combined with --tests or --demo"
fi
if [[ $deps_only -eq 0 && $run_tests -eq 0 && $run_demo -eq 0 ]]; then
  run_tests=1
  run_demo=1
fi

if [[ "$(id -u)" -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    echo "fresh-machine-check: not root: re-running with sudo" >&2
    exec sudo --preserve-env bash "$SCRIPT_PATH" "${ORIG_ARGS[@]}"
  fi
  die "must run as root (debootstrap, mount, chroot), and sudo is not available"
fi
for tool in git tar mount umount chroot findmnt; do
  command -v "$tool" >/dev/null 2>&1 || die "'$tool' is needed on the host"
done
git -C "$ROOT" rev-parse --verify -q HEAD >/dev/null || die "$ROOT has no commit to copy"

# ---------------------------------------------------------------------------------------------
# The chroot directory.
if [[ -z "$chroot_dir" ]]; then
  [[ $reuse -eq 0 ]] || die "--reuse needs a directory"
  chroot_dir="$(mktemp -d -t mwd-chroot.XXXXXX)"
  log "no directory given: using $chroot_dir"
fi
mkdir -p "$chroot_dir"
chroot_dir="$(cd "$chroot_dir" && pwd -P)"
[[ "$chroot_dir" != "/" ]] || die "the chroot directory cannot be /"
case "$chroot_dir/" in
  "$ROOT"/*) die "the chroot directory cannot be inside the repository" ;;
esac
OK_MARK="$chroot_dir/.mwd-debootstrap-ok"

# Refuse to run over mounts left by another (or a killed) run.
stale="$(chroot_stale_mounts)"
if [[ -n "$stale" ]]; then
  die "something is still mounted under $chroot_dir (another run, or a killed one?):
$stale
unmount it first, e.g.: findmnt -rn -o TARGET | grep '^$chroot_dir/' | sort -r | xargs -r umount"
fi

if [[ $reuse -eq 1 ]]; then
  [[ -f "$OK_MARK" && -x "$chroot_dir/usr/bin/apt-get" ]] ||
    die "$chroot_dir holds no complete chroot made by this script (run without --reuse to make one)"
elif [[ -n "$(ls -A "$chroot_dir")" ]]; then
  if [[ -f "$OK_MARK" ]]; then
    die "$chroot_dir already holds a chroot: pass --reuse $chroot_dir, or give an empty directory"
  fi
  die "$chroot_dir is not empty (an interrupted debootstrap?): give an empty or new directory"
fi

# ---------------------------------------------------------------------------------------------
# Mounts, and their undoing on exit.
cleanup() {
  local status=$?
  chroot_unmount_all
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# ---------------------------------------------------------------------------------------------
# Steps, each timed.
STEP_NAMES=()
STEP_RESULTS=()
STEP_TIMES=()
record() { STEP_NAMES+=("$1"); STEP_RESULTS+=("$2"); STEP_TIMES+=("$3"); }
report() {
  local i failed=0
  printf '\n=== fresh-machine-check: summary (%s, chroot %s)\n' "$SUITE" "$chroot_dir"
  for i in "${!STEP_NAMES[@]}"; do
    printf '  %-6s %6d s  %s\n' "${STEP_RESULTS[i]}" "${STEP_TIMES[i]}" "${STEP_NAMES[i]}"
    [[ "${STEP_RESULTS[i]}" == PASS ]] || failed=1
  done
  printf '  rerun: %s --reuse %s' "${SCRIPT_PATH#"$ROOT"/}" "$chroot_dir"
  [[ $worktree -eq 0 ]] || printf " --worktree"
  [[ $deps_only -eq 0 ]] || printf " --deps-only"
  [[ $run_tests -eq 0 || $run_demo -eq 1 ]] || printf " --tests"
  [[ $run_demo -eq 0 || $run_tests -eq 1 ]] || printf " --demo"
  printf '\n'
  return "$failed"
}

start_all=$SECONDS

# 1. debootstrap (on the host, installed if missing).
if [[ $reuse -eq 0 ]]; then
  if ! command -v debootstrap >/dev/null 2>&1; then
    log "installing debootstrap on the host"
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap debian-archive-keyring
  fi
  [[ -n "$mirror" ]] || mirror="$(host_mirror || true)"
  log "debootstrap --variant=minbase $SUITE $chroot_dir ${mirror:-(debootstrap default mirror)}"
  t0=$SECONDS
  if debootstrap --variant=minbase "$SUITE" "$chroot_dir" ${mirror:+"$mirror"}; then
    host_apt_sources "$chroot_dir"
    # No service may start inside the chroot while packages install.
    printf '#!/bin/sh\nexit 101\n' >"$chroot_dir/usr/sbin/policy-rc.d"
    chmod 755 "$chroot_dir/usr/sbin/policy-rc.d"
    date -u +%FT%TZ >"$OK_MARK"
    record "debootstrap --variant=minbase $SUITE" PASS $((SECONDS - t0))
  else
    record "debootstrap --variant=minbase $SUITE" FAIL $((SECONDS - t0))
    report || true
    die "debootstrap failed; see above (the partial chroot in $chroot_dir can be deleted)"
  fi
else
  log "reusing the chroot in $chroot_dir (made $(cat "$OK_MARK"))"
fi

# 2. Mounts, name resolution, the repository and shared/.
t0=$SECONDS
chroot_mount_api
cp -L /etc/resolv.conf "$chroot_dir/etc/resolv.conf"
# The host's local certificate authorities (/usr/local/share/ca-certificates, e.g. those of a
# TLS-intercepting proxy), so that HTTPS from the chroot (the npm registry) is trusted as on the
# host. Debian's ca-certificates (installed by install-deps) adds them to the system bundle;
# node reads that bundle through NODE_EXTRA_CA_CERTS.
host_cas=0
if compgen -G "/usr/local/share/ca-certificates/*.crt" >/dev/null; then
  mkdir -p "$chroot_dir/usr/local/share/ca-certificates"
  cp /usr/local/share/ca-certificates/*.crt "$chroot_dir/usr/local/share/ca-certificates/"
  if [[ -x "$chroot_dir/usr/sbin/update-ca-certificates" ]]; then
    chroot "$chroot_dir" /usr/sbin/update-ca-certificates >/dev/null 2>&1 ||
      warn "update-ca-certificates failed in the chroot"
  fi
  host_cas=1
fi

rm -rf "$chroot_dir$CHROOT_REPO"
mkdir -p "$chroot_dir$CHROOT_REPO"
if [[ $worktree -eq 1 ]]; then
  log "copying the working tree of $ROOT to $CHROOT_REPO"
  (cd "$ROOT" && git ls-files -z --cached --others --exclude-standard |
    tar --null --files-from=- --ignore-failed-read --owner=0 --group=0 -cf - 2>/dev/null) |
    tar -xf - -C "$chroot_dir$CHROOT_REPO"
else
  log "copying the committed tree (HEAD $(git -C "$ROOT" rev-parse --short HEAD)) to $CHROOT_REPO"
  if [[ -n "$(git -C "$ROOT" status --porcelain --untracked-files=no)" ]]; then
    warn "the working tree has uncommitted changes; they are NOT copied (use --worktree)"
  fi
  git -C "$ROOT" archive --format=tar HEAD | tar -xf - -C "$chroot_dir$CHROOT_REPO"
fi
rm -rf "$chroot_dir$CHROOT_SHARED"
if [[ -d "$ROOT/../shared" ]]; then
  log "copying $(cd "$ROOT/../shared" && pwd) to $CHROOT_SHARED"
  cp -a "$ROOT/../shared" "$chroot_dir$CHROOT_SHARED"
else
  log "no shared/ beside the repository: tests that need ../shared/refs/mwd will not find it"
fi
record "prepare chroot (mounts, repository copy)" PASS $((SECONDS - t0))

# 3. The commands, inside the chroot, with a clean environment.
LOG_DIR="$chroot_dir/var/log/mwd-check"
mkdir -p "$LOG_DIR"
env_args=(HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
          LANG=C.UTF-8 TERM="${TERM:-dumb}" CI=true)
while IFS='=' read -r name _; do
  [[ "$name" == MWD_* ]] && env_args+=("$name=${!name}")
done < <(env)
[[ $host_cas -eq 1 ]] && env_args+=(NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt)

in_chroot() { # in_chroot NAME COMMAND: run COMMAND with bash in the chroot's repository copy
  local name="$1" cmd="$2" t0 status logfile
  logfile="$LOG_DIR/$(printf '%s' "$name" | tr -c 'A-Za-z0-9' '_').log"
  log "in chroot: cd $CHROOT_REPO && $cmd   (log: $logfile)"
  t0=$SECONDS
  set +e
  chroot "$chroot_dir" /usr/bin/env -i "${env_args[@]}" \
    /bin/bash -c "cd $CHROOT_REPO && $cmd" </dev/null 2>&1 | tee "$logfile"
  status=${PIPESTATUS[0]}
  set -e
  if [[ $status -eq 0 ]]; then
    record "$name" PASS $((SECONDS - t0))
  else
    record "$name (exit $status)" FAIL $((SECONDS - t0))
  fi
}

if [[ $deps_only -eq 1 ]]; then
  in_chroot "./deploy/install-deps.sh" "./deploy/install-deps.sh"
  in_chroot "cmake configure build/" \
    "cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMWD_WERROR=ON"
fi
[[ $run_tests -eq 0 ]] || in_chroot "./tests/run.sh" "./tests/run.sh"
[[ $run_demo -eq 0 ]] || in_chroot "./deploy/demo.sh $demo_args" "./deploy/demo.sh $demo_args"

record "total" "$(report >/dev/null && echo PASS || echo FAIL)" $((SECONDS - start_all))
report
