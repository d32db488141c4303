#!/usr/bin/env bash
# Run each libFuzzer target for a bounded time, one after another:
#   scripts/fuzz.sh BUILD_DIR SECONDS TARGET...
# BUILD_DIR/fuzz_TARGET is the binary; tests/fuzz/TARGET/ the checked-in
# seeds, copied to BUILD_DIR/corpus/TARGET (new inputs go there, so the
# repository's seeds stay small). -timeout catches hangs (10 s for one
# input), -rss_limit_mb memory blow-ups; a crash, a sanitizer report or a
# violated property (abort) leaves BUILD_DIR/artifacts/TARGET/crash-* and
# fails. Prints one line per target: executions, rate, corpus size.
set -uo pipefail
bdir="$1"; secs="$2"; shift 2
fail=0; summary=()
for t in "$@"; do
  bin="$bdir/fuzz_$t" corpus="$bdir/corpus/$t" art="$bdir/artifacts/$t/" log="$bdir/fuzz_$t.log"
  mkdir -p "$corpus" "$art"
  [ -d "tests/fuzz/$t" ] && cp -n tests/fuzz/"$t"/* "$corpus"/ 2>/dev/null
  echo "== fuzz_$t: ${secs} s"
  "$bin" "$corpus" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -print_final_stats=1 -artifact_prefix="$art" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  units=$(find "$corpus" -type f | wc -l)
  if [ "$rc" -ne 0 ]; then
    fail=1
    tail -40 "$log"
    summary+=("fuzz_$t: FAILED (rc $rc, see $log and $art)")
  else
    summary+=("fuzz_$t: ${execs:-?} executions (${rate:-?}/s), corpus $units")
  fi
done
echo
printf '%s\n' "${summary[@]}"
exit $fail
