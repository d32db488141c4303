#!/usr/bin/env bash
# The wheel-radius study of docs/results.md ("Finite wheels"): for both road
# bumps (0.1 m x 0.5 m and 0.1 m x 1.5 m) and wheel radii 0, 0.1, 0.2,
# 0.3 m, the FSA's constant-speed limit (fsa-analyze --v-const --step 0.01,
# min over the path; and the same away from the kink column's rows) against
# the rigid-body simulation's lift-off of the front wheel with ball wheels
# of that radius (fsa-bumpsim --liftoff: on the convex crest, --lift-zone
# W/4, and anywhere).
#
#   scripts/wheels.sh BUILD_DIR
#
# Writes BUILD_DIR/figures/wheels.csv and docs/figures/fig21_wheels.png
# (gnuplot, scripts/plots/fig21_wheels.gp); prints the table. Called by
# scripts/figures.sh; about 5 minutes (16 bisections of the simulation).
set -euo pipefail
B="${1:?usage: scripts/wheels.sh BUILD_DIR}"
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
W="$B/figures"
OUT="docs/figures"
mkdir -p "$W" "$OUT"
echo "width,r,fsa_v_const,fsa_v_const_nokink,kink_rows,sim_crest_front,sim_crest_rear,sim_any_front,sim_any_rear" \
  > "$W/wheels.csv"
for Wd in 0.5 1.5; do
  "$B/fsa-scene" road-bump --height 0.1 --width "$Wd" --asc "$W/wh_$Wd.asc" --path "$W/wh_$Wd.path.csv"
  zone=$(awk -v w="$Wd" 'BEGIN { print w / 4 }')
  for r in 0 0.1 0.2 0.3; do
    { cat data/vehicle.ini; echo "wheel_radius = $r"; } > "$W/vehicle_r$r.ini"
    "$B/fsa-analyze" --terrain "$W/wh_$Wd.asc" --path "$W/wh_$Wd.path.csv" --vehicle "$W/vehicle_r$r.ini" \
      --step 0.01 --v-const --out "$W/wh_${Wd}_r$r.csv"
    fsa=$(awk -F, 'NR == 1 { for (k = 1; k <= NF; ++k) c[$k] = k; next }
      $c["status"] == "ok" { v = $c["v_const"] + 0; if (a == "" || v < a) a = v
        if ("kink" in c && $c["kink"] + 0 != 0) { nk++; next }
        if (b == "" || v < b) b = v }
      END { printf "%.4f,%.4f,%d", a, b, nk }' "$W/wh_${Wd}_r$r.csv")
    crest=$("$B/fsa-bumpsim" --vehicle "$W/vehicle_r$r.ini" --width "$Wd" --range 0.2:12 --liftoff \
      --lift-zone "$zone" | tail -1 | cut -d, -f3,4)
    any=$("$B/fsa-bumpsim" --vehicle "$W/vehicle_r$r.ini" --width "$Wd" --range 0.2:12 --liftoff \
      | tail -1 | cut -d, -f3,4)
    echo "$Wd,$r,$fsa,$crest,$any" >> "$W/wheels.csv"
  done
done
gnuplot -e "dir='$W'; out='$OUT'" scripts/plots/fig21_wheels.gp
column -s, -t "$W/wheels.csv"
