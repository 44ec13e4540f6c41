#!/usr/bin/env bash
# Install every Debian 12 (bookworm) package that building, testing and running the project needs.
#
# Usage: deploy/install-deps.sh
#
# Idempotent: when every package is already installed it does nothing (no apt-get update either).
# Otherwise it runs `apt-get update` (skipped when this script already ran it less than an hour ago
# and every package has an install candidate) and then installs the missing packages with
# `apt-get install -y --no-install-recommends`.
# Needs root; re-executes itself with sudo when that is available.
#
# Environment:
#   MWD_DEPS_FORCE=1        run apt-get update and apt-get install even if everything is installed
#   MWD_APT_MAX_AGE_MIN=N   minutes an earlier apt-get update of this script stays fresh (default 60)
set -euo pipefail

SCRIPT_PATH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"

log() { printf 'install-deps: %s\n' "$*"; }
die() { printf 'install-deps: ERROR: %s\n' "$*" >&2; exit 1; }

# ---------------------------------------------------------------------------------------------
# The packages, in one place. Debian 12 (bookworm) names; all from Debian's main archive.
# ---------------------------------------------------------------------------------------------
PACKAGES=(
  # toolchain and build tools
  build-essential        # g++, make, libc headers
  cmake                  # 3.25 in bookworm; the project needs >= 3.22
  ninja-build            # the generator every script uses (-G Ninja)
  pkg-config
  git                    # tests/tools may ask git for the revision; fresh-machine check uses it
  ca-certificates
  # clang for the libFuzzer targets (build-fuzz/) and the sanitizer runtimes
  clang                  # clang 14
  libclang-rt-14-dev     # libFuzzer, ASan, UBSan, LSan runtimes for clang 14
  clang-format           # formatting check (.clang-format)
  clang-tidy             # naming and bug-prone checks (.clang-tidy, tests/tidy.sh)
  # libraries
  libeigen3-dev          # core math
  nlohmann-json3-dev     # JSON output/config of the tools
  libcli11-dev           # command-line parsing of the tools
  libspdlog-dev          # logging of the services (core never logs)
  libyaml-cpp-dev        # service configuration files
  sqlite3                # log store: command-line client for inspection
  libsqlite3-dev         # log store
  # tests and benchmarks
  libgtest-dev
  libgmock-dev
  libbenchmark-dev
  libgeographiclib-dev   # tests: GeographicLib's MagneticModel, an independent WMM evaluation
  # the rig: Fast DDS 2.9 and its IDL generator (fastddsgen, a Java program)
  libfastrtps-dev
  libfastcdr-dev
  fastddsgen
  fastdds-tools          # fast-discovery-server: the discovery servers of a rig over hosts
  # DDS Security: the PKI script (deploy/security/mwd-pki) and the services' check of its files
  openssl
  libssl-dev
  # recording: MCAP chunk compression
  libzstd-dev
  liblz4-dev
  # SocketCAN tests: Debian's kernel booted in QEMU with vcan (tests/vm/), can-utils in the guest
  qemu-system-x86
  busybox-static
  can-utils
  iproute2               # ip link add ... type vcan, in the guest; ip netns for tests/hosts/
  nftables               # tests/hosts/: random loss on a host link (nft numgen random drop)
  cpio                   # the guest's initramfs
  # survey plots: SVG to PNG (mwd-survey plot)
  librsvg2-bin
  # the Debian package and its test (deploy/package/, ctest -L package)
  dpkg-dev               # dpkg-shlibdeps: the package's Depends from the libraries it links
  systemd                # systemd-analyze verify of the units in deploy/systemd/
  # the dashboard (surface/dashboard/): WebSocket server on standalone asio; its page tested in a
  # real browser (headless Chromium driven by puppeteer-core, tests/dashboard/)
  libwebsocketpp-dev
  libasio-dev
  chromium
  # Deliberately absent: python3 (no test or script of the project may need it).
)

