#!/usr/bin/env bash
# make figures: the paper's figures for this implementation (docs/results.md).
#
#   scripts/figures.sh BUILD_DIR
#
# Runs fsa-analyze on the bundled hill-crater scene and on road-bump scenes
# written by fsa-scene, and fsa-bumpsim (rigid-body ODE validation) over
# the same bumps; the data go to BUILD_DIR/figures/, the PNGs (gnuplot,
# scripts/plots/*.gp) to docs/figures/:
#   fig10_terrain.png    terrain from above, path coloured by the total DSM
#   fig11_fsa_hilltop.png  FSA polygons of the three planes and the total at
#                        the hilltop
#   fig13_margins.png    DSM and SSM of each plane along the hill-crater path
#   fig15_bump_dsm.png   DSM and v_const along the road-bump path
#   fig16_bump_sim.png   simulated minimum normal forces vs speed, with the
#                        FSA's v_const and DSM
#   fig20_models.png     total DSM and SSM along the hill-crater path, the
#                        quasi-3D model against the exact 3-D one
#   fig21_wheels.png     lift-off over the road bumps vs wheel radius, FSA
#                        and simulation (scripts/wheels.sh)
# and fsa-bumpsim --scene circle|slope: the exact 3-D vs quasi-3D limits.
# It also prints the numbers quoted in docs/results.md.
set -euo pipefail
B="${1:?usage: scripts/figures.sh BUILD_DIR}"
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
W="$B/figures"
OUT="docs/figures"
mkdir -p "$W" "$OUT"
veh=data/vehicle.ini

# ---------------------------------------------------------------- hill-crater
"$B/fsa-analyze" --terrain data/hill-crater/terrain.asc --path data/hill-crater/path.csv \
  --vehicle "$veh" --v-const --out "$W/hc.csv"
# the same with the top speed raised to 40 m/s: the pitch DSM where v_max hides it
sed 's/^v_max *=.*/v_max = 40/' "$veh" > "$W/vehicle_vmax40.ini"
"$B/fsa-analyze" --terrain data/hill-crater/terrain.asc --path data/hill-crater/path.csv \
  --vehicle "$W/vehicle_vmax40.ini" --v-const --out "$W/hc_vmax40.csv"
SEND=$(tail -1 "$W/hc.csv" | cut -d, -f1)
# the hilltop: the sample where the CG is highest (the path crosses (17, 28))
S=$(awk -F, 'NR > 1 && $17 == "ok" && ($4 > zmax || zmax == "") { zmax = $4; s = $1 } END { print s }' "$W/hc.csv")
"$B/fsa-analyze" --terrain data/hill-crater/terrain.asc --path data/hill-crater/path.csv \
  --vehicle "$veh" --fsa-at "$S" --fsa-out "$W/hc_fsa_top.csv" --out /dev/null
# one block per polygon, closed (first vertex repeated), blank-line separated
awk -F, 'NR > 1 { if ($1 != cur) { if (cur != "") print first "\n\n"; cur = $1; first = $3 " " $4; print "# " cur }
                  print $3, $4 }
         END { if (cur != "") print first }' "$W/hc_fsa_top.csv" > "$W/hc_fsa_top.dat"
# the crater U-turn: within 6 m of the crater centre (data/README.md) and
# heading more than 10 degrees off east-west; the bank: where the SSM is 0
read -r T0 T1 <<<"$(awk -F, 'NR > 1 && $17 == "ok" { d = sqrt(($2 - 43.498)^2 + ($3 - 23.464)^2)
  if (d < 6 && (sin($7) > 0.17 || sin($7) < -0.17)) { if (a == "") a = $1; b = $1 } }
  END { print a, b }' "$W/hc.csv")"
read -r K0 K1 <<<"$(awk -F, 'NR > 1 && $17 == "ok" && $15 == 0 { if (a == "") a = $1; b = $1 } END { print a, b }' "$W/hc.csv")"
# terrain as x y z, every other cell (cell centres)
awk 'NR <= 6 { h[$1] = $2; next }
     { r = NR - 7; if (r % 2) next
       y = h["yllcorner"] + (h["nrows"] - 1 - r + 0.5) * h["cellsize"]
       for (c = 1; c <= NF; c += 2) print h["xllcorner"] + (c - 0.5) * h["cellsize"], y, $c
       print "" }' data/hill-crater/terrain.asc > "$W/hc_terrain.dat"
