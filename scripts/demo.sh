#!/usr/bin/env bash
# make demo: afm's main job so far, on data it makes itself. Generates a
# furnished synthetic office as an RGB-D camera would have scanned it, builds
# the voxel scene (occupancy, normals, floor, distance transform), expands the
# room's marked seats and desks into ground-truth skeleton poses, and draws
# it all; then maps where people would sit and relax, sit and work, or stand
# and work in it with the default model (data/models/default.afm). Pictures
# and files land in build/demo/.
#
# (The daemon takes this role over when it arrives; see the open issues.)
set -euo pipefail
BUILD=${BUILD:-build}
bin=$BUILD/bin
out=$BUILD/demo
mkdir -p "$out"

echo "== afm-synth: a synthetic office (seed 7)"
"$bin/afm-synth" --kind office --seed 7 --out "$out/office"

echo
echo "== afm-scene: what afm sees in it"
"$bin/afm-scene" -o "$out/office/views" "$out/office/room.ply"

echo
echo "== afm-label: marked regions expanded into ground-truth poses"
"$bin/afm-label" --labels "$out/office/labels.json" --out "$out/office/labels-expanded.json" \
  --plan "$out/office/labels.png" "$out/office/room.ply"

echo
echo "== afm-map: the affordance map with the default model"
"$bin/afm-map" --model data/models/default.afm --out "$out/office/map" --check-collisions "$out/office/room.ply"

echo
echo "Pictures:"
ls -1 "$out"/office/*.png "$out"/office/views/*.png "$out"/office/map/*.png | sed 's/^/  /'
echo "3D skeleton map (MeshLab, CloudCompare): $out/office/map/skeletons.ply"
