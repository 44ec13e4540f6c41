#!/usr/bin/env bash
# Reads what tests/vm/run-vm.sh left in OUT_DIR, for ctest.
#
#   check-result.sh case OUT_DIR Suite.Case   passes when results.txt says "PASS Suite.Case";
#                                             otherwise prints the case's console section
#   check-result.sh count OUT_DIR N           passes when the guest ran N cases (the gtest
#                                             summary) and results.txt has a line for each
set -euo pipefail

mode="${1:-}"
out_dir="${2:-}"
[[ -n "$mode" && -n "$out_dir" && -n "${3:-}" ]] || {
  echo "usage: $0 case OUT_DIR Suite.Case | count OUT_DIR N" >&2
  exit 2
}
results="$out_dir/results.txt"
if [[ ! -f "$results" ]]; then
  echo "no $results: the VM run (vm.boot) did not finish; see $out_dir/run.log" >&2
  exit 1
fi

case "$mode" in
  case)
    name="$3"
    verdict="$(awk -v n="$name" '$2 == n { print $1 }' "$results" | tail -n 1)"
    if [[ "$verdict" == PASS ]]; then
      echo "PASS $name (in the VM)"
      exit 0
    fi
    if [[ -z "$verdict" ]]; then
      echo "FAIL $name: not run in the VM (not in $results; was the case list stale, or a --gtest_filter given?)" >&2
    else
      echo "$verdict $name (in the VM); its console section:" >&2
      cat "$out_dir/cases/$name.log" >&2 2> /dev/null || echo "(no section: $out_dir/cases/$name.log)" >&2
    fi
    exit 1
    ;;
  count)
    expected="$3"
    reported="$(grep -c . "$results" || true)"
    ran="$(sed -n 's/^\[==========\] \([0-9]*\) tests\{0,1\} from .* ran.*/\1/p' "$out_dir/summary.txt" 2> /dev/null | head -n 1)"
    echo "registered $expected, gtest ran ${ran:-?}, results.txt has $reported"
    [[ "$ran" == "$expected" && "$reported" == "$expected" ]] || {
      echo "FAIL: the number of cases registered with ctest differs from the number the VM ran or reported" >&2
      exit 1
    }
    ;;
  *)
    echo "unknown mode '$mode'" >&2
    exit 2
    ;;
esac