# the ground track under the CG, with the total DSM
awk -F, 'NR > 1 && $17 == "ok" { print $2, $3, $11 }' "$W/hc.csv" > "$W/hc_track.dat"
awk -F, 'NR > 1 && $17 == "ok" && $15 == 0 { print $2, $3 }' "$W/hc.csv" > "$W/hc_ssm0.dat"

# the quasi-3D and exact 3-D models side by side (--model both), v_max 40 m/s
# so that the margins show where the speed limit would hide them; the exact
# model with the paper's friction (circumscribed, 4 sides) and with the
# conservative one (inscribed, 8 sides)
for fr in "c4 circumscribed 4" "i8 inscribed 8"; do
  read -r tag kind sides <<<"$fr"
  { cat "$W/vehicle_vmax40.ini"; printf 'model = exact3d\nfriction = %s\nfriction_sides = %s\n' "$kind" "$sides"; } \
    > "$W/vehicle_x3_$tag.ini"
  "$B/fsa-analyze" --terrain data/hill-crater/terrain.asc --path data/hill-crater/path.csv \
    --vehicle "$W/vehicle_x3_$tag.ini" --model both --out "$W/models_$tag.csv"
done
# per friction set: points compared; points where quasi-3D is above the
# exact model by more than 1 % (optimistic) and below it by more than 1 %
# (pessimistic), DSM then SSM; the largest excess (%) and where
model_stats() {
  awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) c[$k] = k; next }
    $c["status"] == "ok" && $c["status_exact3d"] == "ok" {
      n++; q = $c["dsm"]; x = $c["dsm_exact3d"]; qs = $c["ssm"]; xs = $c["ssm_exact3d"]
      if (q > 1.01 * x) od++
      if (q < 0.99 * x) pd++
      if (qs > 1.01 * xs) os++
      if (qs < 0.99 * xs) ps++
      if (x > 0 && (q / x - 1) > md) { md = q / x - 1; sd = $1 }
      if (xs > 0 && (qs / xs - 1) > ms) { ms = qs / xs - 1; ss = $1 }
    }
    END { printf "%d %d %d %d %d %.1f %.2f %.1f %.2f\n", n, od, pd, os, ps, 100 * md, sd, 100 * ms, ss }' "$1"
}

# ---------------------------------------------------------------- road bumps
# default bump 0.1 m x 0.5 m and the smoother 0.1 m x 1.5 m
for spec in "default 0.1 0.5" "smooth 0.1 1.5"; do
  read -r name H Wd <<<"$spec"
  "$B/fsa-scene" road-bump --height "$H" --width "$Wd" --asc "$W/rb_$name.asc" --path "$W/rb_$name.path.csv"
  "$B/fsa-analyze" --terrain "$W/rb_$name.asc" --path "$W/rb_$name.path.csv" --vehicle "$veh" \
    --step 0.01 --v-const --out "$W/rb_$name.csv"
  "$B/fsa-bumpsim" --vehicle "$veh" --height "$H" --width "$Wd" --liftoff --out "$W/sim_${name}_liftoff.csv"
done
"$B/fsa-bumpsim" --vehicle "$veh" --height 0.1 --width 0.5 --sweep 0.1:2.0:0.025 --out "$W/sim_default_sweep.csv"
"$B/fsa-bumpsim" --vehicle "$veh" --height 0.1 --width 1.5 --sweep 0.25:5.0:0.0625 --out "$W/sim_smooth_sweep.csv"
# the tables of docs/results.md
"$B/fsa-bumpsim" --vehicle "$veh" --height 0.1 --width 0.5 --sweep 0.25:1.5:0.125 --out "$W/sim_default_table.csv"
"$B/fsa-bumpsim" --vehicle "$veh" --height 0.1 --width 1.5 --sweep 0.5:4.5:0.5 --out "$W/sim_smooth_table.csv"
# modelling ablations on the default bump
for d in contacts cg; do
  for h in path horizontal; do
    printf '%s,%s,' "$d" "$h"
    "$B/fsa-bumpsim" --vehicle "$veh" --liftoff --drive "$d" --hold "$h" | tail -1
  done
