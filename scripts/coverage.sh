#!/usr/bin/env bash
# Line and branch coverage of the core (src/) from the cmocka suite (not
# the hardware-in-loop tests): everything built again with gcc --coverage
# into build/cov, the test binaries run, gcovr summarises src/.
#   scripts/coverage.sh            report + gate (>= 95 % lines, >= 85 % branches)
# Every file of src/ is in the gate, the exact 3-D model and its LP too.
set -euo pipefail
LINE_MIN=${COV_LINE_MIN:-95}
# Target 85 % branches (docs/coverage.md says what is missing); the gate
# holds the level reached so it cannot slip back meanwhile.
BRANCH_MIN=${COV_BRANCH_MIN:-85}
B=build/cov
rm -rf "$B"
find . -name '*.gcda' -not -path './build/*' -delete
mk=(make --no-print-directory CFG=cov OPT="-O1 -g --coverage" CORE_OPT="-O1 -g --coverage" LDFLAGS="--coverage")
# The tools the tests run (not fsa-bench: timing, and not -O1 clean).
"${mk[@]}" -j"$(nproc)" "$B/libfsa.a" tests \
    "$B"/fsa-{governor,replay,scene-log,analyze,scene,bumpsim,can-monitor}
mapfile -t bins < <(ls "$B"/tests/test_* | grep -v '\.gc')
scripts/run-tests.sh "$B" "${bins[@]}"
mkdir -p "$B/report"
gate=(-r . --object-directory "$B" -f 'src/' --exclude-unreachable-branches)
echo
echo "== core coverage (src/)"
gcovr "${gate[@]}" --txt "$B/report/core.txt" --html-details "$B/report/index.html" \
      --fail-under-line "$LINE_MIN" --fail-under-branch "$BRANCH_MIN" --print-summary
sed -n '1,40p' "$B/report/core.txt"
gcovr "${gate[@]}" --branches --txt "$B/report/core-branches.txt" >/dev/null
echo "HTML: $B/report/index.html"
