#!/bin/sh
# Installs the dashboard tests' npm packages (pinned by package-lock.json) into a build
# directory, never into the source tree, with the test scripts beside them so Node resolves
# them. Usage: install.sh SOURCE_DIR BUILD_DIR. Fails with a clear message when node, npm or
# chromium is missing or the registry cannot be reached.
set -eu
src="$1"
dest="$2"
for tool in node npm chromium; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "dashboard tests: $tool not found on PATH; deploy/install-deps.sh installs it" >&2
    exit 1
  fi
done
major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$major" -lt 18 ]; then
  echo "dashboard tests: Node.js $(node --version) is too old; 18 or newer needed" >&2
  exit 1
fi
mkdir -p "$dest"
cp "$src/package.json" "$src/package-lock.json" "$src"/*.mjs "$dest/"
cd "$dest"
# The lock file is checked against node_modules first: an unchanged install is not repeated.
if [ -f node_modules/.package-lock.json ] && cmp -s package-lock.json node_modules/.mwd-installed-lock 2>/dev/null; then
  exit 0
fi
if ! npm ci --prefer-offline --ignore-scripts --no-audit --no-fund; then
  echo "dashboard tests: 'npm ci' failed in $dest (registry unreachable or cache incomplete)" >&2
  exit 1
fi
cp package-lock.json node_modules/.mwd-installed-lock
