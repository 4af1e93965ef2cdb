#!/usr/bin/env bash
# make labels-real: region labels for every scan of ../shared/data/scannet-rooms/
# (ScanNet scenes 0001-0007, per-point NYU40 classes and object instances),
# derived by afm-scan2cad --cloud (the rule in docs/labels.md, "Labels from
# object annotations") and expanded by afm-label on afm's default pose grid,
# both on the scan levelled (--level, afm/level.h: three of the scans are
# 3-16 degrees off level), so the labels are in the levelled frame that
# `afm-scene --level` gives (make eval-real builds its rooms so).
# Writes, per scan:
#   data/labels/scannet-rooms/SCAN.labels.json   regions and positive poses
#   data/labels/scannet-rooms/SCAN.report.txt    what was measured and decided
#   docs/img/labels/SCAN.png                     the labels over a top view
# tests/cli/test_afm_scan2cad_objects.sh checks the committed files are what
# this makes now.
set -euo pipefail
BUILD=${BUILD:-build}
DATA=${AFM_SHARED_DATA:-../shared/data}/scannet-rooms
OUT=${OUT:-data/labels/scannet-rooms}
IMG=${IMG:-docs/img/labels}
if ! ls "$DATA"/scene*.ply >/dev/null 2>&1; then
  echo "label-real-rooms: no scans under $DATA (see ../shared/data/README.md)" >&2
  exit 1
fi
mkdir -p "$OUT" "$IMG"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for scan in "$DATA"/scene*.ply; do
  name=$(basename "$scan" .ply)
  "$BUILD/bin/afm-scan2cad" --cloud "$scan" --level --scene "scannet-rooms/$name.ply" --report \
    --out "$tmp/$name.regions.json" > "$OUT/$name.report.txt" 2>/dev/null
  "$BUILD/bin/afm-label" --level --labels "$tmp/$name.regions.json" --out "$OUT/$name.labels.json" \
    --plan "$IMG/$name.png" "$scan" > "$tmp/$name.counts" 2>/dev/null
  # The expanded scene path depends on where the data is: record it as the
  # scan's name under the shared data instead.
  sed -i "s|^  \"scene\": .*|  \"scene\": \"scannet-rooms/$name.ply\",|" "$OUT/$name.labels.json"
  printf '\npositive poses on the default pose grid (afm-label):\n' >> "$OUT/$name.report.txt"
  cat "$tmp/$name.counts" >> "$OUT/$name.report.txt"
  echo "label-real-rooms: $name: $(awk 'NR > 1 { printf "%s %s  ", $1, $3 }' "$tmp/$name.counts")"
done