done > "$W/sim_ablations.csv"
# exact 3-D vs quasi-3D (docs/results.md §7): simulated tip/slide limits and both models
sed 's/^mu_y *=.*/mu_y = 0.4/' "$veh" > "$W/vehicle_mu_y04.ini"
sed 's/^v_max *=.*/v_max = 20/' "$veh" > "$W/vehicle_vmax20.ini"
{
  "$B/fsa-bumpsim" --vehicle "$veh" --scene circle
  "$B/fsa-bumpsim" --vehicle "$veh" --scene circle --radius 5 | tail -1
  "$B/fsa-bumpsim" --vehicle "$W/vehicle_vmax20.ini" --scene circle --radius 20 | tail -1
  "$B/fsa-bumpsim" --vehicle "$W/vehicle_mu_y04.ini" --scene circle | tail -1
  for g in 20 10 30; do "$B/fsa-bumpsim" --vehicle "$veh" --scene slope --slope "$g" | tail -3; done
} > "$W/x3_limits.csv"
"$B/fsa-bumpsim" --vehicle "$veh" --scene slope --slope 30 --sweep 0.001:0.001:1 --out "$W/x3_slope30_coast.csv"

# min v_const and DSM along a margins CSV (columns by name)
minima() {
  awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) c[$k] = k; next }
           $c["status"] == "ok" { v = $c["v_const"] + 0; d = $c["dsm"] + 0
             if (vmin == "" || v < vmin) { vmin = v; xv = $c["x"] }
             if (dmin == "" || d < dmin) { dmin = d; xd = $c["x"] } }
           END { printf "%.4f %.4f %.4f %.4f\n", vmin, xv, dmin, xd }' "$1"
}
read -r VC_D XV_D DSM_D XD_D <<<"$(minima "$W/rb_default.csv")"
read -r VC_S XV_S DSM_S XD_S <<<"$(minima "$W/rb_smooth.csv")"
LIFT_D=$(tail -1 "$W/sim_default_liftoff.csv" | cut -d, -f3)
LIFT_S=$(tail -1 "$W/sim_smooth_liftoff.csv" | cut -d, -f3)

# ---------------------------------------------------------------- plots
plot() {
  gnuplot -e "dir='$W'; out='$OUT'; $2" "scripts/plots/$1.gp"
}
plot fig10_terrain ""
plot fig11_fsa_hilltop "s_top=$S"
plot fig13_margins "s_end=$SEND; s_top=$S; s_turn0=$T0; s_turn1=$T1; s_bank0=$K0; s_bank1=$K1"
plot fig15_bump_dsm "lift_d=$LIFT_D; lift_s=$LIFT_S"
plot fig16_bump_sim "vc_d=$VC_D; dsm_d=$DSM_D; vc_s=$VC_S; dsm_s=$DSM_S; lift_d=$LIFT_D; lift_s=$LIFT_S"
plot fig20_models "s_end=$SEND"

echo "figures: hilltop at s = $S m; crater U-turn s = $T0 .. $T1 m; SSM = 0 for s = $K0 .. $K1 m"
echo "figures: default bump 0.1 x 0.5 m: sim front lift-off $LIFT_D m/s; FSA v_const $VC_D m/s (CG x $XV_D), DSM $DSM_D m/s (CG x $XD_D)"
echo "figures: smooth bump 0.1 x 1.5 m: sim front lift-off $LIFT_S m/s; FSA v_const $VC_S m/s (CG x $XV_S), DSM $DSM_S m/s (CG x $XD_S)"
for tag in c4 i8; do
  read -r N OD PD OS PS MD SD MS SS <<<"$(model_stats "$W/models_$tag.csv")"
  echo "figures: models ($tag): $N points; quasi-3D optimistic (> 1 % above exact 3-D): DSM at $OD," \
       "SSM at $OS; pessimistic (> 1 % below): DSM at $PD, SSM at $PS; largest excess DSM $MD % (s = $SD m)," \
       "SSM $MS % (s = $SS m)"
done
echo "figures: ablations (drive,hold,height,width,liftoff_front,liftoff_rear):"
sed 's/^/  /' "$W/sim_ablations.csv"
echo "figures: exact 3-D vs quasi-3D, circles 8, 5, 20 m, circle 8 m mu_y 0.4, slopes 20, 10, 30 deg"
echo "  (a slope at 30 deg fails at the range's bottom: it tips while coasting, $W/x3_slope30_coast.csv):"
sed 's/^/  /' "$W/x3_limits.csv"
echo "figures: finite wheels (scripts/wheels.sh):"
scripts/wheels.sh "$B" | sed 's/^/  /'
echo "figures: wrote $(ls "$OUT"/*.png | tr '\n' ' ')"
