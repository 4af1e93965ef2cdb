#!/usr/bin/env bash
# make model: trains afm's default model reproducibly, each affordance with
# the recipe that won leave-one-room-out on the real scans
# (docs/results.md, "Real rooms"):
#   1. every affordance on the fixed benchmark set of 24 synthetic rooms
#      (afm-synth --benchmark: 6 offices, living rooms, workshops and
#      kitchens, seeds 0-5): the S-SVM from the logreg-f1 warm start, raw or
#      squared features by validation F1 -> data/models/synthetic.afm, the
#      model of synthetic data alone (free of ScanNet's terms of use);
#   2. sitting-relaxing and sitting-working again on the real scans of
#      ../shared/data/scannet-rooms/ (scripts/real-rooms.sh) with the 24
#      synthetic rooms training beside them: logreg-f1, features chosen on
#      every 2nd real room (stratified by positives, a room's scans
#      together), as make eval-real's part (c) measured them. Standing-working
#      keeps step 1's model: only one real room has any, and leave-one-room-out
#      preferred the synthetic rooms alone there.
# Writes data/models/default.afm, which derives from ScanNet and shares its
# terms (non-commercial research use; data/README.md). Without the real scans
# step 2 cannot run: the script stops after step 1.
set -euo pipefail
BUILD=${BUILD:-build}
rooms=$BUILD/rooms
out=${OUT:-data/models/default.afm}
synthetic_model=${SYNTHETIC_OUT:-data/models/synthetic.afm}
stage=$BUILD/models
mkdir -p "$(dirname "$out")" "$(dirname "$synthetic_model")" "$stage"
if [ ! -f "$rooms/workshop-05/labels.json" ]; then
  echo "== afm-synth --benchmark $rooms"
  "$BUILD/bin/afm-synth" -q --benchmark "$rooms"
fi
synthetic=()
for d in "$rooms"/*/; do synthetic+=("${d%/}"); done

args=(--learner ssvm --features choose --ssvm-init logreg-f1 --iterations 20)
echo "== 1. afm-train ${args[*]} on ${#synthetic[@]} synthetic rooms"
"$BUILD/bin/afm-train" "${args[@]}" -o "$synthetic_model" "${synthetic[@]}"
echo "wrote $synthetic_model"

if ! scripts/real-rooms.sh "$stage/real-rooms" > "$stage/real-scans.txt"; then
  echo "make model: $out also learns from the real scans of ../shared/data/scannet-rooms/;" >&2
  echo "without them only $synthetic_model was made" >&2
  exit 1
fi
mapfile -t real < "$stage/real-scans.txt"
also=()
for d in "${synthetic[@]}"; do also+=(--train-also "$d"); done
args=(-a sitting-relaxing -a sitting-working --learner logreg-f1 --features choose
      --valid-every 2 --valid-stratified --group-by-parent)
echo "== 2. afm-train ${args[*]} on ${#real[@]} real scans and ${#synthetic[@]} synthetic rooms"
"$BUILD/bin/afm-train" "${args[@]}" --base "$synthetic_model" "${also[@]}" -o "$out" "${real[@]}"
echo "wrote $out"
