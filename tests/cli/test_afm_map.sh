#!/usr/bin/env bash
# afm-map: --help, bad usage, a bad model, the map of a synthetic office
# with the default model (every output file, and the seats of the room found
# as sitting-working skeletons), the same with --region, and the ScanNet
# scan when present.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${AFM_BUILD:-build}/bin
model=$root/data/models/default.afm
data=${AFM_SHARED_DATA:-$(cd "$root/.." && pwd)/shared/data}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin/afm-map" --help | grep "usage: afm-map" >/dev/null
set +e
"$bin/afm-map" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no arguments should exit 2"; exit 1; }
"$bin/afm-map" -o "$tmp/x" scan.ply >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no --model should exit 2"; exit 1; }
"$bin/afm-map" -m "$model" -o "$tmp/x" --region 1,2,3 scan.ply >/dev/null 2>&1
[ $? -eq 2 ] || { echo "bad --region should exit 2"; exit 1; }
echo "afm-model 1" > "$tmp/bad.afm"
msg=$("$bin/afm-map" -m "$tmp/bad.afm" -o "$tmp/x" scan.ply 2>&1); rc=$?
set -e
[ $rc -eq 1 ] || { echo "a bad model should exit 1, got $rc"; exit 1; }
echo "$msg" | grep -q "bad.afm" || { echo "the error should name the model: $msg"; exit 1; }

"$bin/afm-synth" -q --kind office --seed 3 --no-ply --out "$tmp/room"
"$bin/afm-map" -m "$model" -o "$tmp/map" --check-collisions "$tmp/room/room.pcd" > "$tmp/log"
cat "$tmp/log"
for f in skeletons.json skeletons.png skeletons.ply; do [ -s "$tmp/map/$f" ] || { echo "missing $f"; exit 1; }; done
for a in sitting-relaxing sitting-working standing-working; do
  for f in "$a.grid" "$a-likelihood.png" "$a-score.png"; do
    [ -s "$tmp/map/$f" ] || { echo "missing $f"; exit 1; }
  done
  head -1 "$tmp/map/$a.grid" | grep -qx "afm-grid 1"
done
grep -q '"format": "afm-skeletons 1"' "$tmp/map/skeletons.json"
# The office has desks with chairs: the default model must find seated workers.
n=$(sed -n 's/^ *sitting-working *[0-9]* positive cells, *\([0-9]*\) skeletons.*/\1/p' "$tmp/log")
[ "${n:-0}" -ge 3 ] || { echo "expected at least 3 sitting-working skeletons, got '${n:-}'"; exit 1; }
head -c 1000 "$tmp/map/skeletons.ply" | grep -aq "^element edge "

# A region: a smaller grid, same format.
"$bin/afm-map" -q -m "$model" -o "$tmp/part" --region 0,0,2,2 --no-pictures "$tmp/room/room.pcd"
[ -s "$tmp/part/sitting-working.grid" ] && [ ! -e "$tmp/part/skeletons.png" ]
sed -n 3p "$tmp/part/sitting-working.grid" | grep -q '"nx": 20, "ny": 20' ||
  { echo "region grid should be 20 x 20: $(sed -n 3p "$tmp/part/sitting-working.grid" | head -c 200)"; exit 1; }

scan=$data/scannet-scene0470_00/scene0470_00_vh_clean_2.ply
if [ -f "$scan" ]; then
  "$bin/afm-map" -m "$model" -o "$tmp/scannet" --no-pictures "$scan"
  [ -s "$tmp/scannet/skeletons.json" ]
else
  echo "ScanNet scan absent at $scan: mapped the synthetic room only"
fi
