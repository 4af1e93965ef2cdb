#!/usr/bin/env bash
# afm-synth: --help, bad usage, one small room end to end (files written, the
# label file holds regions and expanded poses, the scan reloads), the same
# seed writes the same bytes, and the benchmark table on one room per kind.
set -eu
bin=${AFM_BUILD:-build}/bin/afm-synth
scene=${AFM_BUILD:-build}/bin/afm-scene
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin" --help | grep "usage: afm-synth" >/dev/null
"$bin" --help | grep -- "--benchmark" >/dev/null
set +e
"$bin" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no --out should exit 2"; exit 1; }
"$bin" --kind garage --out "$tmp/x" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad kind should exit 2"; exit 1; }
"$bin" --seed -3 --out "$tmp/x" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad seed should exit 2"; exit 1; }
"$bin" --out "$tmp/a" --benchmark "$tmp/b" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "both modes should exit 2"; exit 1; }
"$bin" --camera-frame --out "$tmp/x" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--camera-frame alone should exit 2"; exit 1; }
"$bin" --single-view 1 --benchmark "$tmp/b" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--single-view --benchmark should exit 2"; exit 1; }
msg=$("$bin" -q --single-view 99999 --out "$tmp/x" 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$msg" | grep -q "single_view 99999, but the walk has frames 0-" ||
  { echo "a frame past the walk: $rc $msg"; exit 1; }
set -e

"$bin" --kind living --seed 3 --out "$tmp/room" 2> "$tmp/log"
grep -q "living seed 3" "$tmp/log"
for f in room.ply room.pcd labels.json plan.png; do [ -s "$tmp/room/$f" ] || { echo "missing $f"; exit 1; }; done
head -c 3 "$tmp/room/room.ply" | grep -q ply
grep -q "binary_little_endian" "$tmp/room/room.ply"
grep -aq "DATA binary" "$tmp/room/room.pcd"
grep -q '"sitting-relaxing"' "$tmp/room/labels.json"
grep -q '"hips"' "$tmp/room/labels.json"
# The scan loads back as a scene.
"$scene" "$tmp/room/room.ply" | grep -q "floor"

# Same seed, same bytes.
"$bin" -q --kind living --seed 3 --no-pcd --out "$tmp/again"
cmp "$tmp/room/room.ply" "$tmp/again/room.ply"
cmp "$tmp/room/labels.json" "$tmp/again/labels.json"

# The benchmark table, one room per kind.
"$bin" -q --benchmark "$tmp/bench" --count 1 --no-ply --no-pcd > "$tmp/table"
cat "$tmp/table"
grep -q "over 4 synthetic rooms" "$tmp/table"
for a in sitting-relaxing sitting-working standing-working; do
  grep -Eq "^$a +[0-9]+ +[0-9]+ +1:[0-9]+$" "$tmp/table" || { echo "no row for $a"; exit 1; }
done
for d in office-00 living-00 workshop-00 kitchen-00; do [ -s "$tmp/bench/$d/labels.json" ] || { echo "missing $d"; exit 1; }; done
