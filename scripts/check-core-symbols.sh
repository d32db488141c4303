#!/usr/bin/env bash
# Fail if the core library references an allocator, stdio, exit/abort, or
# defines writable globals (.data/.bss): the core must be heap-, I/O- and
# global-free (README "Guarantees").
set -euo pipefail
lib="$1"
bad_refs=$(nm -u "$lib" | awk '{print $2}' | grep -E '^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|puts|fputs|putchar|fopen|fclose|fwrite|fread|fflush|perror|exit|_exit|abort|stdout|stderr|stdin)$' | sort -u || true)
globals=$(nm "$lib" | awk '$2 ~ /^[BbDdCc]$/ {print $3}' | sort -u || true)
if [ -n "$bad_refs" ] || [ -n "$globals" ]; then
  [ -n "$bad_refs" ] && echo "check-core: FAIL: core references: $bad_refs"
  [ -n "$globals" ] && echo "check-core: FAIL: core defines writable globals: $globals"
  exit 1
fi
echo "check-core: libfsa.a references no allocator, stdio or exit, and has no writable globals"
