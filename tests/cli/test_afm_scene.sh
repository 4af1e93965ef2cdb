#!/usr/bin/env bash
# afm-scene: --help, bad usage, a bad file, a generated scan round trip
# (PLY written by the library), a raised seat found, a tilted floor levelled (--level,
# --save-cloud) and warned about without it, and the real ScanNet scan when
# present.
set -eu
bin=${AFM_BUILD:-build}/bin/afm-scene
data=${AFM_SHARED_DATA:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin" --help | grep "usage: afm-scene" >/dev/null
set +e
"$bin" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no SCAN should exit 2"; exit 1; }
"$bin" --resolution abc x.ply >/dev/null 2>&1; [ $? -eq 2 ] || { echo "bad number should exit 2"; exit 1; }
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n' > "$tmp/bad.ply"
msg=$("$bin" "$tmp/bad.ply" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] || { echo "bad file should exit 1, got $rc"; exit 1; }
echo "$msg" | grep -q "bad.ply" || { echo "error should name the file: $msg"; exit 1; }

# A small room as ASCII PCD: floor at 0.02 and one box; floor must be found.
{
  echo "VERSION 0.7"; echo "FIELDS x y z"; echo "SIZE 4 4 4"; echo "TYPE F F F"; echo "COUNT 1 1 1"
  n=0; pts=""
  for i in $(seq 0 59); do for j in $(seq 0 49); do pts+="$(awk -v i=$i -v j=$j 'BEGIN{printf "%.3f %.3f 0.02", 0.01+i*0.05, 0.01+j*0.05}')"$'\n'; n=$((n+1)); done; done
  echo "WIDTH $n"; echo "HEIGHT 1"; echo "VIEWPOINT 0 0 0 1 0 0 0"; echo "POINTS $n"; echo "DATA ascii"; printf '%s' "$pts"
} > "$tmp/floor.pcd"
"$bin" --json -o "$tmp/out" "$tmp/floor.pcd" > "$tmp/floor.json"
grep -q '"points": 3000' "$tmp/floor.json"
grep -Eq '"floor_z": 0\.0[12]' "$tmp/floor.json" || { echo "floor not at 0.02: $(cat "$tmp/floor.json")"; exit 1; }
for f in height distance normals; do [ -s "$tmp/out/$f.png" ] || { echo "missing $f.png"; exit 1; }; done
grep -q '"seats": \[\]' "$tmp/floor.json" || { echo "a bare floor has no seat: $(cat "$tmp/floor.json")"; exit 1; }

# The floor with a bar stool's seat (0.36 m square, 0.75 m high): one raised
# seat, 0.73 m over the floor, in the text and the JSON.
awk 'BEGIN { n = 3000 + 19 * 19; print "ply\nformat ascii 1.0\nelement vertex " n "\nproperty float x\nproperty float y\nproperty float z\nend_header"
  for (i = 0; i < 60; i++) for (j = 0; j < 50; j++) printf "%.3f %.3f 0.02\n", 0.01 + i * 0.05, 0.01 + j * 0.05
  for (i = 0; i < 19; i++) for (j = 0; j < 19; j++) printf "%.3f %.3f 0.75\n", 1.22 + i * 0.02, 1.02 + j * 0.02 }' > "$tmp/stool.ply"
"$bin" "$tmp/stool.ply" > "$tmp/stool.txt"
grep -q "seats      1 raised" "$tmp/stool.txt" || { echo "the stool is not a raised seat: $(cat "$tmp/stool.txt")"; exit 1; }
grep -q "sitting-working .*, 4 levels" "$tmp/stool.txt" || { echo "no seat level for sitting-working: $(cat "$tmp/stool.txt")"; exit 1; }
"$bin" --json "$tmp/stool.ply" | grep -Eq '"seats": \[\{"height": 0\.7[2-4]' || { echo "stool height wrong in JSON"; exit 1; }

# The same floor tilted 5 degrees about y: a warning without --level; with
# it the floor is levelled, the saved cloud is level, and the warning gone.
awk 'BEGIN { t = 5 * atan2(1, 1) / 45; print "ply\nformat ascii 1.0\nelement vertex 3000\nproperty float x\nproperty float y\nproperty float z\nend_header"
  for (i = 0; i < 60; i++) for (j = 0; j < 50; j++) { x = 0.01 + i * 0.05; printf "%.5f %.5f %.5f\n", x * cos(t), 0.01 + j * 0.05, x * sin(t) + 0.02 } }' > "$tmp/tilted.ply"
"$bin" "$tmp/tilted.ply" > /dev/null 2> "$tmp/tilted.err"
grep -q "warning: the floor of .*tilted.ply is 5.0 degrees off level" "$tmp/tilted.err" || { echo "no tilt warning: $(cat "$tmp/tilted.err")"; exit 1; }
"$bin" --level --save-cloud "$tmp/levelled.ply" "$tmp/tilted.ply" > /dev/null 2> "$tmp/level.err"
grep -q "levelled .*tilted.ply: its floor was 5.00 degrees off level (3000 floor points)" "$tmp/level.err" || { echo "not levelled: $(cat "$tmp/level.err")"; exit 1; }
grep -q "levelling transform" "$tmp/level.err"
"$bin" --json "$tmp/levelled.ply" > "$tmp/levelled.json" 2> "$tmp/levelled.err"
[ ! -s "$tmp/levelled.err" ] || { echo "the levelled cloud still warns: $(cat "$tmp/levelled.err")"; exit 1; }
grep -q '"points": 3000' "$tmp/levelled.json"
# Nothing to level on: a clear error, exit 1.
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n' > "$tmp/two.ply"
set +e
msg=$("$bin" --level "$tmp/two.ply" 2>&1); rc=$?
set -e
[ $rc -eq 1 ] || { echo "--level on two points should exit 1, got $rc"; exit 1; }
echo "$msg" | grep -q "cannot level: levelling: the cloud has 2 points" || { echo "unclear error: $msg"; exit 1; }

scan=$data/scannet-scene0470_00/scene0470_00_vh_clean_2.ply
if [ -f "$scan" ]; then
  "$bin" --json "$scan" > "$tmp/scannet.json"
  grep -q '"normals": "cloud"' "$tmp/scannet.json"
  grep -Eq '"floor_z": 0\.0[0-9]' "$tmp/scannet.json" || { echo "ScanNet floor off: $(cat "$tmp/scannet.json")"; exit 1; }
else
  echo "ScanNet scan absent at $scan: checked the synthetic scan only"
fi
