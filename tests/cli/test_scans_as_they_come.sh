#!/usr/bin/env bash
# Scans as they come (issue #23): a depth camera's frame (x right, y down,
# z forward), a cloud with no floor and a tilted real scan each get a
# warning that says what is wrong and what to do; --up and --level fix the
# first, and afm-map writes the transform next to the map (level.json).
# Synthetic clouds need nothing outside the repository; scene0004_00 (16
# degrees off level) is checked when ../shared is present.
set -eu
cd "$(dirname "$0")/../.."
build=${AFM_BUILD:-build}
data=${AFM_SHARED_DATA:-../shared/data}
model=data/models/default.afm
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# One frame of a synthetic office's walk, as the camera's driver gives it.
"$build/bin/afm-synth" -q --kind office --seed 11 --single-view 25 --camera-frame --out "$tmp/cam"
cam=$tmp/cam/room.pcd
"$build/bin/afm-map" -q --no-pictures -m "$model" -o "$tmp/m0" "$cam" 2> "$tmp/m0.err"
grep -q "warning: no floor of .*room.pcd faces +z, but one faces -y: if the cloud is in a camera.s frame .*run with --up -y --level" "$tmp/m0.err" ||
  { echo "a camera frame should be named as such:"; cat "$tmp/m0.err"; exit 1; }
grep -q '"floor_tilt_degrees": null' "$tmp/m0/level.json" || { echo "no floor, yet a tilt:"; cat "$tmp/m0/level.json"; exit 1; }
"$build/bin/afm-scene" "$cam" 2> /dev/null | grep -q "floor .*no floor plane found" || { echo "afm-scene reports a floor plane"; exit 1; }

# --up -y --level: turned, levelled, no warning, and the transform written.
"$build/bin/afm-map" --no-pictures --up -y --level -m "$model" -o "$tmp/m1" "$cam" > "$tmp/m1.out" 2> "$tmp/m1.err"
! grep -q warning "$tmp/m1.err" || { echo "still a warning after --up -y --level:"; cat "$tmp/m1.err"; exit 1; }
grep -q "turned .*room.pcd so that its -y axis is up" "$tmp/m1.err"
grep -q "turning and levelling transform (output = T · scan)" "$tmp/m1.err"
grep -q '"up": "-y"' "$tmp/m1/level.json" && grep -q '"levelled": true' "$tmp/m1/level.json" ||
  { echo "level.json does not say what was done:"; cat "$tmp/m1/level.json"; exit 1; }
# The camera was 1.2-1.7 m up (afm-synth) at the frame's origin, which the
# transform takes to its translation: it stands that far over the floor
# afm-map found in the levelled frame.
floor=$(sed -n 's/.*floor at z = \([-0-9.]*\) m.*/\1/p' "$tmp/m1.out")
cam_z=$(sed -n 's/.*"transform": \[\(.*\)\].*/\1/p' "$tmp/m1/level.json" | awk -F', ' '{ print $12 }')
awk -v f="$floor" -v c="$cam_z" 'BEGIN { h = c - f; if (!(h >= 1.15 && h <= 1.75)) { print "camera " h " m over the floor"; exit 1 } }'
# Saved levelled, the cloud is level: no warning.
"$build/bin/afm-scene" --up -y --level --save-cloud "$tmp/level.pcd" "$cam" > /dev/null 2>&1
"$build/bin/afm-scene" "$tmp/level.pcd" > /dev/null 2> "$tmp/level.err"
! grep -q warning "$tmp/level.err" || { echo "the levelled cloud still warns:"; cat "$tmp/level.err"; exit 1; }

# A bad --up is bad usage, naming the axis.
set +e
msg=$("$build/bin/afm-map" -q -m "$model" -o "$tmp/m2" --up w "$cam" 2>&1); rc=$?
set -e
[ $rc -eq 2 ] && echo "$msg" | grep -q "up axis 'w'" || { echo "--up w: $rc $msg"; exit 1; }

# A cloud with no floor at all (a ball of points): said so.
awk 'BEGIN { n = 3000; print "ply\nformat ascii 1.0\nelement vertex " n
  print "property float x\nproperty float y\nproperty float z\nend_header"
  for (k = 0; k < n; ++k) { b = atan2(sqrt(1 - (1 - 2 * (k + 0.5) / n)^2), 1 - 2 * (k + 0.5) / n); a = 0.7 * k
    printf "%.4f %.4f %.4f\n", sin(b) * cos(a), sin(b) * sin(a), 1.5 + cos(b) } }' > "$tmp/ball.ply"
"$build/bin/afm-scene" "$tmp/ball.ply" > /dev/null 2> "$tmp/ball.err"
grep -q "warning: no floor found in .*ball.ply .*if +z is not up, say which axis is: --up AXIS" "$tmp/ball.err" ||
  { echo "no floor, no warning:"; cat "$tmp/ball.err"; exit 1; }
set +e
"$build/bin/afm-scene" --level "$tmp/ball.ply" > /dev/null 2> "$tmp/ball2.err"; rc=$?
set -e
[ $rc -eq 1 ] && grep -q "cannot level" "$tmp/ball2.err" || { echo "--level on no floor: $rc $(cat "$tmp/ball2.err")"; exit 1; }

scan=$data/scannet-rooms/scene0004_00.ply
if [ ! -f "$scan" ]; then
  echo "camera frame, no floor and --up checked; $scan absent: the tilted real scan not checked"
  exit 0
fi
"$build/bin/afm-map" -q --no-pictures -m "$model" -o "$tmp/r0" "$scan" 2> "$tmp/r0.err"
grep -q "warning: the floor of .*scene0004_00.ply is 16.3 degrees off level; .*run with --level" "$tmp/r0.err" ||
  { echo "scene0004_00 without --level:"; cat "$tmp/r0.err"; exit 1; }
grep -q '"floor_tilt_degrees": 16.3' "$tmp/r0/level.json"
"$build/bin/afm-map" -q --no-pictures --level -m "$model" -o "$tmp/r1" "$scan" 2> "$tmp/r1.err"
! grep -q warning "$tmp/r1.err" || { echo "scene0004_00 with --level still warns:"; cat "$tmp/r1.err"; exit 1; }
grep -q '"levelled": true' "$tmp/r1/level.json"
"$build/bin/afm-scene" --json "$scan" 2> /dev/null | grep -q '"floor_tilt_degrees": 16.3[0-9]*, "up": "z", "levelled": false' ||
  { echo "afm-scene --json does not report scene0004_00's tilt"; exit 1; }
echo "camera frame, no floor, --up and scene0004_00 checked"
