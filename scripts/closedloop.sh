#!/usr/bin/env bash
# make closedloop: the closed-loop sweep of fsa-drive (issue 16,
# docs/results.md "Closed loop").
#
#   scripts/closedloop.sh BUILD_DIR [--quick]
#
# Scenes from fsa-scene (flat-straight, road-bump, side-slope, flat-circle,
# a crest of R 8 m at 12 deg, and seeded random terrains: smooth hills plus
# bumps, seeds 1..3) and the bundled data/hill-crater drive; per scene the
# governor obeyed (the plant's own model: exact 3-D, tricycle contacts),
# obeyed with the quasi-3D model (--gov-model quasi3d), obeyed with a 5 %
# controller margin (--margin 0.05), obeyed without a planned path, with the
# latency compensation off (--gov-latency-ms 0), with hold-robust FSAs for a
# 150 ms hold (--hold-ms 150: hold150, docs/results.md 9.12), ignored (--ignore-cap),
# obeyed with sensor noise sigma = 2 cm (its variance declared in the tiles:
# noise2cm, one deviate per cell; noise2cm-fused, fresh deviates each scan
# fused by the sensor's map, sigma^2 / n declared; noise2cm-raw, no variance
# declared; noise2cm-q3, declared, with the quasi-3D model, whose planes take
# the conditioned map's standard errors), and obeyed through the daemon
# (*daemon*: fsa-drive --daemon fsa-governor over LCM udpm on loopback,
# ttl=0, its frames over its candump FIFO; lock-step; *daemon-noise2cm*:
# with the noise). One summary line per
# run in BUILD_DIR/closedloop/summary.txt, a markdown table on stdout,
# per-tick CSVs next to it, and docs/figures/closedloop_flat.png (speed, cap
# and offline optimum along s; gnuplot).
set -euo pipefail
B="${1:?usage: scripts/closedloop.sh BUILD_DIR [--quick]}"
quick="${2:-}"
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
W="$B/closedloop"
mkdir -p "$W"
: > "$W/summary.txt"
scenes="flat-straight road-bump side-slope flat-circle"
[ "$quick" = "--quick" ] && scenes="flat-straight road-bump"
for s in $scenes; do
    "$B/fsa-scene" "$s" --asc "$W/$s.asc" --path "$W/$s.csv"
done
if [ "$quick" != "--quick" ]; then
    "$B/fsa-scene" crest --radius 8 --angle 12 --asc "$W/crest.asc" --path "$W/crest.csv"
    for seed in 1 2 3; do
        "$B/fsa-scene" random --seed "$seed" --asc "$W/random-$seed.asc" --path "$W/random-$seed.csv"
    done
    cp data/hill-crater/terrain.asc "$W/hill-crater.asc"
    cp data/hill-crater/path.csv "$W/hill-crater.csv"
    scenes="$scenes crest random-1 random-2 random-3 hill-crater"
fi

run() {  # scene variant args...
    local s="$1" v="$2"
    shift 2
    if out=$("$B/fsa-drive" --asc "$W/$s.asc" --path "$W/$s.csv" --name "$s" \
             --csv "$W/$s.$v.csv" "$@" 2>/dev/null); then
        echo "variant=$v $out" >> "$W/summary.txt"
    else
        echo "variant=$v drive=$s failed: fsa-drive $* (exit $?)" >> "$W/summary.txt"
    fi
}
for s in $scenes; do
    run "$s" obey
    run "$s" quasi3d --gov-model quasi3d
    run "$s" margin5 --margin 0.05
    run "$s" noplan --no-plan
    run "$s" nolatency --gov-latency-ms 0
    run "$s" hold150 --hold-ms 150
    run "$s" ignore --ignore-cap
    run "$s" noise2cm --noise 0.02 --seed 1
    run "$s" noise2cm-fused --noise 0.02 --seed 1 --noise-model fused
    run "$s" noise2cm-raw --noise 0.02 --seed 1 --noise-model undeclared
    run "$s" noise2cm-q3 --noise 0.02 --seed 1 --gov-model quasi3d
    run "$s" daemon --daemon "$B/fsa-governor" --lcm-url "udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0"
    run "$s" daemon-noise2cm --noise 0.02 --seed 1 --daemon "$B/fsa-governor" \
        --lcm-url "udpm://239.255.76.67:$((20000 + $$ % 20000))?ttl=0"
done

# The table: scene, variant, sigma, violations (model / exact), lift-offs,
# slides, stops (and a rollover), lap / optimum.
val() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<< "$2"; }
echo "| scene | run | sigma (m) | violations (model / exact) | wheels lifted | slid | stops (reasons) | lap (s) | optimum (s) | lap / optimum |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
while read -r line; do
    v=$(sed -n 's/^variant=\([^ ]*\).*/\1/p' <<< "$line")
    s=$(sed -n 's/.*drive=\([^ ]*\).*/\1/p' <<< "$line")
    if grep -q failed <<< "$line"; then
        echo "| $s | $v | | not run: ${line#* failed: } | | | | | | |"
        continue
    fi
    # rolled=1: the plant rolled over and the run ended there (fsa-drive).
    rolled=""
    [ "$(val rolled "$line")" = 1 ] && rolled=", rolled at $(val rolled_t_s "$line") s"
    echo "| $s | $v | $(val noise "$line") | $(val viol_model "$line") / $(val viol_exact "$line") | $(val lifted_wheels "$line") | $(val slid "$line") | $(val stops "$line") ($(val stop_reasons "$line"))$rolled | $(val lap_s "$line") | $(val opt_s "$line") | $(val ratio "$line") |"
done < "$W/summary.txt"

# The obeying runs' violations by cause (scripts/closedloop-classify.py).
echo
scripts/closedloop-classify.py $(for s in $scenes; do echo "$W/$s.obey.csv"; done) \
    $(for s in $scenes; do echo "$W/$s.noise2cm.csv"; done) | sed "s|$W/||"

if command -v gnuplot > /dev/null && [ -f "$W/flat-straight.obey.csv" ]; then
    mkdir -p docs/figures
    gnuplot <<GP
set terminal pngcairo size 900,500
set output 'docs/figures/closedloop_flat.png'
set datafile separator ','
set key top left
set xlabel 's (m, along the path)'
set ylabel 'm/s'
set title 'fsa-drive, flat-straight: speed, cap (frame, as obeyed) and the offline optimum'
plot '$W/flat-straight.obey.csv' every ::1 using 2:5 with lines lw 2 title 'speed', \
     '' every ::1 using 2:8 with lines title 'cap (frame obeyed)', \
     '' every ::1 using 2:13 with lines dt 2 title 'offline optimum'
GP
fi
