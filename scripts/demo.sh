#!/usr/bin/env bash
# make demo: the main jobs on the bundled hill-crater scene.
#  1. fsa-analyze along the scene's path: where the DSM and SSM are lowest
#     and which plane limits there.
#  2. fsa-replay of the bundled LCM log (a drive recorded by fsa-scene-log):
#     the governor's speed cap over time, and the CAN frames it sends.
#  3. One picture, BUILD_DIR/demo/demo.png (gnuplot): the terrain with the
#     track coloured by the replayed cap, and the cap over time with its
#     reasons (the poses read with the lcm-gen --python types).
set -euo pipefail
B="$1"
D=data/hill-crater
OUT="$B/demo"
mkdir -p "$OUT"

"$B/fsa-analyze" --terrain "$D/terrain.asc" --path "$D/path.csv" --vehicle data/vehicle.ini \
  --step 0.1 --out "$OUT/analysis.csv"
echo "== fsa-analyze: $D (default vehicle), $(($(wc -l < "$OUT/analysis.csv") - 1)) points -> $OUT/analysis.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  function plane(a, p, r, y,   m, n) { m = a; n = "pitch"; if (r < m) { m = r; n = "roll" } if (y < m) { m = y; n = "yaw" } return n }
  $c["status"] != "ok" { bad++; if ($c["status"] == "empty_fsa") empty++; next }
  { n++
    if (dsm == "" || $c["dsm"] + 0 < dsm) { dsm = $c["dsm"] + 0; ds = $c["s"]; dx = $c["x"]; dy = $c["y"]; dp = plane($c["dsm_pitch"] + 0, 0, $c["dsm_roll"] + 0, $c["dsm_yaw"] + 0) }
    s = $c["ssm"]; if (s == "inf") s = 1e9
    if (ssm == "" || s + 0 < ssm) { ssm = s + 0; ss = $c["s"]; sx = $c["x"]; sy = $c["y"]
      sp = $c["ssm_pitch"]; sr = $c["ssm_roll"]; sw = $c["ssm_yaw"]; if (sp == "inf") sp = 1e9; if (sr == "inf") sr = 1e9; if (sw == "inf") sw = 1e9
      spl = plane(sp + 0, 0, sr + 0, sw + 0) }
    if ($c["ssm"] + 0 == 0) zero++
    if ($c["v_cap"] != "" && (cap == "" || $c["v_cap"] + 0 < cap)) { cap = $c["v_cap"] + 0; cs = $c["s"] } }
  END {
    printf "   lowest DSM %.2f m/s at s = %.1f m (x %.1f, y %.1f), limited by the %s plane\n", dsm, ds, dx, dy, dp
    printf "   lowest SSM %.2f m/s^2 at s = %.1f m (x %.1f, y %.1f), limited by the %s plane\n", ssm, ss, sx, sy, spl
    printf "   %d points with SSM = 0 (cannot stand still), %d with an empty FSA, %d without valid geometry\n", zero, empty, bad - empty
  }' "$OUT/analysis.csv"

LOG="$D/drive.lcmlog"
"$B/fsa-replay" "$LOG" --config data/governor.ini --status-csv "$OUT/status.csv" --candump "$OUT/frames.log" 2>"$OUT/replay.err"
echo "== fsa-replay: $LOG -> $OUT/status.csv, CAN frames -> $OUT/frames.log ($(wc -l < "$OUT/frames.log") frames)"
echo "   t [s]   cap [m/s]  sdd allowed [m/s^2]   binding at [m]  reason"
awk -F, 'BEGIN { split("none dsm horizon plan_end unknown_terrain stale_terrain empty_fsa impassable stale_pose invalid_pose pose_solve", R, " ") }
  NR == 2 { t0 = $1 }
  NR > 1 && ($1 - t0) >= next_t { printf "   %5.1f   %6.2f    [%6.2f, %5.2f]        %6.1f       %s\n", ($1 - t0) / 1e6, $2, $3, $4, $5, R[$7 + 1]; next_t += 1000000 }' "$OUT/status.csv"

# The picture: the terrain (every other cell), the track and the cap.
awk 'NR <= 6 { h[$1] = $2; next }
     { r = NR - 7; if (r % 2) next
       y = h["yllcorner"] + (h["nrows"] - 1 - r + 0.5) * h["cellsize"]
       for (c = 1; c <= NF; c += 2) print h["xllcorner"] + (c - 0.5) * h["cellsize"], y, $c
       print "" }' "$D/terrain.asc" > "$OUT/hc_terrain.dat"
/usr/bin/python3 scripts/plots/demo_track.py "$B/lcmpy" "$LOG" "$OUT/status.csv" "$OUT/demo_track.dat" "$OUT/demo_vars.gp"
gnuplot -e "dir='$OUT'; png='$OUT/demo.png'" scripts/plots/demo.gp
echo "== picture: $OUT/demo.png (terrain with the track coloured by the cap; the cap over time with its reasons)"
