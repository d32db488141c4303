#!/usr/bin/env bash
# Cross-compile the core (src/*.c) for a Cortex-M7 with double-precision FPU
# and for a Cortex-M33 (single-precision FPU only: every double operation a
# libgcc call) and report, for the default and the small configuration:
#   - .text/.data/.bss per object and in total (arm-none-eabi-size);
#   - sizeof of every state struct on the target (a TU of char arrays whose
#     symbol sizes arm-none-eabi-nm reads: nothing runs on the target);
#   - each public function's own stack frame (-fstack-usage) and its worst
#     stack depth through the call graph (-fcallgraph-info=su), with any
#     recursion, dynamic frame, indirect call or external callee flagged;
#   - the RAM budget: sizeof(fsa_governor) plus the worst stack of
#     fsa_governor_update within 512 KiB (default) / 64 KiB (small).
# The Cortex-M7's report in full, then the two targets beside each other.
# Exits non-zero if any compilation fails or a Cortex-M7 RAM budget FAILs
# (the budgets are the Cortex-M7's; the Cortex-M33's verdicts are printed,
# not enforced). Products go to build/cross/ (Cortex-M7) and build/cross/m33/.
#
# Usage: scripts/cross.sh            (make cross installs the toolchain first)
set -euo pipefail
cd "$(dirname "$0")/.."

CC=arm-none-eabi-gcc
for t in arm-none-eabi-gcc arm-none-eabi-ar arm-none-eabi-size arm-none-eabi-nm; do
  command -v "$t" >/dev/null || { echo "cross: $t not found (make cross installs gcc-arm-none-eabi)" >&2; exit 1; }
done
ARCH="-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
# The second target: ARMv8-M Mainline, FPv5 single precision (Debian's
# newlib has its thumb/v8-m.main+fp/hard multilib).
ARCH_M33="-mcpu=cortex-m33 -mfpu=fpv5-sp-d16 -mfloat-abi=hard -mthumb"
COMMON="-std=c99 -Wall -Wextra -Werror -pedantic -Wconversion -Wsign-conversion -Wshadow -Wmissing-prototypes -O2 -ffunction-sections -fdata-sections -fstack-usage -Iinclude"
FLAGS="$ARCH $COMMON"
# As SMALL_DEFS in the Makefile (fsa-bench-small): keep the two the same.
SMALL_DEFS="-DFSA_GOV_MAP_DIM=128 -DFSA_WINDOW_MAX_POINTS=128 -DFSA_CELL_INT16 -DFSA_GOV_POLY_VERTS=10 -DFSA_GOV_EXACT3D=0 -DFSA_PLANE_BOUNDS=0 -DFSA_GOV_INCREMENTAL=0 -DFSA_TERRAIN_CHANGES=0 -DFSA_GOV_HOLD_ROBUST=0"
OUT=build/cross

# Indirect calls: the only function pointers in the core are the callbacks of
# fsa_reach_input (reach.h); inside the library the governor passes these.
# A caller of fsa_reach_backward/profile with its own callbacks adds their
# frames to the figures below.
INDIRECT_TARGETS="src/governor.c:window_polygon src/governor.c:window_s"

