#!/usr/bin/env bash
# libafm.so exports the public C API and nothing else (issue #18): every
# symbol it defines for the dynamic linker is afm_*, marked AFM_API
# (afm/common.h) — the C++ inside, afm_support and the template code of
# Eigen, OpenCV, OctoMap and the standard library stay hidden
# (-fvisibility=hidden, lib/libafm.map) — and every AFM_API function the
# public headers declare is there, and no other.
set -eu
cd "$(dirname "$0")/../.."
if [ "${SAN:-0}" != 0 ]; then echo "skipped under SAN (the sanitizers add symbols of their own)"; exit 77; fi
so=${AFM_BUILD:-build}/lib/libafm.so
[ -f "$so" ] || { echo "$so was not built"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Not even the linker's own (_edata, _end, __bss_start): lib/libafm.map
# makes every symbol but afm_* local.
nm -D --defined-only "$so" | awk '{ print $NF }' | sort -u > "$tmp/exported"
grep -Ev "^afm_" "$tmp/exported" > "$tmp/stray" || true
if [ -s "$tmp/stray" ]; then
  echo "$so exports $(wc -l < "$tmp/stray") symbols beyond afm_*, e.g.:"
  head -n 20 "$tmp/stray" | c++filt
  exit 1
fi

# Every AFM_API function of the headers is exported (a definition that
# misses its header's declaration would be hidden).
grep -ho 'AFM_API[^;(]*\bafm_[a-z0-9_]*(' lib/include/afm/*.h | sed -E 's/.*\b(afm_[a-z0-9_]*)\($/\1/' | sort -u \
  > "$tmp/declared"
[ "$(wc -l < "$tmp/declared")" -gt 100 ] || { echo "found only $(wc -l < "$tmp/declared") AFM_API declarations"; exit 1; }
missing=$(comm -23 "$tmp/declared" <(grep '^afm_' "$tmp/exported") || true)
if [ -n "$missing" ]; then
  echo "declared AFM_API but not exported by $so:"
  echo "$missing"
  exit 1
fi
# And nothing is exported that no header declares.
extra=$(comm -13 "$tmp/declared" <(grep '^afm_' "$tmp/exported") || true)
if [ -n "$extra" ]; then
  echo "exported by $so but declared in no public header:"
  echo "$extra"
  exit 1
fi
echo "$so: $(wc -l < "$tmp/declared") afm_* functions exported, nothing else"
