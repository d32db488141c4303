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
# The scene runs again with the core built for a single-precision FPU
# (-mfpu=fpv5-sp-d16: every double operation in software) for its cost.
#
# Prints, per program, the test counts on both sides and the comparison, then
#   target: N passed, N failed       (the Cortex-M7 runs; control_loop counts one)
#   host: N passed, N failed
# and the instructions per update. Exits non-zero on any failure, any
# difference beyond TOL, a fault or a QEMU timeout.
#
# Usage: scripts/target-test.sh [BUILD]    (make target-test: BUILD = build/rel,
#                                           whose libfsa.a is the host's core)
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
# As the host's core (Makefile CORE_OPT) but -O2, the usual choice on a target.
TFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic -O2 -g -fno-math-errno -ffunction-sections -fdata-sections -Iinclude"
LINK="--specs=rdimon.specs -nostartfiles -Wl,--gc-sections -T tests/target/mps2-an500.ld"
HFLAGS="-std=c99 -Wall -Wextra -Werror -pedantic -O2 -g -Iinclude"
PROGRAMS="closed_form:tests/test_closed_form.c governor:tests/test_governor.c capframe:tests/test_capframe.c
governor_scene:tests/target/governor_scene.c control_loop:examples/control_loop.c"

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

build_elf() { # dir, arch flags, name, source
  # shellcheck disable=SC2086
  arm-none-eabi-gcc $2 $TFLAGS -Itests/target -Itests $LINK "$4" tests/target/startup.c \
    "$1/libfsa.a" -lm -o "$1/$3.elf"
}

run_qemu() { # elf, output
  local rc=0
  timeout "$QEMU_TIMEOUT" qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$1" >"$2" 2>&1 || rc=$?
  [ $rc -eq 124 ] && echo "target-test: $1 timed out after $QEMU_TIMEOUT s" >&2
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

mkdir -p "$OUT/host" "$OUT/m7" "$OUT/m7sp"
echo "target-test: $(arm-none-eabi-gcc --version | head -1); $(qemu-system-arm --version | head -1)"
echo "target: Cortex-M7 ($M7), $TFLAGS, newlib + semihosting; qemu-system-arm -M mps2-an500 -icount shift=0"
build_lib "$OUT/m7" "$M7"

tp=0; tf=0; hp=0; hf=0; bad=0
for p in $PROGRAMS; do
  name=${p%%:*}; src=${p#*:}
  # shellcheck disable=SC2086
  cc $HFLAGS -Itests/target -Itests "$src" "$B/libfsa.a" -lm -o "$OUT/host/$name"
  build_elf "$OUT/m7" "$M7" "$name" "$src"
  hrc=0; "$OUT/host/$name" >"$OUT/host/$name.out" 2>&1 || hrc=$?
  trc=0; run_qemu "$OUT/m7/$name.elf" "$OUT/m7/$name.out" || trc=$?
  read -r a b <<<"$(counts "$OUT/host/$name.out" $hrc "$name")"; hp=$((hp + a)); hf=$((hf + b))
  read -r c d <<<"$(counts "$OUT/m7/$name.out" $trc "$name")"; tp=$((tp + c)); tf=$((tf + d))
  printf '%-15s host %3d passed %d failed (exit %d) | Cortex-M7 %3d passed %d failed (exit %d)\n' \
    "$name" "$a" "$b" "$hrc" "$c" "$d" "$trc"
  grep -h '^ERROR\|FAULT' "$OUT/host/$name.out" "$OUT/m7/$name.out" | head -5 || true
  awk -v tol="$TOL" -v name="$name" -f scripts/target-compare.awk "$OUT/host/$name.out" "$OUT/m7/$name.out" || bad=$((bad + 1))
done

# The single-precision FPU: the core and the scene again, double in software.
echo
echo "single-precision FPU ($M7SP): the governor scene"
build_lib "$OUT/m7sp" "$M7SP"
build_elf "$OUT/m7sp" "$M7SP" governor_scene tests/target/governor_scene.c
src=0; run_qemu "$OUT/m7sp/governor_scene.elf" "$OUT/m7sp/governor_scene.out" || src=$?
read -r c d <<<"$(counts "$OUT/m7sp/governor_scene.out" $src governor_scene)"
printf '%-15s Cortex-M7 SP %3d passed %d failed (exit %d)\n' governor_scene "$c" "$d" "$src"
awk -v tol="$TOL" -v name="governor_scene (SP FPU)" -f scripts/target-compare.awk \
  "$OUT/host/governor_scene.out" "$OUT/m7sp/governor_scene.out" || bad=$((bad + 1))
[ "$d" -eq 0 ] && [ "$src" -eq 0 ] || bad=$((bad + 1))

echo
echo "instructions (QEMU -icount shift=0, CMSDK timer calibrated by a 2,000,000-instruction loop):"
dp=$(sed -n 's/^INSN 256-point update: \([0-9]*\) .*/\1/p' "$OUT/m7/governor_scene.out" | tail -1)
sp=$(sed -n 's/^INSN 256-point update: \([0-9]*\) .*/\1/p' "$OUT/m7sp/governor_scene.out" | tail -1)
grep -h '^INSN' "$OUT/m7/governor_scene.out" | sed 's/^INSN /  fpv5-d16:    /'
grep -h '^INSN' "$OUT/m7sp/governor_scene.out" | sed 's/^INSN /  fpv5-sp-d16: /'
if [ -n "$dp" ] && [ -n "$sp" ]; then
  echo "  256-point update: $dp instructions with the double-precision FPU, $sp with a single-precision one" \
       "($(awk -v a="$sp" -v b="$dp" 'BEGIN { printf "%.1f", a / b }')x)"
else
  echo "  256-point update: no count (see $OUT/m7*/governor_scene.out)"; bad=$((bad + 1))
fi
echo "sizes of the Cortex-M7 programs (arm-none-eabi-size, bytes):"
arm-none-eabi-size "$OUT"/m7/*.elf | sed -e "s|$OUT/m7/||" -e 's/^/  /'

echo
echo "host: $hp passed, $hf failed"
echo "compare: $bad program(s) differ beyond a relative $TOL"
echo "target: $tp passed, $tf failed"
[ "$tf" -eq 0 ] && [ "$hf" -eq 0 ] && [ "$bad" -eq 0 ]
