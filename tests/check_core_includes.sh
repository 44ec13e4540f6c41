#!/usr/bin/env bash
# The dependency rule at the bottom of the graph, checked on the sources themselves:
#   services/lib/base includes the C++ standard library only;
#   services/lib/core includes base, itself, Eigen and the C++ standard library only.
# A header on the system include path (nlohmann/json.hpp, spdlog/..., a POSIX header) compiles
# in any build, so the core-only build (which has no other mwd library) cannot catch it alone.
#
# Usage: tests/check_core_includes.sh [repository root]   (default: this script's repository)
# Exit 0 when every include is allowed; 1 listing file:line of each one that is not.
set -euo pipefail

ROOT="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"

# The C++17 standard library headers (the C headers in their <cname> form).
STD_HEADERS=" algorithm any array atomic bitset cassert cctype cerrno cfenv cfloat charconv chrono
  cinttypes climits clocale cmath codecvt complex condition_variable csetjmp csignal cstdarg
  cstddef cstdint cstdio cstdlib cstring ctime cuchar cwchar cwctype deque exception execution
  filesystem forward_list fstream functional future initializer_list iomanip ios iosfwd iostream
  istream iterator limits list locale map memory memory_resource mutex new numeric optional
  ostream queue random ratio regex scoped_allocator set shared_mutex sstream stack stdexcept
  streambuf string string_view system_error thread tuple type_traits typeindex typeinfo
  unordered_map unordered_set utility valarray variant vector "
STD_HEADERS="$(echo $STD_HEADERS)"

# check LIBRARY_DIR QUOTED_PREFIXES ANGLE_PREFIXES: prints each forbidden include.
check() {
  local dir="$1" quoted="$2" angle="$3" file line header ok prefix
  while IFS=: read -r file line text; do
    ok=0
    if [[ "$text" =~ \#[[:space:]]*include[[:space:]]*\"([^\"]+)\" ]]; then
      header="${BASH_REMATCH[1]}"
      for prefix in $quoted; do [[ "$header" == "$prefix"* ]] && ok=1; done
    elif [[ "$text" =~ \#[[:space:]]*include[[:space:]]*\<([^\>]+)\> ]]; then
      header="${BASH_REMATCH[1]}"
      [[ " $STD_HEADERS " == *" $header "* ]] && ok=1
      for prefix in $angle; do [[ "$header" == "$prefix"* ]] && ok=1; done
    fi
    if [[ $ok -eq 0 ]]; then
      printf '%s:%s: %s\n' "${file#"$ROOT"/}" "$line" "$(echo "$text" | sed 's/^[[:space:]]*//')"
    fi
  done < <(grep -rnE --include='*.hpp' --include='*.cpp' '^[[:space:]]*#[[:space:]]*include' "$ROOT/$dir" || true)
}

violations="$(check services/lib/base "mwd/base/" ""; check services/lib/core "mwd/base/ mwd/core/" "Eigen/")"
if [[ -n "$violations" ]]; then
  printf 'check_core_includes: the dependency rule is broken (base: the standard library only;\n' >&2
  printf 'core: base, Eigen and the standard library only):\n%s\n' "$violations" >&2
  exit 1
fi
echo "check_core_includes: base and core include only what the rule allows"
