#!/usr/bin/env bash
# afm-scan2cad --cloud: labels from per-point classes and object instances.
# On a small made-up room whose answer is known (a chair turned away from a
# table, a chair on its own, a chair pushed under the table, a counter, a
# cabinet with a sink in its top and one without, a chair at a side table),
# the rule of docs/labels.md; bad input; and — when the shared ScanNet
# scans are present — that data/labels/scannet-rooms/ holds exactly what
# scripts/label-real-rooms.sh makes now.
set -eu
cd "$(dirname "$0")/../.."
build=${AFM_BUILD:-build}
data=${AFM_SHARED_DATA:-../shared/data}
bin=$build/bin/afm-scan2cad
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin" --help | grep -- "--cloud FILE" >/dev/null
set +e
"$bin" --cloud a.ply --mesh b.ply --report >/dev/null 2>&1; [ $? -eq 2 ] || { echo "--cloud with --mesh should exit 2"; exit 1; }
set -e

# The room, as ScanNet's detection clouds hold one: x y z label instance.
# NYU40: 2 floor, 3 cabinet, 5 chair, 7 table, 12 counter, 34 sink.
awk 'function p(x, y, z, l, i) { pts[n++] = sprintf("%.3f %.3f %.3f %d %d", x, y, z, l, i) }
  function box(x0, x1, y0, y1, z0, z1, s, l, i,   x, y, z) {
    for (x = x0; x <= x1 + 1e-9; x += s) for (y = y0; y <= y1 + 1e-9; y += s) for (z = z0; z <= z1 + 1e-9; z += s) p(x, y, z, l, i) }
  BEGIN {
    box(-1, 4, -1, 3, 0, 0, 0.1, 2, 0)                       # floor
    box(1.0, 2.0, 0.0, 0.8, 0.75, 0.75, 0.05, 7, 1)          # table top, 0.75 m
    box(1.0, 1.0, 0.0, 0.0, 0.0, 0.70, 0.05, 7, 1); box(2.0, 2.0, 0.8, 0.8, 0.0, 0.70, 0.05, 7, 1)
    # chair 2: seat 0.45 m at (0.6, 0.4), backrest on its -y side: it faces +y,
    # turned 90 degrees from the table at +x, 0.4 m from its edge
    box(0.4, 0.8, 0.2, 0.6, 0.45, 0.45, 0.04, 5, 2); box(0.4, 0.8, 0.18, 0.18, 0.57, 0.89, 0.04, 5, 2)
    # chair 3: on its own at (3.2, 2.2), backrest on its +x side: faces -x
    box(3.0, 3.4, 2.0, 2.4, 0.45, 0.45, 0.04, 5, 3); box(3.42, 3.42, 2.0, 2.4, 0.57, 0.89, 0.04, 5, 3)
    # chair 4: pushed under the table, seat centre (1.5, 0.4)
    box(1.3, 1.7, 0.2, 0.6, 0.45, 0.45, 0.04, 5, 4); box(1.3, 1.7, 0.62, 0.62, 0.50, 0.70, 0.04, 5, 4)
    # counter 5: top 0.95 m, 1.0 x 0.6 m
    box(-0.8, 0.2, 2.0, 2.6, 0.95, 0.95, 0.05, 12, 5)
    # cabinet 6: top 0.90 m, 1.0 x 0.6 m, sink 7 sunk into it: a counter
    box(2.6, 3.6, -0.9, -0.3, 0.90, 0.90, 0.05, 3, 6); box(3.0, 3.3, -0.7, -0.5, 0.75, 0.75, 0.05, 34, 7)
    # cabinet 8: top 0.90 m, no sink: a chest of drawers, no work surface
    box(-0.8, 0.0, 1.2, 1.7, 0.90, 0.90, 0.05, 3, 8)
    # table 9: a 0.5 x 0.4 m top at 0.65 m (a side table), and chair 10 at
    # it, backrest on its +y side: it faces the table, its seat centre 0.3 m from the top
    box(-0.8, -0.3, -0.9, -0.5, 0.65, 0.65, 0.05, 7, 9); box(-0.8, -0.8, -0.9, -0.9, 0.0, 0.60, 0.05, 7, 9)
    box(-0.75, -0.35, -0.4, 0.0, 0.45, 0.45, 0.04, 5, 10); box(-0.75, -0.35, 0.02, 0.02, 0.57, 0.89, 0.04, 5, 10)
    print "ply\nformat ascii 1.0\nelement vertex " n
    print "property float x\nproperty float y\nproperty float z\nproperty int label\nproperty int instance\nend_header"
    for (k = 0; k < n; ++k) print pts[k]
  }' > "$tmp/room.ply"
