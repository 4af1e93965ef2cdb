#!/usr/bin/env bash
# make eval-real: the real-room benchmark. The 14 scans of 7 rooms of
# ../shared/data/scannet-rooms/ with their committed labels
# (data/labels/scannet-rooms/, make labels-real), leave-one-room-out (the
# scans of a room share a fold: afm-eval --group-by-parent), the thesis's
# protocol; three trainings:
#   (a) synthetic only: the default model (data/models/default.afm, trained
#       on afm-synth's benchmark rooms) tested on every real scan (afm-test);
#   (b) real only: afm-eval over the real scans;
#   (c) both: as (b), the 24 synthetic benchmark rooms training in every
#       fold besides the real training rooms (afm-eval --train-also).
# Writes $OUT/{synthetic,real,both}.txt and .csv (default build/eval-real);
# docs/results.md quotes them. Not part of make test: (b) and (c) train.
#   LEARNERS=ssvm,logreg-f1 (default)  ITERATIONS=20  PARTS="a b c"
#   FEATURES=raw (default), squares or choose (afm-eval --features; the
#       default model's recipe is choose)
#   AFFORDANCES="standing-working ..." (default: every affordance)
#   VALID_EVERY=2: every 2nd training room validates, counted apart among
#       the rooms with positives of the affordance and those without
#       (afm-eval --valid-stratified): only 2-5 of the 7 rooms have any
#       positive of an affordance, and a validation set without one chooses
#       C, the iteration and the threshold blind.
set -euo pipefail
BUILD=${BUILD:-build}
DATA=${AFM_SHARED_DATA:-../shared/data}/scannet-rooms
LABELS=data/labels/scannet-rooms
OUT=${OUT:-$BUILD/eval-real}
LEARNERS=${LEARNERS:-ssvm,logreg-f1}
ITERATIONS=${ITERATIONS:-20}
VALID_EVERY=${VALID_EVERY:-2}
PARTS=${PARTS:-a b c}
only=()
for a in ${AFFORDANCES:-}; do only+=(-a "$a"); done
if ! ls "$DATA"/scene*.ply >/dev/null 2>&1; then
  echo "eval-real: no scans under $DATA (see ../shared/data/README.md)" >&2
  exit 1
fi
# afm-eval and afm-test read room directories (room.ply + labels.json):
# one per scan, under one directory per room. room.ply is the scan
# levelled (afm-scene --level), the frame the committed labels are in.
rooms=$OUT/rooms
rm -rf "$rooms"
dirs=()
for scan in "$DATA"/scene*.ply; do
  name=$(basename "$scan" .ply)
  dir=$rooms/${name%_*}/$name
  mkdir -p "$dir"
  "$BUILD/bin/afm-scene" --level --save-cloud "$dir/room.ply" "$scan" > /dev/null 2> "$dir/level.txt" ||
    { cat "$dir/level.txt" >&2; exit 1; }
  [ -f "$LABELS/$name.labels.json" ] || { echo "eval-real: $LABELS/$name.labels.json missing (make labels-real)" >&2; exit 1; }
  ln -s "$(pwd)/$LABELS/$name.labels.json" "$dir/labels.json"
  dirs+=("$dir")
done
nrooms=$(ls "$rooms" | wc -l)
args=("${only[@]}" --features "${FEATURES:-raw}" -k "$nrooms" --group-by-parent --learner "$LEARNERS" --iterations "$ITERATIONS" --ssvm-init logreg-f1 --valid-every "$VALID_EVERY" --valid-stratified)
for part in $PARTS; do
  case $part in
  a)
    echo "== (a) synthetic only: data/models/default.afm on ${#dirs[@]} real scans"
    "$BUILD/bin/afm-test" "${only[@]}" -m data/models/default.afm --csv "$OUT/synthetic.csv" "${dirs[@]}" | tee "$OUT/synthetic.txt" ;;
  b)
    echo "== (b) real only: afm-eval ${args[*]} (${#dirs[@]} scans)"
    "$BUILD/bin/afm-eval" "${args[@]}" --csv "$OUT/real.csv" "${dirs[@]}" | tee "$OUT/real.txt" ;;
  c)
    synth=$BUILD/rooms
    if [ ! -f "$synth/workshop-05/labels.json" ]; then
      echo "== afm-synth --benchmark $synth"
      "$BUILD/bin/afm-synth" -q --benchmark "$synth"
    fi
    also=()
    for d in "$synth"/*/; do also+=(--train-also "${d%/}"); done
    echo "== (c) both: afm-eval ${args[*]} with $((${#also[@]} / 2)) synthetic rooms training in every fold"
    "$BUILD/bin/afm-eval" "${args[@]}" "${also[@]}" --csv "$OUT/both.csv" "${dirs[@]}" | tee "$OUT/both.txt" ;;
  *) echo "eval-real: unknown part '$part' (a, b or c)" >&2; exit 2 ;;
  esac
done
