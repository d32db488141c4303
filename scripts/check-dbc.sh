#!/usr/bin/env bash
# ports/can/fsa_cap.dbc against the C codec with canmatrix (Debian's
# python3-canmatrix, a test package of scripts/install-deps.sh), then
# tests/check_dbc.py with Debian's own python3 (not a python3 earlier on
# PATH, which would not see the Debian package). Never skips: fails if
# canmatrix is not installed.
set -euo pipefail
bdir=${1:?usage: scripts/check-dbc.sh BUILD_DIR}
py=/usr/bin/python3
if ! ver=$(dpkg-query -W -f='${Version}' python3-canmatrix 2>/dev/null) || [ -z "$ver" ] ||
    ! "$py" -c "import canmatrix.formats" 2>/dev/null; then
    echo "dbc: python3-canmatrix is not installed (make test-deps)" >&2
    echo "dbc: 0 passed, 1 failed"
    exit 1
fi
export CANMATRIX_VERSION=$ver
echo "== dbc: ports/can/fsa_cap.dbc with canmatrix $ver (python3-canmatrix)"
"$py" - <<'PY'
import logging
logging.getLogger("canmatrix").setLevel(logging.ERROR)
import canmatrix.formats
db = canmatrix.formats.loadp_flat("ports/can/fsa_cap.dbc")
for f in db.frames:
    print("%s: ID 0x%X%s, %d bytes, every %d ms, from %s" % (
        f.name, f.arbitration_id.id, " (extended)" if f.arbitration_id.extended else "",
        f.size, f.cycle_time, ", ".join(f.transmitters)))
    for s in sorted(f.signals, key=lambda s: s.start_bit):
        print("  %-13s bit %2d, %2d bits, %s, scale %s, [%s, %s] %s" % (
            s.name, s.start_bit, s.size, "signed" if s.is_signed else "unsigned",
            s.factor, s.min, s.max, s.unit))
PY
"$py" tests/check_dbc.py "$bdir"
