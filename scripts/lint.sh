#!/usr/bin/env bash
# Static analysis of src/, ports/ and tools/ (C and C++): cppcheck, then
# clang-tidy with the checked-in .clang-tidy (warnings are errors). Fails
# on any finding; false positives are suppressed inline with a comment
# saying why. The LCM code lcm-gen writes into build/ is not analysed (its
# headers are included from there, so they are generated first). Every
# core file is analysed (src/*.c), and the tests' outside programs.
set -uo pipefail
cd "$(dirname "$0")/.."
FSA_EXTRA_PKGS="cppcheck clang-tidy" scripts/install-deps.sh
make --no-print-directory build/rel/lcmgen/.stamp >/dev/null
jobs=$(nproc)
mapfile -t c_files < <(ls src/*.c ports/*/*.c tools/*.c tests/install/*.c)
mapfile -t cxx_files < <(ls tools/*.cpp tests/install/*.cpp)
inc=(-Iinclude -Iports/file -Iports/lcm -Iports/can -Ibuild/rel/lcmgen -Itools)
fail=0

echo "== cppcheck (${#c_files[@]} C, ${#cxx_files[@]} C++ files)"
if ! cppcheck -q -j "$jobs" --error-exitcode=1 --inline-suppr \
      --enable=warning,portability,performance --std=c99 "${inc[@]}" \
      -D__linux__ -DFSA_GOV_MAP_DIM=256 --suppress=missingIncludeSystem \
      "${c_files[@]}" "${cxx_files[@]}"; then
  fail=1
fi

echo "== clang-tidy"
tidy() {
  case "$1" in
    *.cpp) clang-tidy-14 -quiet "$1" -- -std=c++17 -I/usr/include/eigen3 "${inc[@]}" ;;
    *)     clang-tidy-14 -quiet "$1" -- -std=c99 -D_DEFAULT_SOURCE "${inc[@]}" ;;
  esac
}
export -f tidy; export inc_s="${inc[*]}"
log=$(mktemp); trap 'rm -f "$log"' EXIT
printf '%s\n' "${c_files[@]}" "${cxx_files[@]}" |
  xargs -P "$jobs" -I{} bash -c 'inc=($inc_s); tidy "$1" >"$2.$$.$RANDOM" 2>&1 || echo "FAIL $1" >>"$2"' _ {} "$log"
cat "$log".* 2>/dev/null | grep -v "warnings generated\|^Suppressed\|^Use -header-filter\|NOLINT" || true
rm -f "$log".*
if [ -s "$log" ]; then
  cat "$log"
  fail=1
fi
[ "$fail" -eq 0 ] && echo "lint: clean" || echo "lint: findings (above)"
exit "$fail"
