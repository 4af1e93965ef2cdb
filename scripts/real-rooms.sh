#!/usr/bin/env bash
# scripts/real-rooms.sh DIR: the real scans of ../shared/data/scannet-rooms/
# as room directories afm-eval, afm-test and afm-train read (room.ply +
# labels.json): DIR/<room>/<scan>/, the scans of one room under one parent
# (--group-by-parent). room.ply is the scan levelled (afm-scene --level), the
# frame the committed labels (data/labels/scannet-rooms/, make labels-real)
# are in. Prints the scan directories, one per line. Exit 1 when the scans
# or a label file are missing.
set -euo pipefail
BUILD=${BUILD:-build}
DATA=${AFM_SHARED_DATA:-../shared/data}/scannet-rooms
LABELS=data/labels/scannet-rooms
rooms=${1:?usage: scripts/real-rooms.sh DIR}
if ! ls "$DATA"/scene*.ply >/dev/null 2>&1; then
  echo "real-rooms: no scans under $DATA (see ../shared/data/README.md)" >&2
  exit 1
fi
rm -rf "$rooms"
for scan in "$DATA"/scene*.ply; do
  name=$(basename "$scan" .ply)
  dir=$rooms/${name%_*}/$name
  mkdir -p "$dir"
  [ -f "$LABELS/$name.labels.json" ] ||
    { echo "real-rooms: $LABELS/$name.labels.json missing (make labels-real)" >&2; exit 1; }
  "$BUILD/bin/afm-scene" --level --save-cloud "$dir/room.ply" "$scan" > /dev/null 2> "$dir/level.txt" ||
    { cat "$dir/level.txt" >&2; exit 1; }
  ln -s "$(pwd)/$LABELS/$name.labels.json" "$dir/labels.json"
  echo "$dir"
done
