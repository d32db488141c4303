#!/usr/bin/env bash
# ports/can/fsa_cap.dbc against the C codec with cantools (PyPI; Debian has
# no package of it): a venv in BUILD_DIR/venv-dbc from Debian's python3,
# cantools pinned, then tests/check_dbc.py. Never skips: fails if cantools
# cannot be installed.
set -euo pipefail
bdir=${1:?usage: scripts/check-dbc.sh BUILD_DIR}
CANTOOLS_VERSION=45.1.0
venv="$(dirname "$bdir")/venv-dbc" # shared by build/rel and build/san
py=/usr/bin/python3
if ! "$venv/bin/python" -c "import cantools, sys; sys.exit(cantools.__version__ != '$CANTOOLS_VERSION')" 2>/dev/null; then
    rm -rf "$venv"
    "$py" -m venv "$venv"
    "$venv/bin/pip" install --quiet --disable-pip-version-check "cantools==$CANTOOLS_VERSION"
fi
echo "== dbc: ports/can/fsa_cap.dbc with cantools $CANTOOLS_VERSION"
"$venv/bin/python" -m cantools dump ports/can/fsa_cap.dbc | sed -n '1,12p'
"$venv/bin/python" tests/check_dbc.py "$bdir"