# Public functions: every fsa_* name declared with a parameter list in the
# headers (not the function-like macros: fsa_governor_init is one, over
# fsa_governor_init_abi).
PUBLIC=$(grep -hv '^#define' include/fsa/*.h | grep -o 'fsa_[a-z0-9_]*[[:space:]]*(' | tr -d ' (' | sort -u | tr '\n' ' ')

# Struct sizes on the target, read back as symbol sizes.
STRUCTS="fsa_terrain fsa_vehicle fsa_pose fsa_path_point fsa_spline_knot fsa_polygon
fsa_plane_problem fsa_point_result fsa_window_point fsa_governor_config fsa_governor
fsa_governor_output fsa_track"

# The call-graph walk. Input: every .ci file (VCG: node/edge lines). Output:
# the table, recursion and the worst path of the deepest entry point.
read -r -d '' STACK_AWK <<'AWK' || true
function unq(s) { sub(/^"/, "", s); sub(/"$/, "", s); return s }
# title "x" of a node/edge line field
function field(line, key,    i, r) {
  i = index(line, key ": \"")
  if (i == 0) return ""
  r = substr(line, i + length(key) + 3)
  return substr(r, 1, index(r, "\"") - 1)
}
/^node:/ {
  t = field($0, "title"); lab = field($0, "label")
  if (!(t in seen)) { seen[t] = 1; order[++nn] = t }
  if (match(lab, /[0-9]+ bytes \([a-z,]+\)/)) {
    s = substr(lab, RSTART, RLENGTH)
    split(s, w, " ")
    own[t] = w[1] + 0
    q = w[3]; gsub(/[()]/, "", q)
    kind[t] = q
  }
  next
}
/^edge:/ {
  a = field($0, "sourcename"); b = field($0, "targetname")
  if (b == "__indirect_call") {
    nind = split(indirect, it, " ")
    indcall[a] = 1
    for (k = 1; k <= nind; ++k) add_edge(a, it[k])
  } else add_edge(a, b)
  next
}
function add_edge(a, b) {
  if ((a SUBSEP b) in has) return
  has[a, b] = 1
  nadj[a]++
  adj[a, nadj[a]] = b
}
# worst(f): own frame plus the deepest callee; notes collect flags on the way.
function worst(f,    k, c, d, best, bc) {
  if (state[f] == 2) return depth[f]
  if (state[f] == 1) { recursion[f] = 1; any_rec = 1; return 0 }
  state[f] = 1
  best = 0; bc = ""
  note[f] = ""
  if (!(f in own)) { ext[f] = 1 }
  if (kind[f] != "" && kind[f] != "static") dyn[f] = 1
  for (k = 1; k <= nadj[f]; ++k) {
    c = adj[f, k]
    d = worst(c)
    if (d > best || bc == "") { best = d; bc = c }
    if (ext[c] || extbelow[c]) { extbelow[f] = 1; extnames[f] = extnames[f] (ext[c] ? " " c : "") extnames[c] }
    if (dyn[c] || dynbelow[c]) dynbelow[f] = 1
    if (indcall[c] || indbelow[c]) indbelow[f] = 1
    if (recursion[c] || recbelow[c]) recbelow[f] = 1
  }
  depth[f] = (f in own ? own[f] : 0) + best
  next_on_path[f] = bc
  state[f] = 2
  return depth[f]
}
function uniq_words(s,    n, w, i, out, u) {
  n = split(s, w, " "); out = ""
  delete u
  for (i = 1; i <= n; ++i) if (!(w[i] in u)) { u[w[i]] = 1; out = out (out == "" ? "" : ",") w[i] }
  return out
}
END {
  np = split(public, pub, " ")
  printf "  %-28s %7s %7s  %s\n", "function", "own", "worst", "notes"
  top = ""; topd = -1; missing = ""
  for (i = 1; i <= np; ++i) {
    f = pub[i]
    if (!(f in own)) { missing = missing " " f; continue }
    d = worst(f)
    n = ""
    if (dyn[f] || dynbelow[f]) n = n " dynamic-frame"
    if (indcall[f] || indbelow[f]) n = n " indirect->callbacks"
    if (recursion[f] || recbelow[f]) n = n " RECURSION"
    if (extbelow[f]) n = n " +ext(" uniq_words(extnames[f]) ")"
    printf "  %-28s %7d %7d %s\n", f, own[f], d, n
    if (d > topd) { topd = d; top = f }
    if (f == "fsa_governor_update") gov_depth = d
  }
  if (missing != "") printf "  declared in include/ but not defined in src/:%s\n", missing
  printf "  recursion: %s\n", any_rec ? "FOUND (depths above are lower bounds)" : "none"
  printf "  worst path (%s, %d B):", top, topd
  f = top
  while (f != "") { printf " %s(%d)", f, (f in own ? own[f] : 0); f = next_on_path[f]; if (f != "") printf " ->" }
  printf "\n"
  print "GOV_DEPTH " (gov_depth + 0) > "/dev/stderr"
}
AWK

build_cfg() { # name, extra defines, RAM budget (B), arch flags, output dir
  local name=$1 defs=$2 budget=$3 flags="$4 $COMMON" dir=$5 f o ok=1
  mkdir -p "$dir/src"
  rm -f "$dir"/src/*.o "$dir"/src/*.su "$dir"/src/*.ci "$dir/libfsa.a"
  for f in src/*.c; do
    o=$dir/src/$(basename "${f%.c}").o
    # shellcheck disable=SC2086
    if ! $CC $flags $defs -fcallgraph-info=su -c "$f" -o "$o"; then
      echo "cross: compiling $f failed ($name configuration, $4)" >&2
      ok=0
    fi
  done
  [ $ok -eq 1 ] || return 1
  arm-none-eabi-ar rcs "$dir/libfsa.a" "$dir"/src/*.o

  echo "sections (arm-none-eabi-size, bytes):"
  arm-none-eabi-size -t "$dir"/src/*.o | sed -e "s|$dir/src/||" -e 's/^/  /' | tee "$dir/size.txt"

  # sizeof on the target.
  {
    echo '#include "fsa/fsa.h"'
    echo '#include "fsa/governor.h"'
    echo '#include "fsa/internal/window.h"'
    for s in $STRUCTS; do echo "char fsa_sizeof__$s[sizeof($s)];"; done
  } > "$dir/sizeof.c"
  # shellcheck disable=SC2086
  $CC $flags $defs -c "$dir/sizeof.c" -o "$dir/sizeof.o" || { echo "cross: sizeof.c failed" >&2; return 1; }
  rm -f "$dir/sizeof.su"
  echo "sizeof on the target (bytes):"
  arm-none-eabi-nm -S "$dir/sizeof.o" | awk '$4 ~ /^fsa_sizeof__/ { n = $4; sub(/^fsa_sizeof__/, "", n); printf "  %-22s %8d\n", n, strtonum_hex($2) }
    function strtonum_hex(h,   i, c, v) { v = 0; h = tolower(h); for (i = 1; i <= length(h); ++i) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }; return v }' \
    | tee "$dir/sizeof.txt"

  echo "stack (bytes; own frame from -fstack-usage, worst = deepest chain through -fcallgraph-info):"
  awk -v public="$PUBLIC" -v indirect="$INDIRECT_TARGETS" "$STACK_AWK" "$dir"/src/*.ci 2>"$dir/gov_depth.txt" \
    | tee "$dir/stack.txt"
  local gov depth verdict
  gov=$(awk '$1 == "fsa_governor" { print $2 }' "$dir/sizeof.txt")
  depth=$(awk '$1 == "GOV_DEPTH" { print $2 }' "$dir/gov_depth.txt")
  verdict=$([ $((gov + depth)) -le "$budget" ] && echo PASS || echo FAIL)
  echo "$gov $depth $budget $verdict" > "$dir/ram.txt"
  echo "RAM: sizeof(fsa_governor) $gov + worst stack of fsa_governor_update $depth = $((gov + depth)) B" \
       "= $(awk -v b=$((gov + depth)) 'BEGIN { printf "%.1f", b / 1024 }') KiB <= $((budget / 1024)) KiB: $verdict"
  echo "  (libm/libc frames of the +ext callees are not included: newlib ships no stack data)"
}

# The two targets' figures of one configuration, side by side: section
# totals, sizeof, worst stack of every public function, the RAM budget.
beside() { # dir M7, dir M33
  local a=$1 b=$2
  printf '  %-30s %12s %12s\n' "" "Cortex-M7" "Cortex-M33"
  paste <(awk '/TOTALS/ { print $1, $2, $3 }' "$a/size.txt") <(awk '/TOTALS/ { print $1, $2, $3 }' "$b/size.txt") |
    awk '{ printf "  %-30s %12d %12d\n  %-30s %12d %12d\n  %-30s %12d %12d\n", ".text (core)", $1, $4, ".data", $2, $5, ".bss", $3, $6 }'
  join <(awk '{ print $1, $2 }' "$a/sizeof.txt" | sort) <(awk '{ print $1, $2 }' "$b/sizeof.txt" | sort) |
    awk '{ printf "  %-30s %12d %12d\n", "sizeof " $1, $2, $3 }'
  join <(awk '$1 ~ /^fsa_/ && $3 ~ /^[0-9]+$/ { print $1, $3 }' "$a/stack.txt" | sort) \
       <(awk '$1 ~ /^fsa_/ && $3 ~ /^[0-9]+$/ { print $1, $3 }' "$b/stack.txt" | sort) |
    awk '{ printf "  %-30s %12d %12d\n", "stack " $1, $2, $3 }'
  paste "$a/ram.txt" "$b/ram.txt" |
    awk '{ printf "  %-30s %7.1f %4s %7.1f %4s   (<= %d KiB)\n", "RAM governor + update stack", ($1 + $2) / 1024, $4, ($5 + $6) / 1024, $8, $3 / 1024 }'
}

echo "cross: $($CC --version | head -1)"
echo "flags: $FLAGS -fcallgraph-info=su"
echo
echo "== default configuration =="
build_cfg default "" $((512 * 1024)) "$ARCH" $OUT/default
echo
echo "== small configuration ($SMALL_DEFS) =="
build_cfg small "$SMALL_DEFS" $((64 * 1024)) "$ARCH" $OUT/small
# The Cortex-M33: its full reports in build/cross/m33/{default,small}.report.txt.
mkdir -p $OUT/m33
build_cfg default "" $((512 * 1024)) "$ARCH_M33" $OUT/m33/default > $OUT/m33/default.report.txt 2>&1 ||
  { cat $OUT/m33/default.report.txt; exit 1; }
build_cfg small "$SMALL_DEFS" $((64 * 1024)) "$ARCH_M33" $OUT/m33/small > $OUT/m33/small.report.txt 2>&1 ||
  { cat $OUT/m33/small.report.txt; exit 1; }
echo
echo "== Cortex-M7 ($ARCH) beside Cortex-M33 ($ARCH_M33; doubles in libgcc, whose frames are not counted) =="
for cfg in default small; do
  echo "$cfg configuration (bytes):"
  beside $OUT/$cfg $OUT/m33/$cfg
done

fail=""
for r in $OUT/default $OUT/small; do
  [ "$(awk '{ print $4 }' "$r/ram.txt")" = PASS ] || fail="$fail ${r#"$OUT"/}"
done
if [ -n "$fail" ]; then
  echo "cross: Cortex-M7 RAM budget FAIL:$fail" >&2
  exit 1
fi
echo "cross: Cortex-M7 RAM budgets PASS (default and small); Cortex-M33 (not enforced):" \
     "default $(awk '{ print $4 }' $OUT/m33/default/ram.txt), small $(awk '{ print $4 }' $OUT/m33/small/ram.txt)"