"$bin" --cloud "$tmp/room.ply" --report --out "$tmp/regions.json" > "$tmp/report.txt" 2>"$tmp/err.txt" ||
  { cat "$tmp/err.txt"; exit 1; }
expect() { grep -q -- "$1" "$tmp/report.txt" || { echo "report lacks: $1"; cat "$tmp/report.txt"; exit 1; }; }
expect "chair 2 .*sitting-working .*0.40 m from table 1 (top 0.75 m), facing it (chair turned away)"
expect "chair 3 .*sitting-relaxing .*seat 0.45 m high, no work surface"
expect "chair 4 .*don't care .*under the top of table 1"
expect "counter 5 .*standing-working .*top 0.95 m above the floor: 4 edges"
expect "cabinet 6 .*standing-working .*a counter (sink 7 in it), top 0.90 m above the floor: 4 edges"
! grep -q "cabinet 8" "$tmp/report.txt" || { echo "cabinet 8 (no sink) was taken for a work surface"; cat "$tmp/report.txt"; exit 1; }
expect "chair 10 .*don't care .*0.30 m from table 9, a top of 0.20 m^2 (under 0.30: a side table?)"
# 1 + 1 seats, 4 + 4 counter edges, and chairs 4's and 10's two don't-care labels each.
[ "$(grep -c '{"affordance":' "$tmp/regions.json")" -eq 14 ] || { echo "expected 14 regions"; cat "$tmp/regions.json"; exit 1; }
[ "$(grep -c '"dont_care": true' "$tmp/regions.json")" -eq 4 ] || { echo "expected 4 don't-care regions"; exit 1; }
grep -B4 '"dont_care": true' "$tmp/regions.json" | grep -q '"source": "chair 4"' || { echo "chair 4 is not the don't-care one"; exit 1; }
# Chair 2's label faces the table (+x, yaw 0), not its backrest's way (+y);
# chair 3's faces away from its backrest (-x).
grep -A2 '"source": "chair 2"' "$tmp/regions.json" | grep '"feet"' | grep -q '"feet": {"center": \[1\.[0-9]*, 0\.[34][0-9]*\], "size": \[[0-9.]*, [0-9.]*\], "yaw": 0,' ||
  { echo "chair 2 does not face the table:"; grep -A2 '"source": "chair 2"' "$tmp/regions.json"; exit 1; }
grep -A2 '"source": "chair 3"' "$tmp/regions.json" | grep '"feet"' | grep -q '"yaw": 3.14159' ||
  { echo "chair 3 does not face away from its backrest:"; grep -A2 '"source": "chair 3"' "$tmp/regions.json"; exit 1; }

# A cloud without instances is refused, naming what is missing.
awk 'NR == 1, /end_header/ { if ($0 ~ /instance/) next; print; next } { print $1, $2, $3, $4 }' "$tmp/room.ply" \
  > "$tmp/noinst.ply"
set +e
msg=$("$bin" --cloud "$tmp/noinst.ply" --report 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && echo "$msg" | grep -q 'no per-point "instance"' || { echo "no instances: $rc $msg"; exit 1; }

if ! ls "$data"/scannet-rooms/scene*.ply >/dev/null 2>&1; then
  echo "made-up room labelled as expected; ScanNet rooms absent under $data: the committed labels not checked"
  exit 0
fi
OUT=$tmp/labels IMG=$tmp/img BUILD=$build AFM_SHARED_DATA=$data scripts/label-real-rooms.sh > "$tmp/made.txt"
for f in "$tmp"/labels/*; do
  committed=data/labels/scannet-rooms/$(basename "$f")
  [ -f "$committed" ] || { echo "$committed is missing (make labels-real)"; exit 1; }
  cmp -s "$f" "$committed" || { echo "$committed differs from what make labels-real makes now:"; diff "$committed" "$f" | head; exit 1; }
done
echo "made-up room labelled as expected; $(ls "$tmp"/labels/*.labels.json | wc -l) committed ScanNet label files up to date"
