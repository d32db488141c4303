#!/usr/bin/env bash
# Run each test binary; print one summary line "N passed, N failed".
set -uo pipefail
bdir="$1"; shift
pass=0; fail=0; failed=()
export FSA_TEST_DATA="$PWD/tests/data" FSA_BUILD="$PWD/$bdir"
for t in "$@"; do
  echo "== $t"
  if "$t"; then pass=$((pass+1)); else fail=$((fail+1)); failed+=("$t"); fi
done
echo
[ $fail -eq 0 ] || echo "failed: ${failed[*]}"
echo "test binaries: $pass passed, $fail failed"
[ $fail -eq 0 ]
