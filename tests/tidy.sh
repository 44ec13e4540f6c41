#!/usr/bin/env bash
# clang-tidy with the repository's .clang-tidy (naming, bug-prone and performance checks) over
# C++ files, using build/compile_commands.json. Any warning is an error: exit status 1.
#
# Usage: tests/tidy.sh [files...]
#   files given:  those (.cpp files are checked as they are; a header through the .cpp beside it
#                 of the same name, or the first .cpp in the compile database that includes it)
#   no files:     the .cpp and .hpp files changed against main (git merge-base with main, plus
#                 uncommitted changes); none changed: nothing to do, exit 0
#
# Environment:
#   MWD_TIDY_BUILD_DIR=dir   the build directory holding compile_commands.json (default build)
#   MWD_TIDY_BASE=ref        compare against this ref instead of main
#   MWD_TIDY_JOBS=N          files checked at once (default: nproc)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD_DIR="${MWD_TIDY_BUILD_DIR:-build}"
BASE="${MWD_TIDY_BASE:-main}"
JOBS="${MWD_TIDY_JOBS:-$(nproc)}"
DB="$BUILD_DIR/compile_commands.json"

die() { printf 'tidy.sh: ERROR: %s\n' "$*" >&2; exit 2; }

command -v clang-tidy >/dev/null || die "clang-tidy is not installed (deploy/install-deps.sh installs it)"
[[ -f "$DB" ]] || die "$DB is missing: configure $BUILD_DIR first (cmake --preset default)"

if [[ $# -gt 0 ]]; then
  candidates=("$@")
else
  if ! base_commit="$(git merge-base HEAD "$BASE" 2>/dev/null)"; then
    echo "tidy.sh: no '$BASE' to compare with; give files to check"
    exit 0
  fi
  mapfile -t candidates < <(
    { git diff --name-only --diff-filter=d "$base_commit" -- '*.cpp' '*.hpp'
      git ls-files --others --exclude-standard -- '*.cpp' '*.hpp'; } | sort -u)
fi

# The compile database's files, relative to the repository.
mapfile -t compiled < <(python3 - "$DB" "$ROOT" <<'PY'
import json, os, sys
root = os.path.realpath(sys.argv[2])
for entry in json.load(open(sys.argv[1])):
    path = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if path.startswith(root + os.sep):
        print(os.path.relpath(path, root))
PY
)
declare -A in_db=()
for f in "${compiled[@]}"; do in_db["$f"]=1; done

declare -A chosen=()
skipped=()
for f in "${candidates[@]}"; do
  f="${f#./}"
  [[ -f "$f" ]] || continue
  case "$f" in
    *.cpp)
      if [[ -n "${in_db[$f]:-}" ]]; then chosen["$f"]=1; else skipped+=("$f"); fi ;;
    *.hpp)
      beside="${f%.hpp}.cpp"
      if [[ -n "${in_db[$beside]:-}" ]]; then
        chosen["$beside"]=1
      else
        # The first compiled file that includes it by name.
        name="$(basename "$f")"
        user="$(grep -lF "$name\"" "${compiled[@]}" 2>/dev/null | head -n 1 || true)"
        if [[ -n "$user" ]]; then chosen["$user"]=1; else skipped+=("$f"); fi
      fi ;;
  esac
done

for f in "${skipped[@]}"; do
  echo "tidy.sh: $f is not in $DB (not built in this configuration): not checked"
done
if [[ ${#chosen[@]} -eq 0 ]]; then
  echo "tidy.sh: no C++ file to check"
  exit 0
fi

echo "tidy.sh: checking ${#chosen[@]} file(s) with $(clang-tidy --version | grep -o 'version [0-9.]*')"
printf '%s\n' "${!chosen[@]}" | sort |
  xargs -P "$JOBS" -I{} sh -c 'out="$(clang-tidy --quiet -p "$1" "$2" 2>&1)" || { printf "%s\n" "$out"; exit 1; }' _ "$BUILD_DIR" {} &&
  { echo "tidy.sh: no warnings"; exit 0; }
echo "tidy.sh: warnings above (see .clang-tidy)" >&2
exit 1
