#!/usr/bin/env bash
# Inputs and reference outputs of the HIL daemon checks (hil-tests.sh
# run_daemon_checks), made with BUILD_DIR's tools on the host before the VM
# boots (the VM's root is read-only, and the host is ~20x faster than TCG):
#
#   tests/hil/fixtures.sh BUILD_DIR OUT_DIR [IFNAME]
#
# Writes into OUT_DIR:
#   cut.lcmlog              fsa-scene-log of the hill-crater drive with
#                           --pose-cut 10 (poses stop at 10 s, tiles go on)
#   cut.scene.txt           fsa-scene-log's report
#   {drive,cut}.ref.candump fsa-replay LOG --config data/governor.ini: the
#                           frames the daemon sends for LOG (interface IFNAME,
#                           default vcan0; log-time stamps)
#   {drive,cut}.ref.status  fsa-replay's status CSV (one row per tick)
#   {drive,cut}.ref.csv     the monitor's decoding of the .candump
#                           (fsa-can-monitor --log ... --out)
#   {drive,cut}.ref.mon     the monitor's summary of it
#   loop.ref.txt, .csv      fsa-drive's closed loop on the bundled drive's
#                           terrain and path, its first LOOP_T_S (3) s,
#                           through the daemon over LCM (udpm on loopback,
#                           ttl=0) and its candump FIFO: the summary line and
#                           the per-tick CSV (hil-tests.sh daemon_drive)
#   loop.inproc.txt         the same loop with the governor in process
#   fixtures.ok             written last: all of the above are complete
# Exit 0 if all were made, 1 otherwise (with the reason on stderr).
set -euo pipefail

[ $# -ge 2 ] || { echo "usage: tests/hil/fixtures.sh BUILD_DIR OUT_DIR [IFNAME]" >&2; exit 2; }
B=$(cd "$1" && pwd)
out=$2
ifn=${3:-vcan0}
root=$(cd "$(dirname "$0")/../.." && pwd)
cfg=$root/data/governor.ini
scene=$root/data/hill-crater
mkdir -p "$out"
rm -f "$out/fixtures.ok"
for exe in fsa-scene-log fsa-replay fsa-can-monitor fsa-drive; do
    [ -x "$B/$exe" ] || { echo "fixtures: $B/$exe not built (make all)" >&2; exit 1; }
done

"$B/fsa-scene-log" --terrain "$scene/terrain.asc" --path "$scene/path.csv" \
    --vehicle "$root/data/vehicle.ini" --out "$out/cut.lcmlog" --pose-cut 10 \
    >"$out/cut.scene.txt" 2>&1 || { cat "$out/cut.scene.txt" >&2; exit 1; }

for name in drive cut; do
    if [ $name = drive ]; then log=$scene/drive.lcmlog; else log=$out/cut.lcmlog; fi
    "$B/fsa-replay" "$log" --config "$cfg" --can-if "$ifn" --candump "$out/$name.ref.candump" \
        --status-csv "$out/$name.ref.status" >"$out/$name.replay.txt" 2>&1 ||
        { echo "fixtures: fsa-replay $log failed:" >&2; cat "$out/$name.replay.txt" >&2; exit 1; }
    # The replay's frames carry log time, exactly one period apart: the
    # monitor's default checks (CRC, counter, 3-period timeout) must pass.
    "$B/fsa-can-monitor" --log "$out/$name.ref.candump" --period-ms 20 \
        --out "$out/$name.ref.csv" >"$out/$name.ref.mon" 2>&1 ||
        { echo "fixtures: the monitor rejects fsa-replay's frames of $log:" >&2; cat "$out/$name.ref.mon" >&2; exit 1; }
done
loop_t=${LOOP_T_S:-3}
loop=(--asc "$scene/terrain.asc" --path "$scene/path.csv" --name hill-crater --t-max "$loop_t")
"$B/fsa-drive" "${loop[@]}" >"$out/loop.inproc.txt" 2>"$out/loop.inproc.err" ||
    { echo "fixtures: fsa-drive (in process) failed:" >&2; cat "$out/loop.inproc.err" >&2; exit 1; }
"$B/fsa-drive" "${loop[@]}" --daemon "$B/fsa-governor" \
    --lcm-url "udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0" --daemon-log "$out/loop.ref.gov" \
    --csv "$out/loop.ref.csv" >"$out/loop.ref.txt" 2>"$out/loop.ref.err" ||
    { echo "fixtures: fsa-drive --daemon failed:" >&2; cat "$out/loop.ref.err" "$out/loop.ref.gov" >&2; exit 1; }
echo "fixtures: $(tr '\n' ' ' <"$out/cut.scene.txt")" >"$out/fixtures.ok"
