#!/usr/bin/env bash
# Fail if the core library references an allocator, stdio, exit/abort, or
# defines writable globals (.data/.bss): the core must be heap-, I/O- and
# global-free (README "Guarantees").
#
# References are checked against an allow-list, not a deny-list: every
# function the library calls but does not define must be one of <math.h>
# or the non-allocating <string.h> functions (or, in SANITIZE=1 and
# coverage builds, the instrumentation's runtime). A deny-list misses the
# names a compiler substitutes (fprintf(f, "%c", c) becomes fputc,
# _FORTIFY_SOURCE printf becomes __printf_chk) and the rest of stdio.
set -euo pipefail
lib="$1"
# The objects' own code, not GCC's IR beside it (a release build's objects
# carry both, Makefile CORE_LTO): nm reads an IR object through the LTO
# plugin, whose symbol table lists no local statics, so the object format
# of the code is named.
fmt=$(objdump -f "$lib" | awk '/file format/ { print $NF; exit }')
nm() { command nm --target="$fmt" "$@"; }
defined=$(nm --defined-only "$lib" | awk 'NF == 3 { print $3 }' | sort -u)
undefined=$(nm -u "$lib" | awk 'NF == 2 { print $2 }' | sort -u)
external=$(comm -23 <(printf '%s\n' "$undefined") <(printf '%s\n' "$defined") | sed '/^$/d')
m='acos|asin|atan|atan2|cos|sin|tan|sincos|cosh|sinh|tanh|acosh|asinh|atanh|exp|exp2|expm1'
m+='|log|log10|log1p|log2|logb|ilogb|pow|sqrt|cbrt|hypot|fabs|ceil|floor|round|lround|llround'
m+='|trunc|rint|lrint|llrint|nearbyint|fmod|remainder|remquo|copysign|nan|fmin|fmax|fdim|fma'
m+='|frexp|ldexp|modf|scalbn|scalbln|erf|erfc|tgamma|lgamma|nextafter|nexttoward'
m+='|__fpclassify|__isnan|__isinf|__finite|__signbit'
allowed="^(($m)[fl]?"
allowed+='|mem(cpy|move|set|cmp|chr)|__(memcpy|memmove|memset)_chk'
allowed+='|str(len|nlen|cmp|ncmp|chr|rchr|str|spn|cspn|pbrk)'
allowed+='|__stack_chk_fail|__stack_chk_guard|_GLOBAL_OFFSET_TABLE_'
allowed+='|__(asan|ubsan|lsan|sanitizer|gcov)_.*)$'
forbidden='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|valloc|strdup|strndup'
forbidden+='|exit|_exit|_Exit|abort|quick_exit|atexit|stdin|stdout|stderr|.*printf.*|.*scanf.*'
forbidden+='|f?puts|f?putc|putchar|f?getc|getchar|fgets|gets|fopen|freopen|fdopen|fclose|fread|fwrite'
forbidden+='|fflush|fseek|ftell|rewind|perror|setvbuf|setbuf|tmpfile|remove|rename|open|read|write)(_unlocked|_chk)?$'
bad_refs=$(printf '%s\n' "$external" | grep -E "$forbidden" | tr '\n' ' ' || true)
other_refs=$(printf '%s\n' "$external" | grep -vE "$forbidden" | grep -vE "$allowed" | tr '\n' ' ' || true)
globals=$(nm "$lib" | awk '$2 ~ /^[BbDdCc]$/ {print $3}' | sort -u || true)
if [ -n "$bad_refs" ] || [ -n "$other_refs" ] || [ -n "$globals" ]; then
  [ -n "$bad_refs" ] && echo "check-core: FAIL: core references an allocator, stdio or exit: $bad_refs"
  [ -n "$other_refs" ] && echo "check-core: FAIL: core references functions outside <math.h> and <string.h>: $other_refs"
  [ -n "$globals" ] && echo "check-core: FAIL: core defines writable globals: $globals"
  exit 1
fi
echo "check-core: $(basename "$lib") references no allocator, stdio or exit (only <math.h> and <string.h>:" \
     "$(printf '%s\n' "$external" | grep -vE '^__(asan|ubsan|lsan|sanitizer|gcov)_' | tr '\n' ' ' | sed 's/ $//')), and has no writable globals"
