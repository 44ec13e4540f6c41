#!/bin/sh
# Installs the interop test's npm packages (pinned by package-lock.json) into a build directory,
# never into the source tree, and puts the check script beside them so Node resolves them.
# Usage: install.sh SOURCE_DIR BUILD_DIR. Fails with a clear message when node or npm is missing
# or the registry cannot be reached.
set -eu
src="$1"
dest="$2"
if ! command -v node >/dev/null 2>&1; then
  echo "mcap interop: node not found on PATH; install Node.js 20 (Debian: nodejs) to run this test" >&2
  exit 1
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "mcap interop: npm not found on PATH; install npm to run this test" >&2
  exit 1
fi
major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$major" -lt 18 ]; then
  echo "mcap interop: Node.js $(node --version) is too old; 18 or newer (20 recommended) needed" >&2
  exit 1
fi
mkdir -p "$dest"
cp "$src/package.json" "$src/package-lock.json" "$src/check_with_mcap_core.mjs" "$dest/"
cd "$dest"
if ! npm ci --prefer-offline --ignore-scripts --no-audit --no-fund; then
  echo "mcap interop: 'npm ci' failed in $dest (registry unreachable or cache incomplete)" >&2
  exit 1
fi
