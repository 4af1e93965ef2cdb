#!/usr/bin/env bash
# The modules of lib/src include each other one way only (issue #18,
# docs/architecture.md "Inside the library"): every `#include "X/..."` of a
# file in lib/src/M/ names M itself or a module of a lower layer of that
# document's table; every folder of lib/src has a row there; and the graph
# of the includes has no cycle (tsort). Then the same check, run on two
# small made-up trees, must pass the one and fail the other (a cycle), so
# that a check that has gone blind does not pass.
set -eu
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# check SRC DOC: prints what is wrong, and returns 1 if anything is.
check() {
  local src=$1 doc=$2 bad=0 m f x line
  # "| 3 | `features`, `plan` | ..." -> "features 3", "plan 3"
  declare -A layer=()
  while read -r m n; do layer[$m]=$n; done < <(
    grep -E '^\| *[0-9]+ *\|' "$doc" | awk -F'|' '{ n = $2 + 0; s = $3;
      while (match(s, /`[a-z0-9_]+`/)) { print substr(s, RSTART + 1, RLENGTH - 2), n; s = substr(s, RSTART + RLENGTH) } }')
  if [ ${#layer[@]} -eq 0 ]; then echo "$doc: no table of layers"; return 1; fi
  : > "$tmp/edges"
  for d in "$src"/*/; do
    m=$(basename "$d")
    if [ -z "${layer[$m]:-}" ]; then echo "lib/src/$m: no layer in $doc"; bad=1; continue; fi
    echo "$m $m" >> "$tmp/edges" # every module is a node
    while IFS= read -r line; do
      f=${line%%:*}
      x=$(sed -E 's/^[^"]*"([^"]*)".*/\1/' <<<"${line#*:}")
      case $x in
        ../*|*/../*) echo "$f: #include \"$x\" climbs out of its folder"; bad=1; continue ;;
        */*) x=${x%%/*} ;;
        *) continue ;; # a file of the same folder
      esac
      [ -d "$src/$x" ] || continue # afm/ (the public API), afm_support/
      [ "$x" = "$m" ] && continue
      echo "$m $x" >> "$tmp/edges"
      if [ -z "${layer[$x]:-}" ]; then continue; fi # reported above
      if [ "${layer[$x]}" -ge "${layer[$m]}" ]; then
        echo "$f: $m (layer ${layer[$m]}) includes \"${line#*\"}, of $x (layer ${layer[$x]})"
        bad=1
      fi
    done < <(grep -rHE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$d" || true)
  done
  if ! tsort "$tmp/edges" > /dev/null 2> "$tmp/tsort"; then
    echo "the includes between modules have a cycle:"
    sed 's/^/  /' "$tmp/tsort"
    bad=1
  fi
  return $bad
}

doc=docs/architecture.md
if ! check lib/src "$doc"; then
  echo "FAIL: the includes of lib/src break the layers of $doc"
  exit 1
fi
edges=$(awk '$1 != $2' "$tmp/edges" | sort -u | wc -l)
modules=$(ls -d lib/src/*/ | wc -l)

# The check itself: a tree that keeps to its table, and one with a cycle.
mkdir -p "$tmp/t/low" "$tmp/t/high"
printf '| 1 | `low` | x |\n| 2 | `high` | x |\n' > "$tmp/t.md"
printf '#include "low/a.h"\n#include "afm/map.h"\n#include "b.h"\n' > "$tmp/t/high/b.cpp"
printf '#include "a.h"\n' > "$tmp/t/low/a.cpp"
if ! check "$tmp/t" "$tmp/t.md" > "$tmp/out"; then
  echo "FAIL: the check rejects a tree that keeps to its layers:"; cat "$tmp/out"; exit 1
fi
printf '#include "high/b.h"\n' > "$tmp/t/low/a.cpp"
if check "$tmp/t" "$tmp/t.md" > "$tmp/out"; then
  echo "FAIL: the check passes a tree with a cycle (low <-> high)"; exit 1
fi
grep -q 'cycle' "$tmp/out" || { echo "FAIL: no cycle reported for low <-> high:"; cat "$tmp/out"; exit 1; }

echo "PASS: $modules modules of lib/src, $edges include edges between them, each one layer down or more; no cycle"
