#!/usr/bin/env bash
# make test, after the build: the cmocka suites, the DBC check and the
# hardware-in-loop tests, then one closing line totalling all three:
#   all: N passed, N failed
# Usage: scripts/test-all.sh BUILD_DIR MAKE TEST_BINARY...
set -uo pipefail
B="$1"; MAKECMD="$2"; shift 2
scripts/run-tests.sh "$B" "$@" 2>&1 | tee "$B/unit.log"; rc_unit=${PIPESTATUS[0]}
$MAKECMD --no-print-directory dbc-check 2>&1 | tee "$B/dbc.log"; rc_dbc=${PIPESTATUS[0]}
$MAKECMD --no-print-directory hil 2>&1 | tee "$B/hil.log"; rc_hil=${PIPESTATUS[0]}
# "WORD: P passed, F failed" of a log; "0 1" (one failure) if it has none.
counts() {
  local c
  c=$(sed -n "s/^$2: \([0-9][0-9]*\) passed, \([0-9][0-9]*\) failed.*/\1 \2/p" "$1" | tail -1)
  echo "${c:-0 1}"
}
read -r up uf <<<"$(counts "$B/unit.log" tests)"
read -r dp df <<<"$(counts "$B/dbc.log" dbc)"
read -r hp hf <<<"$(counts "$B/hil.log" hil)"
echo
echo "unit $up/$uf, dbc $dp/$df, hardware-in-loop $hp/$hf (passed/failed)"
echo "all: $((up + dp + hp)) passed, $((uf + df + hf)) failed"
[ "$rc_unit" -eq 0 ] && [ "$rc_dbc" -eq 0 ] && [ "$rc_hil" -eq 0 ] && [ $((uf + df + hf)) -eq 0 ]