# ---------------------------------------------------------------------------------------------
if [[ "$(id -u)" -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    log "not root: re-running with sudo"
    exec sudo --preserve-env=MWD_DEPS_FORCE,MWD_APT_MAX_AGE_MIN bash "$SCRIPT_PATH" "$@"
  fi
  die "must run as root (apt-get install), and sudo is not available; run it as root"
fi

command -v apt-get >/dev/null 2>&1 || die "apt-get not found: this script is for Debian 12 (bookworm)"
if [[ -r /etc/os-release ]]; then
  # shellcheck disable=SC1091
  os_codename="$(. /etc/os-release && printf '%s' "${VERSION_CODENAME:-unknown}")"
  if [[ "$os_codename" != "bookworm" ]]; then
    log "warning: this is '${os_codename}', not Debian 12 (bookworm); package names may differ"
  fi
fi

export DEBIAN_FRONTEND=noninteractive
# Wait for a dpkg lock held by another apt (e.g. unattended-upgrades on a fresh machine).
APT_OPTS=(-o DPkg::Lock::Timeout=600)

# Which packages are not installed yet?
is_installed() {
  [[ "$(dpkg-query -W -f='${db:Status-Abbrev}' "$1" 2>/dev/null || true)" == "ii"* ]]
}
missing=()
for pkg in "${PACKAGES[@]}"; do
  is_installed "$pkg" || missing+=("$pkg")
done

# Node.js and npm run the MCAP interop test (an independent reader from the npm registry). A
# machine that already has them (from any source) keeps its own; otherwise Debian's.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  for pkg in nodejs npm; do
    PACKAGES+=("$pkg")
    is_installed "$pkg" || missing+=("$pkg")
  done
fi

log "${#PACKAGES[@]} packages required: ${PACKAGES[*]}"
if [[ ${#missing[@]} -eq 0 && "${MWD_DEPS_FORCE:-0}" != "1" ]]; then
  log "all ${#PACKAGES[@]} packages are already installed; nothing to do"
  exit 0
fi
if [[ ${#missing[@]} -gt 0 ]]; then
  log "${#missing[@]} to install: ${missing[*]}"
else
  log "MWD_DEPS_FORCE=1: updating and re-checking all packages"
fi

# apt-get update, unless this script ran it recently and apt knows every package.
STAMP=/var/lib/apt/periodic/mwd-install-deps-update-stamp
max_age_min="${MWD_APT_MAX_AGE_MIN:-60}"
[[ "$max_age_min" =~ ^[0-9]+$ ]] || die "MWD_APT_MAX_AGE_MIN must be a number of minutes, not '$max_age_min'"
need_update=1
if [[ "${MWD_DEPS_FORCE:-0}" != "1" && -f "$STAMP" && -n "$(find "$STAMP" -mmin "-$max_age_min" 2>/dev/null)" ]]; then
  need_update=0
  for pkg in "${PACKAGES[@]}"; do
    candidate="$(apt-cache policy "$pkg" 2>/dev/null | awk '/Candidate:/ {print $2; exit}')"
    if [[ -z "$candidate" || "$candidate" == "(none)" ]]; then
      need_update=1
      break
    fi
  done
fi
if [[ $need_update -eq 1 ]]; then
  log "apt-get update"
  apt-get "${APT_OPTS[@]}" update || die "apt-get update failed (is Debian's package archive reachable? see above)"
  mkdir -p "$(dirname "$STAMP")"
  touch "$STAMP"
else
  log "apt-get update skipped: it ran less than ${max_age_min} min ago"
fi

to_install=("${missing[@]}")
[[ "${MWD_DEPS_FORCE:-0}" == "1" ]] && to_install=("${PACKAGES[@]}")
log "apt-get install -y --no-install-recommends ${to_install[*]}"
if ! apt-get "${APT_OPTS[@]}" install -y --no-install-recommends "${to_install[@]}"; then
  die "apt-get install failed; the packages asked for were: ${to_install[*]}"
fi

# Check the result, so that a silently skipped package cannot pass.
still_missing=()
for pkg in "${PACKAGES[@]}"; do
  is_installed "$pkg" || still_missing+=("$pkg")
done
[[ ${#still_missing[@]} -eq 0 ]] || die "still not installed after apt-get: ${still_missing[*]}"
log "done: all ${#PACKAGES[@]} packages are installed"
