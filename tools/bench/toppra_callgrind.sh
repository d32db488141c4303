#!/usr/bin/env bash
# Instructions per call, fsa against TOPP-RA, on toppra_peer's cases: robust
# to the load that moves the wall-clock medians (callgrind, x86-64).
#   tools/bench/toppra_callgrind.sh DRIVER CASE.csv...
# Each case runs under callgrind twice, with --reps 1 and --reps 11; the
# differences of the inclusive counts are ten repetitions' worth, so the
# agreement check and the first calls drop out. A repetition of
# toppra_peer calls csv_build once and csv_pass twice (clip + pass, then
# the pass alone), csv_pass_rows once and TOPP-RA's
# computeControllableSets once:
#   fsa clip + pass = d(csv_build)/10 + d(csv_pass)/20,
#   fsa rows        = d(csv_pass_rows)/10,
#   TOPP-RA pass    = d(computeControllableSets)/10;
# ratio = TOPP-RA / fsa rows, r.clip = TOPP-RA / fsa clip + pass.
set -euo pipefail
driver=$1; shift
command -v valgrind >/dev/null || { echo "toppra_callgrind: valgrind not installed" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
incl() { # inclusive Ir of the function matching $2 in callgrind file $1
  callgrind_annotate --inclusive=yes "$1" 2>/dev/null |
    awk -v pat="$2" '!done && $0 ~ pat && $2 ~ /^\(/ { gsub(",", "", $1); print $1; done = 1 }'
}
printf '  %-16s %14s %14s %14s %8s %8s   (x86 instructions per call)\n' case fsa_clip_pass fsa_rows \
  toppra_pass ratio r.clip
for f in "$@"; do
  for r in 1 11; do
    valgrind --tool=callgrind --callgrind-out-file="$tmp/$r.out" "$driver" --reps $r "$f" >/dev/null 2>&1
  done
  b=$(( $(incl "$tmp/11.out" ':csv_build ') - $(incl "$tmp/1.out" ':csv_build ') ))
  p=$(( $(incl "$tmp/11.out" ':csv_pass ') - $(incl "$tmp/1.out" ':csv_pass ') ))
  w=$(( $(incl "$tmp/11.out" ':csv_pass_rows ') - $(incl "$tmp/1.out" ':csv_pass_rows ') ))
  t=$(( $(incl "$tmp/11.out" 'computeControllableSets') - $(incl "$tmp/1.out" 'computeControllableSets') ))
  awk -v n="$(basename "$f" .csv)" -v b="$b" -v p="$p" -v w="$w" -v t="$t" \
    'BEGIN { f = b / 10 + p / 20; printf "  %-16s %14.0f %14.0f %14.0f %7.2fx %7.2fx\n", n, f, w / 10,
             t / 10, (t / 10) / (w / 10), (t / 10) / f }'
done
