#!/usr/bin/env bash
# make eval-real: the real-room benchmark. The 14 scans of 7 rooms of
# ../shared/data/scannet-rooms/ with their committed labels
# (data/labels/scannet-rooms/, make labels-real), leave-one-room-out (the
# scans of a room share a fold: afm-eval --group-by-parent), the thesis's
# protocol; three trainings:
#   (a) synthetic only: data/models/synthetic.afm (make model's first
#       stage, trained on afm-synth's benchmark rooms alone) tested on every
#       real scan (afm-test);
#   (b) real only: afm-eval over the real scans;
#   (c) both: as (b), the 24 synthetic benchmark rooms training in every
#       fold besides the real training rooms (afm-eval --train-also).
# Writes $OUT/{synthetic,real,both}.txt and .csv (default build/eval-real);
# docs/results.md quotes them. Not part of make test: (b) and (c) train.
#   LEARNERS=ssvm,logreg-f1 (default)  ITERATIONS=20  PARTS="a b c"
#   FEATURES=raw (default), squares or choose (afm-eval --features; the
#       default model's recipe is choose)
#   AFFORDANCES="standing-working ..." (default: every affordance)
#   EVAL_ARGS="-c 0.001,0.01" more afm-eval options for (b) and (c)
#   SYNTH_ROOMS=DIR the synthetic rooms of (c) (default $BUILD/rooms, the
#       benchmark set, made when missing; any afm-synth --benchmark DIR)
#   VALID_EVERY=2: every 2nd training room validates, counted apart among
#       the rooms with positives of the affordance and those without
#       (afm-eval --valid-stratified): only 2-5 of the 7 rooms have any
#       positive of an affordance, and a validation set without one chooses
#       C, the iteration and the threshold blind.
set -euo pipefail
BUILD=${BUILD:-build}
OUT=${OUT:-$BUILD/eval-real}
LEARNERS=${LEARNERS:-ssvm,logreg-f1}
ITERATIONS=${ITERATIONS:-20}
VALID_EVERY=${VALID_EVERY:-2}
PARTS=${PARTS:-a b c}
SYNTHETIC_MODEL=${SYNTHETIC_MODEL:-data/models/synthetic.afm}
only=()
for a in ${AFFORDANCES:-}; do only+=(-a "$a"); done
# afm-eval and afm-test read room directories: one per levelled scan,
# under one directory per room (scripts/real-rooms.sh).
rooms=$OUT/rooms
mkdir -p "$OUT"
scripts/real-rooms.sh "$rooms" > "$OUT/scans.txt"
mapfile -t dirs < "$OUT/scans.txt"
nrooms=$(ls "$rooms" | wc -l)
# shellcheck disable=SC2206 # EVAL_ARGS splits into words on purpose
extra=(${EVAL_ARGS:-})
args=("${extra[@]}" "${only[@]}" --features "${FEATURES:-raw}" -k "$nrooms" --group-by-parent --learner "$LEARNERS" --iterations "$ITERATIONS" --ssvm-init logreg-f1 --valid-every "$VALID_EVERY" --valid-stratified)
for part in $PARTS; do
  case $part in
  a)
    [ -f "$SYNTHETIC_MODEL" ] || { echo "eval-real: no $SYNTHETIC_MODEL (make model writes it)" >&2; exit 1; }
    echo "== (a) synthetic only: $SYNTHETIC_MODEL on ${#dirs[@]} real scans"
    "$BUILD/bin/afm-test" "${only[@]}" -m "$SYNTHETIC_MODEL" --csv "$OUT/synthetic.csv" "${dirs[@]}" | tee "$OUT/synthetic.txt" ;;
  b)
    echo "== (b) real only: afm-eval ${args[*]} (${#dirs[@]} scans)"
    "$BUILD/bin/afm-eval" "${args[@]}" --csv "$OUT/real.csv" "${dirs[@]}" | tee "$OUT/real.txt" ;;
  c)
    synth=${SYNTH_ROOMS:-$BUILD/rooms}
    if [ -z "${SYNTH_ROOMS:-}" ] && [ ! -f "$synth/workshop-05/labels.json" ]; then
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
