#!/usr/bin/env bash
# The core on its target: build the closed-form tests (tests/test_closed_form.c),
# the governor and cap-frame tests (tests/test_governor.c, test_capframe.c), a
# governor scene (tests/target/governor_scene.c) and the examples' control loop
# (examples/control_loop.c) for a Cortex-M7 with double-precision FPU
# (arm-none-eabi-gcc, newlib with semihosting), run them under QEMU's mps2-an500
# board, run the very same sources on the host, and compare the two number by
# number (scripts/target-compare.awk, relative tolerance TOL).
#
# The tests build unchanged: tests/target/cmocka.h stands in for cmocka on both
# sides and prints every value an assert_close_* compares. On the target,
# tests/target/startup.c and mps2-an500.ld are the start-up and memory map.
# QEMU runs with -icount shift=0 (one instruction = 1 ns of virtual time), so the
# scene counts the instructions of a 256-point governor update (tests/target/insn.h).
# The closed-form tests and the scene run again with the core built for a
# single-precision FPU (every double operation in software): on the same
# Cortex-M7 (-mfpu=fpv5-sp-d16) and on a Cortex-M33 (mps2-an505), for its cost.
#
# Prints, per program and target, the test counts and the comparison, the
# instructions per update, and last
#   host: N passed, N failed
#   compare: N difference(s) ...
#   target: N passed, N failed       (every target run; control_loop counts one)
# Exits non-zero on any failure, any difference beyond TOL, a missing count, a
# fault or a QEMU timeout.
#
# Usage: scripts/target-test.sh [BUILD]    (make target-test: BUILD = build/rel,
#                                           whose libfsa.a is the host's core)
# Environment: FSA_TARGET_TOL (default 1e-9), FSA_TARGET_TIMEOUT (seconds per
# QEMU run, default 900).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${1:-build/rel}
OUT=build/target
TOL=${FSA_TARGET_TOL:-1e-9}
QEMU_TIMEOUT=${FSA_TARGET_TIMEOUT:-900}
for t in arm-none-eabi-gcc arm-none-eabi-ar arm-none-eabi-size qemu-system-arm; do
  command -v "$t" >/dev/null || { echo "target-test: $t not found (make target-test installs it)" >&2; exit 1; }
done
[ -f "$B/libfsa.a" ] || { echo "target-test: $B/libfsa.a missing (make lib)" >&2; exit 1; }

M7="-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb"
M7SP="-mcpu=cortex-m7 -mfpu=fpv5-sp-d16 -mfloat-abi=hard -mthumb"
M33="-mcpu=cortex-m33 -mfpu=fpv5-sp-d16 -mfloat-abi=hard -mthumb"
# As the host's core (Makefile CORE_OPT) but -O2, the usual choice on a target.
TFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic -O2 -g -fno-math-errno -ffunction-sections -fdata-sections -Iinclude"
LINK="--specs=rdimon.specs -nostartfiles -Wl,--gc-sections"
HFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic -O2 -g -Iinclude"
PROGRAMS="closed_form:tests/test_closed_form.c governor:tests/test_governor.c capframe:tests/test_capframe.c
governor_scene:tests/target/governor_scene.c control_loop:examples/control_loop.c"

# The targets: name | arch flags | QEMU board (its linker script
# tests/target/<board>.ld) | extra defines | programs run there. The
# Cortex-M7 runs every program; the same core with a single-precision FPU
# and a Cortex-M33 (mps2-an505, secure state, single precision) run the
# closed-form tests and the scene, for what double in software costs.
TARGETS="m7|$M7|mps2-an500||closed_form governor capframe governor_scene control_loop
m7sp|$M7SP|mps2-an500||closed_form governor_scene
m33|$M33|mps2-an505|-DFSA_INSN_TIMER_BASE=0x50000000u|closed_form governor_scene"

build_lib() { # dir, arch flags
  local dir=$1 arch=$2 f
  mkdir -p "$dir/src"
  rm -f "$dir"/src/*.o "$dir/libfsa.a"
  for f in src/*.c; do
    # shellcheck disable=SC2086
    arm-none-eabi-gcc $arch $TFLAGS -c "$f" -o "$dir/src/$(basename "${f%.c}").o"
  done
  arm-none-eabi-ar rcs "$dir/libfsa.a" "$dir"/src/*.o
}

build_elf() { # dir, arch flags, board, defines, name, source
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $2 $TFLAGS $4 -Itests/target -Itests $LINK -T "tests/target/$3.ld" "$6" \
    tests/target/startup.c "$1/libfsa.a" -lm -o "$1/$5.elf"
}

run_qemu() { # board, elf, output
  local rc=0
  timeout "$QEMU_TIMEOUT" qemu-system-arm -M "$1" -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$2" >"$3" 2>&1 || rc=$?
  [ $rc -eq 124 ] && echo "target-test: $2 timed out after $QEMU_TIMEOUT s" >&2
  return $rc
}

# "group: N passed, N failed" of a run; control_loop (no tests) counts its exit status.
counts() { # output, exit status, name
  local l
  l=$(grep -E ': [0-9]+ passed, [0-9]+ failed$' "$1" | tail -1 | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed$/\1 \2/')
  if [ -z "$l" ]; then
    if [ "$3" = control_loop ] && [ "$2" -eq 0 ]; then l="1 0"; else l="0 1"; fi
  elif [ "$2" -ne 0 ] && [ "${l#* }" = 0 ]; then
    l="${l% *} 1" # exited non-zero without a failed test: a fault
  fi
  echo "$l"
}

insn() { # output, what: the instructions per call of that INSN line
  sed -n "s/^INSN $2: \([0-9]*\) .*/\1/p" "$1" | tail -1
}

