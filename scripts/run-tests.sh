#!/usr/bin/env bash
# Run each test binary and total the cmocka results; the last line is
# "tests: N passed, N failed" (counted per cmocka test; a binary that
# crashes or exits non-zero without a cmocka summary counts as one failure).
set -uo pipefail
bdir="$1"; shift
pass=0; fail=0; failed=()
export FSA_REPO="$PWD" FSA_BUILD="$PWD/$bdir"
log=$(mktemp); trap 'rm -f "$log"' EXIT
for t in "$@"; do
  echo "== $t"
  "$t" 2>&1 | tee "$log"; rc=${PIPESTATUS[0]}
  p=$(sed -n 's/.*\[  PASSED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -1)
  f=$(sed -n 's/.*\[  FAILED  \] \([0-9]*\) test.*/\1/p' "$log" | tail -1)
  pass=$((pass + ${p:-0})); fail=$((fail + ${f:-0}))
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    [ -z "$f" ] && fail=$((fail + 1))
  fi
done
echo
[ ${#failed[@]} -eq 0 ] || echo "failed binaries: ${failed[*]}"
echo "tests: $pass passed, $fail failed"
[ ${#failed[@]} -eq 0 ]