echo "target-test: $(arm-none-eabi-gcc --version | head -1); $(qemu-system-arm --version | head -1)"
echo "flags: $TFLAGS; newlib + semihosting; qemu-system-arm -icount shift=0"
mkdir -p "$OUT/host"

# The host's runs first: every program, against the host's core.
hp=0; hf=0; bad=0
for p in $PROGRAMS; do
  name=${p%%:*}; src=${p#*:}
  # shellcheck disable=SC2086
  cc $HFLAGS -Itests/target -Itests "$src" "$B/libfsa.a" -lm -o "$OUT/host/$name"
  rc=0; "$OUT/host/$name" >"$OUT/host/$name.out" 2>&1 || rc=$?
  read -r a b <<<"$(counts "$OUT/host/$name.out" $rc "$name")"; hp=$((hp + a)); hf=$((hf + b))
  printf '%-15s host %3d passed %d failed (exit %d)\n' "$name" "$a" "$b" "$rc"
  grep -h '^ERROR' "$OUT/host/$name.out" | head -5 || true
done

tp=0; tf=0
while IFS='|' read -r tgt arch board defs progs; do
  echo
  echo "== $tgt: $arch on $board"
  build_lib "$OUT/$tgt" "$arch"
  for name in $progs; do
    src=$(printf '%s\n' $PROGRAMS | sed -n "s/^$name://p")
    build_elf "$OUT/$tgt" "$arch" "$board" "$defs" "$name" "$src"
    rc=0; run_qemu "$board" "$OUT/$tgt/$name.elf" "$OUT/$tgt/$name.out" || rc=$?
    read -r c d <<<"$(counts "$OUT/$tgt/$name.out" $rc "$name")"; tp=$((tp + c)); tf=$((tf + d))
    printf '%-15s %-5s %3d passed %d failed (exit %d)\n' "$name" "$tgt" "$c" "$d" "$rc"
    grep -h '^ERROR\|FAULT' "$OUT/$tgt/$name.out" | head -5 || true
    awk -v tol="$TOL" -v name="$name ($tgt)" -f scripts/target-compare.awk \
      "$OUT/host/$name.out" "$OUT/$tgt/$name.out" || bad=$((bad + 1))
  done
done <<<"$TARGETS"

echo
echo "instructions (QEMU -icount shift=0; the board's CMSDK timer calibrated by a 2,000,000-instruction loop):"
for tgt in m7 m7sp m33; do
  grep -h '^INSN' "$OUT/$tgt/governor_scene.out" | sed "s/^INSN /  $tgt: /"
done
printf '  %-44s %14s %14s %14s\n' "per call" "M7 fpv5-d16" "M7 fpv5-sp-d16" "M33 fpv5-sp-d16"
for what in "256-point update" "256-point update, exact 3-D model" "drive update (mean)"; do
  a=$(insn "$OUT/m7/governor_scene.out" "$what"); b=$(insn "$OUT/m7sp/governor_scene.out" "$what")
  c=$(insn "$OUT/m33/governor_scene.out" "$what")
  if [ -z "$a" ] || [ -z "$b" ] || [ -z "$c" ]; then
    echo "  $what: no count (see $OUT/*/governor_scene.out)"; bad=$((bad + 1)); continue
  fi
  printf '  %-44s %14d %14d %14d  (%s x, %s x)\n' "$what" "$a" "$b" "$c" \
    "$(awk -v x="$b" -v y="$a" 'BEGIN { printf "%.1f", x / y }')" "$(awk -v x="$c" -v y="$a" 'BEGIN { printf "%.1f", x / y }')"
done
echo "sizes of the Cortex-M7 programs (arm-none-eabi-size, bytes):"
arm-none-eabi-size "$OUT"/m7/*.elf | sed -e "s|$OUT/m7/||" -e 's/^/  /'

echo
echo "host: $hp passed, $hf failed"
echo "compare: $bad difference(s) beyond a relative $TOL or missing counts"
echo "target: $tp passed, $tf failed"
[ "$tf" -eq 0 ] && [ "$hf" -eq 0 ] && [ "$bad" -eq 0 ]
